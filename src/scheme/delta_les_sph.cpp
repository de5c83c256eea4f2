#include "scheme/delta_les_sph.hpp"

#include "physics/terms.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <numbers>

namespace sloshsph {

namespace {

// Below this smallest eigenvalue of L_i the renormalisation is ill-conditioned (drops, jets,
// isolated particles): the particle falls back to the plain SPH gradient (docs/scheme.md, section 1.3).
constexpr double lambda_renormalise_min = 0.05;

template <int Dim> double smallest_eigenvalue(const Mat<Dim>& L) {
  if constexpr (Dim == 2) {
    const double tr = 0.5 * (L(0, 0) + L(1, 1));
    const double d = 0.5 * (L(0, 0) - L(1, 1));
    return tr - std::sqrt(d * d + L(0, 1) * L(0, 1));
  } else {
    Eigen::SelfAdjointEigenSolver<Mat<Dim>> es;
    es.computeDirect(L, Eigen::EigenvaluesOnly);
    return es.eigenvalues()[0];
  }
}

} // namespace

// L^-1 is symmetric (L is, exactly): its upper triangle is kept, and every use reads it back
// through unpack, so the gradient pass and velocity_gradient see the same bits.
template <int Dim> typename DeltaLesSph<Dim>::SymMat DeltaLesSph<Dim>::pack(const Mat<Dim>& A) {
  SymMat s{};
  std::size_t k = 0;
  for (int a = 0; a < Dim; ++a)
    for (int b = a; b < Dim; ++b) s[k++] = A(a, b);
  return s;
}

template <int Dim> Mat<Dim> DeltaLesSph<Dim>::unpack(const SymMat& s) {
  Mat<Dim> A;
  std::size_t k = 0;
  for (int a = 0; a < Dim; ++a)
    for (int b = a; b < Dim; ++b) A(a, b) = A(b, a) = s[k++];
  return A;
}

// The run's constants of the scheme, from the case (SI units).
SchemeConstants scheme_constants(const Config& cfg) {
  SchemeConstants k;
  k.dr = cfg.dr();
  k.l = cfg.l();
  k.l2 = cfg.l() * cfg.l();
  k.skin = cfg.scheme.neighbour_skin * cfg.l();
  k.rho0 = cfg.fluid.rho0;
  k.c0 = cfg.scheme.c0;
  k.p_min = cfg.scheme.min_pressure;
  k.mu = cfg.mu();
  k.g = cfg.scheme.gravity;
  k.K = cfg.K();
  k.CS_l2 = std::pow(cfg.scheme.C_S * cfg.l(), 2);
  k.Cd_l2 = std::pow(cfg.scheme.C_delta * cfg.l(), 2);
  k.mu_T_max = cfg.mu_T_max();
  k.delta_max = cfg.delta_max();
  k.U_max = cfg.scheme.U_max;
  k.R = cfg.scheme.R_shift;
  k.n_shift = cfg.scheme.n_shift;
  k.W_dr = 0;
  k.shifting = cfg.scheme.shifting;
  k.diffusion = cfg.scheme.density_diffusion;
  k.les = cfg.scheme.les;
  k.no_slip_continuity = cfg.scheme.no_slip_continuity;
  k.ale_difference = cfg.scheme.ale_divergence == AleDivergence::Difference;
  k.diagnostics = cfg.output.particle_powers;
  k.lam_surface = cfg.scheme.fs_lambda_surface;
  k.lam_interior = cfg.scheme.fs_lambda_interior;
  k.lam_freeze = cfg.scheme.fs_lambda_freeze;
  k.cos_normal = std::cos(cfg.scheme.fs_normal_angle * std::numbers::pi / 180.0);
  k.freeze_outside = cfg.scheme.fs_freeze_outside;
  k.keep_inward = cfg.scheme.fs_keep_inward;
  return k;
}

template <int Dim> DeltaLesSph<Dim>::DeltaLesSph(const Config& cfg) : k_(scheme_constants(cfg)), kernel_(cfg.l()) {
  if (cfg.dim != Dim)
    throw std::invalid_argument(fmt::format("DeltaLesSph<{}> built for a case with dim = {}", Dim, cfg.dim));
  k_.W_dr = kernel_.W(k_.dr);
}

template <int Dim> Mat<Dim> DeltaLesSph<Dim>::velocity_gradient(const Particles<Dim>& P, std::size_t i) const {
  Mat<Dim> S = Mat<Dim>::Zero();
  for_each_pair(P, i, [&](const Pair& q) { add_velocity_gradient_sum(P, i, q, S); });
  return S * unpack(L_inv_[i]);
}

template <int Dim> double DeltaLesSph<Dim>::mu_T(double normD) const {
  return k_.les ? std::min(k_.rho0 * k_.CS_l2 * normD, k_.mu_T_max) : 0.0;
}

template <int Dim> void DeltaLesSph<Dim>::evaluate(Particles<Dim>& P, const WallModel<Dim>& walls, double a_tank,
                                                   Rates<Dim>& rates, StageReport& report) {
  const Vec<Dim> g = g_eff(a_tank);
  timer_.mark(S_ghosts);
  check_state(P);                               // a non-finite input is named before it spreads to neighbours
  equation_of_state(P);                         // p, V of the owned particles, eq. (3)
  const bool reuse = nl_.valid(P.r, P.n_owned); // nobody moved more than half the skin
  if (reuse) walls.move_ghosts(P);              // the same ghosts at their sources' new images
  else walls.make_ghosts(P, k_.l + k_.skin);    // ghosts of the owned particles within l + skin
  walls.update_state(P, g);                     // ghost u, p, rho, V, m
  timer_.mark(S_neighbours);
  if (!reuse) {
    nl_.build(P.r, P.n_owned, k_.l, k_.skin); // neighbours of the owned particles among all
    ++builds_;
  }
  timer_.mark(S_gradient);
  gradient_pass(P); // L, lambda, <grad rho>^L, <grad u>^L, ||D||, shifting sums
  walls.update_gradients(P, g);
  timer_.mark(S_surface);
  if (!hold_shifting_) surface_pass(P, walls); // normals, free surface, du (eq. 9, docs/scheme.md section 3)
  else walls.update_surface(P);                // held: ghosts made since get their sources' flags and normals
  walls.update_shifting(P);
  timer_.mark(S_rates);
  rates_pass(P, a_tank, rates, report); // eq. (5) with (6) and (8); powers; loads
  timer_.stop();
}

template <int Dim> void DeltaLesSph<Dim>::check_state(const Particles<Dim>& P) const {
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const char* field = !P.r[i].allFinite()                          ? "position"
                        : !P.u[i].allFinite()                        ? "velocity"
                        : !(std::isfinite(P.rho[i]) && P.rho[i] > 0) ? "density"
                                                                     : nullptr;
    if (field)
      throw NonFiniteError(fmt::format("non-finite or non-positive {} of particle id {} (index {})", field, P.id[i], i),
                           P.id[i], field);
  }
}

template <int Dim> void DeltaLesSph<Dim>::equation_of_state(Particles<Dim>& P) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    P.p[i] = terms::pressure(P.rho[i], k_.rho0, k_.c0, k_.p_min);
    P.V[i] = P.m[i] / P.rho[i];
  }
}

// Renormalisation matrix and renormalised gradients (7); ||D|| for (6) and (8); the shifting
// velocity (9) with its limiter, into du (the surface pass then applies the free-surface treatment).
template <int Dim> void DeltaLesSph<Dim>::gradient_pass(Particles<Dim>& P) {
  const std::size_t n = P.n_owned;
  L_inv_.resize(n);
  std::size_t pairs = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (std::size_t i = 0; i < n; ++i) {
    Mat<Dim> L = Mat<Dim>::Zero();     // sum_j r_ji (x) gradW V_j (symmetric for a radial kernel)
    Mat<Dim> S = Mat<Dim>::Zero();     // sum_j u_ji (x) gradW V_j
    Vec<Dim> s_rho = Vec<Dim>::Zero(); // sum_j (rho_j - rho_i) gradW V_j
    Vec<Dim> shift = Vec<Dim>::Zero();
    double max_u = 0.0;
    std::size_t count = 0;
    for_each_pair(P, i, [&](const Pair& q) {
      ++count;
      const std::size_t j = q.j;
      L.noalias() += (q.F * P.V[j]) * (q.r_ji * q.r_ji.transpose());
      const Vec<Dim> u_ji = P.u[j] - P.u[i];
      add_velocity_gradient_sum(P, i, q, S);
      s_rho += (P.rho[j] - P.rho[i]) * P.V[j] * q.gradW;
      if (hold_shifting_) return; // du is held: its sums are not needed
      shift += terms::shifting_sum<Dim>(kernel_.W(q.r), k_.W_dr, k_.R, k_.n_shift, q.gradW, P.V[j]);
      max_u = std::max(max_u, u_ji.norm());
    });
    pairs += count;
    const double lam = count > static_cast<std::size_t>(Dim) ? smallest_eigenvalue<Dim>(L) : 0.0;
    L_inv_[i] = pack(lam > lambda_renormalise_min ? Mat<Dim>(L.inverse()) : Mat<Dim>::Identity());
    const Mat<Dim> L_inv = unpack(L_inv_[i]);
    P.lambda[i] = std::max(lam, 0.0);
    P.grad_rho[i] = L_inv * s_rho;
    const Mat<Dim> G = S * L_inv; // G(a,b) = d u_a / d x_b, exact for linear u
    const Mat<Dim> D = 0.5 * (G + G.transpose());
    P.normD[i] = std::sqrt(2.0 * D.squaredNorm());
    // (9): du* = -U_max l sum, limited to min(|du*|, max_j |u_ij| / 2, U_max / 2).
    if (hold_shifting_) continue; // du is the one of the step's first stage
    Vec<Dim> du = Vec<Dim>::Zero();
    if (k_.shifting) {
      const Vec<Dim> du_star = -k_.U_max * k_.l * shift;
      const double mag = du_star.norm();
      if (mag > 0) du = std::min({mag, 0.5 * max_u, 0.5 * k_.U_max}) / mag * du_star;
    }
    P.du[i] = du;
  }
  pair_count_ += static_cast<double>(pairs);
}

// Free-surface detection (docs/scheme.md, section 3.2, after Marrone et al. 2010 and Sun et al. 2019)
// and the shifting velocity (9) with its free-surface treatment.
template <int Dim> void DeltaLesSph<Dim>::surface_pass(Particles<Dim>& P, const WallModel<Dim>& walls) {
  const std::size_t n = P.n_owned;
  const double h = kernel_.h();
  // (a) normals n_i = -<grad lambda>^L_i / |.|, dropped where lambda is flat.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec<Dim> s = Vec<Dim>::Zero();
    for_each_pair(P, i, [&](const Pair& q) { s += (P.lambda[q.j] - P.lambda[i]) * P.V[q.j] * q.gradW; });
    const Vec<Dim> grad_lambda = unpack(L_inv_[i]) * s;
    const double norm = grad_lambda.norm();
    P.normal[i] = norm * k_.l > 0.05 ? Vec<Dim>(-grad_lambda / norm) : Vec<Dim>::Zero();
  }
  // (b) free-surface flag: lambda below the surface threshold, or in the middle band with an
  // empty scan region (cone of half-angle 45 degrees, then the disc around r_i + h n_i).
  const double cos45 = std::sqrt(0.5);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double lam = P.lambda[i];
    bool fs = lam < k_.lam_surface;
    if (!fs && lam < k_.lam_interior && P.normal[i].squaredNorm() > 0) {
      fs = true;
      const Vec<Dim> T = P.r[i] + h * P.normal[i];
      for_each_pair(P, i, [&](const Pair& q) {
        if (!fs) return;
        if (q.r >= std::sqrt(2.0) * h) {
          if ((P.r[q.j] - T).norm() < h) fs = false;
        } else if (P.normal[i].dot(q.r_ji) / q.r > cos45) {
          fs = false;
        }
      });
    }
    P.free_surface[i] = fs ? 1 : 0;
  }
  // The ghosts need the flags and normals before the region test below.
  walls.update_surface(P);
  // (c) the shifting velocity of the gradient pass, treated in the free-surface region as the
  // paper says after (9): its normal component is nullified, whatever its sign (each particle
  // reads only its own du: updating in place is safe).
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec<Dim> du = P.du[i];
    if (k_.shifting) {
      bool region = P.free_surface[i] != 0;
      bool aligned = true; // kappa = 1: no neighbouring surface normal deviates by > 15 degrees
      const Vec<Dim>& n_i = P.normal[i];
      const bool has_normal = n_i.squaredNorm() > 0;
      for (std::size_t k = nl_.begin(i); k < nl_.end(i); ++k) {
        const std::size_t j = nl_[k];
        if (!P.free_surface[j] || (P.r[j] - P.r[i]).squaredNorm() >= k_.l2) continue;
        region = true;
        if (P.normal[j].squaredNorm() > 0 && has_normal && n_i.dot(P.normal[j]) < k_.cos_normal) aligned = false;
      }
      const bool fringe = P.lambda[i] < k_.lam_freeze;
      if (region) {
        if (fringe || (!has_normal && !k_.keep_inward)) {
          du.setZero(); // too truncated a kernel, or no surface direction to shift along
        } else if (!(k_.keep_inward && n_i.dot(du) < 0)) { // the diagnostic old rule keeps an inward du
          du = aligned ? Vec<Dim>(du - n_i * n_i.dot(du)) : Vec<Dim>::Zero(); // (I - n n) du, kappa
        }
      } else if (k_.freeze_outside && fringe) {
        du.setZero(); // an isolated fringe that the scan test did not flag
      }
    }
    P.du[i] = du;
  }
}

// Continuity and momentum (5) with density diffusion (6) and viscosity (8); the powers of
// docs/scheme.md section 6 and the wall loads from the same numbers.
template <int Dim> void DeltaLesSph<Dim>::rates_pass(const Particles<Dim>& P, double a_tank, Rates<Dim>& rates,
                                                     StageReport& report) const {
  const std::size_t n = P.n_owned;
  rates.resize(n);
  const Vec<Dim> g = g_eff(a_tank);
  constexpr int z = z_axis<Dim>;
  // Sums over fixed blocks of particles, then over the blocks in order: deterministic whatever
  // the thread count, without a per-particle copy of every power.
  const std::size_t n_blocks = (n + reduction_block - 1) / reduction_block;
  std::vector<BlockSums>& blocks = scratch_.blocks;
  blocks.assign(n_blocks, BlockSums{});
  if (k_.diagnostics) {
    diag_.wall_power.resize(n);
    diag_.shift_power.resize(n);
    diag_.stiffness.resize(n);
    diag_.acceleration.resize(n);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    BlockSums& sum = blocks[b];
    for (std::size_t i = b * reduction_block; i < std::min(n, (b + 1) * reduction_block); ++i) {
      const double rho_i = P.rho[i], p_i = P.p[i], V_i = P.V[i];
      const Vec<Dim>& u_i = P.u[i];
      const Vec<Dim>& du_i = P.du[i];
      const double mu_T_i = mu_T(P.normD[i]);
      const double nu_d_i = k_.Cd_l2 * P.normD[i];
      double drho_conv = 0, drho_ale = 0, drho_diff = 0;
      Vec<Dim> f_p = Vec<Dim>::Zero(), f_ale = Vec<Dim>::Zero(), f_v = Vec<Dim>::Zero(), f_t = Vec<Dim>::Zero();
      PowerArray w{};
      Vec<Dim> f_wall = Vec<Dim>::Zero();
      double stiffness = 0; // diagonal rate of the diffusive terms (6) and (8), 1/s
      for_each_pair(P, i, [&](const Pair& q) {
        const std::size_t j = q.j;
        const Vec<Dim>& r_ji = q.r_ji;
        const Vec<Dim>& gradW = q.gradW;
        const double r2 = q.r2, F = q.F;
        const double V_j = P.V[j];
        const Vec<Dim> u_ji = P.u[j] - u_i;
        const bool ghost = !fluid(P, j); // a wall pair: booked as wall power and load
        // The velocity the inviscid terms see: a ghost's free-slip (mirrored) velocity unless
        // no_slip_continuity (then its no-slip velocity, as the viscous terms).
        const Vec<Dim>& u_j_inv = (ghost && !k_.no_slip_continuity) ? P.u_slip[j] : P.u[j];
        const Vec<Dim> u_ji_inv = u_j_inv - u_i;
        // (5) continuity, Lagrangian and ALE parts.
        const auto c = terms::continuity<Dim>(rho_i, P.rho[j], u_ji_inv, du_i, P.du[j], gradW, V_j, k_.ale_difference);
        // (6) density diffusion with the LES coefficient delta_ij (capped).
        double d = 0, delta_ij = 0;
        if (k_.diffusion) {
          delta_ij = std::min(terms::harmonic_mean(nu_d_i, k_.Cd_l2 * P.normD[j]), k_.delta_max);
          d = terms::density_diffusion<Dim>(delta_ij, rho_i, P.rho[j], P.grad_rho[i], P.grad_rho[j], r_ji, r2, gradW,
                                            V_j);
        }
        // (5) momentum: pressure and ALE parts; (8) viscous force, mu and mu^T_ij (capped) parts.
        const Vec<Dim> fp = terms::pressure_force<Dim>(p_i, P.p[j], gradW, V_j);
        const Vec<Dim> fa =
            k_.shifting ? terms::ale_momentum<Dim>(k_.rho0, u_i, u_j_inv, du_i, P.du[j], gradW, V_j) : Vec<Dim>::Zero();
        const Vec<Dim> fv = terms::viscous_force<Dim>(k_.K, k_.mu, u_ji, r_ji, r2, gradW, V_j);
        const double mu_T_ij = std::min(terms::harmonic_mean(mu_T_i, mu_T(P.normD[j])), k_.mu_T_max);
        const Vec<Dim> ft = terms::viscous_force<Dim>(k_.K, mu_T_ij, u_ji, r_ji, r2, gradW, V_j);
        stiffness += F * V_j * (2.0 * delta_ij + k_.K * (k_.mu + mu_T_ij) / rho_i);
        drho_conv += c.convective;
        drho_ale += c.ale;
        drho_diff += d;
        f_p += fp;
        f_ale += fa;
        f_v += fv;
        f_t += ft;
        // Powers (per V_i): d(E_K)/dt = m u . du/dt = V_i u . f, d(E_C)/dt = V_i (p/rho) drho/dt.
        const double inviscid = u_i.dot(fp) + p_i / rho_i * c.convective;
        if (!ghost) {
          w[P_inviscid_fluid] += inviscid;
        } else {
          w[P_wall_pressure] += inviscid;
          w[P_viscous_wall] += u_i.dot(fv + ft);
          f_wall += fp + fa + fv + ft;
        }
        w[P_viscous] += u_i.dot(fv);
        w[P_turbulent] += u_i.dot(ft);
        w[P_diffusion] += p_i / rho_i * d;
        w[P_shifting] += u_i.dot(fa) + p_i / rho_i * c.ale;
        w[P_shift_mass] += p_i / rho_i * c.ale;
      });
      const Vec<Dim> f = f_p + f_ale + f_v + f_t;
      rates.drho[i] = drho_conv + drho_ale + drho_diff;
      rates.du[i] = f / rho_i + g;
      rates.dr[i] = u_i + du_i;
      const double m_i = P.m[i];
      for (auto& x : w) x *= V_i;
      // Particles moving with u + du change E_P = sum m g z by m g dw as well (part of P(du)).
      w[P_shifting] += m_i * k_.g * du_i[z];
      w[P_shift_potential] = m_i * k_.g * du_i[z];
      w[P_non_inertial] = -m_i * a_tank * u_i[z];
      for (std::size_t k = 0; k < n_powers; ++k) sum.powers[k] += w[k];
      if (k_.diagnostics) {
        diag_.wall_power[i] = w[P_wall_pressure];
        diag_.shift_power[i] = w[P_shifting];
        diag_.stiffness[i] = stiffness;
        diag_.acceleration[i] = rates.du[i].norm();
      }
      sum.f_ghost_z += V_i * f_wall[z];
      sum.M += m_i;
      sum.m_dw += m_i * rates.du[i][z];
      sum.max_acc = std::max(sum.max_acc, rates.du[i].norm());
      sum.max_visc = std::max(sum.max_visc, k_.mu + mu_T_i);
      sum.max_stiffness = std::max(sum.max_stiffness, stiffness);
      sum.n_free_surface += P.free_surface[i] ? 1 : 0;
      if (sum.bad == SIZE_MAX && !(std::isfinite(rates.drho[i]) && rates.du[i].allFinite() && rates.dr[i].allFinite()))
        sum.bad = i;
    }
  }
  StageReport rep;
  double M = 0, sum_m_dw = 0, f_ghost_z = 0;
  for (const BlockSums& sum : blocks) {
    for (std::size_t k = 0; k < n_powers; ++k) rep.powers[k] += sum.powers[k];
    f_ghost_z += sum.f_ghost_z;
    M += sum.M;
    sum_m_dw += sum.m_dw;
    rep.max_acc = std::max(rep.max_acc, sum.max_acc);
    rep.max_visc = std::max(rep.max_visc, sum.max_visc);
    rep.max_stiffness = std::max(rep.max_stiffness, sum.max_stiffness);
    rep.n_free_surface += sum.n_free_surface;
    if (const std::size_t i = sum.bad; i < n) {
      const char* field = !std::isfinite(rates.drho[i]) ? "drho/dt" : (!rates.du[i].allFinite() ? "du/dt" : "dr/dt");
      throw NonFiniteError(fmt::format("non-finite {} of particle id {} (index {}) at r = ({})", field, P.id[i], i,
                                       fmt::join(P.r[i].data(), P.r[i].data() + Dim, ", ")),
                           P.id[i], field);
    }
  }
  // The liquid pushes the tank with minus the force the ghosts exert on it.
  rep.Fz_pairs = -f_ghost_z;
  rep.Fz_momentum = -M * (k_.g + a_tank) - sum_m_dw;
  report = rep;
}

template <int Dim> void DeltaLesSph<Dim>::reframe(const Particles<Dim>& P, double a_from, double a_to,
                                                  Rates<Dim>& rates, StageReport& rep) const {
  constexpr int z = z_axis<Dim>;
  const double da = a_to - a_from;
  double M = 0, sum_m_w = 0, sum_m_dw = 0, max_acc = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) { // serial: sums in index order
    rates.du[i][z] -= da;                       // g_eff = -(g + a) e_z in (5)
    const double m = P.m[i];
    M += m;
    sum_m_w += m * P.u[i][z];
    sum_m_dw += m * rates.du[i][z];
    max_acc = std::max(max_acc, rates.du[i].norm());
  }
  rep.powers[P_non_inertial] = -a_to * sum_m_w;
  rep.Fz_momentum = -M * (k_.g + a_to) - sum_m_dw;
  rep.max_acc = max_acc;
}

template class DeltaLesSph<2>;
template class DeltaLesSph<3>;

} // namespace sloshsph
