#include "scheme/delta_les_sph.hpp"

#include "physics/terms.hpp"
#include "scheme/isa.hpp"
#include "scheme/terms/particle_rates.hpp"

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
  k.r2_min = 1e-18 * cfg.dr() * cfg.dr();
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
  double_pairs_ = cfg.scheme.pair_precision == PairPrecision::Double;
  init_pairs(pairs_single_);
  init_pairs(pairs_double_);
}

// The kernels' constants rounded to Real: F(r) = c_F t^3 and W(r) = a_n t^4 (2q + 1),
// t = 1 - r / (2h), kernel/wendland.hpp's with the constants folded.
template <int Dim> template <class Real> void DeltaLesSph<Dim>::init_pairs(PairStore<Real>& st) {
  const double h = kernel_.h();
  auto real = [](double x) { return static_cast<Real>(x); };
  st.gradient = {.inv_h = real(1.0 / h),
                 .c_F = real(kernel_.F(0.0)),
                 .l2_d = k_.l2,
                 .r2_min_d = k_.r2_min,
                 .terms = {.W_ratio = real(kernel_.W(0.0) / k_.W_dr), .R = real(k_.R), .n_shift = real(k_.n_shift)}};
  st.rates = {.inv_h = real(1.0 / h),
              .c_F = real(kernel_.F(0.0)),
              .l2_d = k_.l2,
              .r2_min_d = k_.r2_min,
              .terms = {.K = real(k_.K),
                        .mu = real(k_.mu),
                        .rho0 = real(k_.rho0),
                        .delta_max = real(k_.delta_max),
                        .mu_T_max = real(k_.mu_T_max),
                        .ale_self = real(k_.ale_difference ? 0.0 : 2.0)}};
}

template <int Dim> Mat<Dim> DeltaLesSph<Dim>::velocity_gradient(const Particles<Dim>& P, std::size_t i) const {
  // The gradient kernel's own sum for row i (the pass's bits), on the float copies of the last evaluate.
  return with_pairs([&](const auto& st) {
    using Terms = terms::GradientTerms<Dim, typename std::decay_t<decltype(st)>::Real, false>;
    typename Terms::Sums q;
    pair_rows_for<Terms>(active_isa())(st.fields(P, plates_), st.gradient, nl_.offsets(), nl_.rows(), i, i + 1, &q);
    const auto& s = terms::get<terms::GradientTermSums<terms::VelocityGradient<Dim, typename Terms::Real>>>(q.terms);
    Mat<Dim> S;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) S(a, b) = s.sum[a * Dim + b];
    return Mat<Dim>(S * unpack(L_inv_[i]));
  });
}

template <int Dim> double DeltaLesSph<Dim>::mu_T(double normD) const {
  return k_.les ? std::min(k_.rho0 * k_.CS_l2 * normD, k_.mu_T_max) : 0.0;
}

template <int Dim> void DeltaLesSph<Dim>::evaluate(Particles<Dim>& P, const WallModel<Dim>& walls,
                                                   const BodyForce<Dim>& f, Rates<Dim>& rates, StageReport& report) {
  timer_.mark(S_ghosts);
  check_state(P); // a non-finite input is named before it spreads to neighbours
  plates_ = walls.plate_view();
  // The list serves while nobody, on any rank, moved more than half the skin; else a new halo.
  const bool reuse = sync_->all(nl_.valid(P.r, P.n_owned, walls.image_stretch()));
  if (!reuse) sync_->plan(P, k_.l + k_.skin);
  sync_->state(P);
  equation_of_state(P);                      // p, V of the owned particles and the halo, eq. (3)
  if (reuse) walls.move_ghosts(P);           // the same ghosts at their sources' new images
  else walls.make_ghosts(P, k_.l + k_.skin); // ghosts of the owned and halo particles within l + skin
  walls.update_state(P, f);                  // ghost u, p, rho, V, m
  timer_.mark(S_neighbours);
  if (!reuse) {
    nl_.build(P.r, P.n_owned, k_.l, k_.skin, P.order.data()); // neighbours of the owned among all, by key
    ++builds_;
  }
  timer_.mark(S_gradient);
  gradient_pass(P); // L, lambda, <grad rho>^L, <grad u>^L, ||D||, shifting sums
  sync_->gradients(P);
  walls.update_gradients(P, f);
  timer_.mark(S_surface);
  if (!hold_shifting_) {
    surface_pass(P, walls);      // normals, free surface, du (eq. 9, docs/scheme.md section 3)
    walls.constrain_shifting(P); // the walls' condition on du (moving images at a curved face)
  } else {
    sync_->surface(P);
    walls.update_surface(P); // held: ghosts made since get their sources' flags and normals
  }
  sync_->shifting(P);
  walls.update_shifting(P);
  timer_.mark(S_rates);
  rates_pass(P, f, rates, report); // eq. (5) with (6) and (8); powers; loads
  timer_.stop();
}

template <int Dim> void DeltaLesSph<Dim>::check_state(const Particles<Dim>& P) const {
  std::size_t bad = P.n_owned;
  const char* field = nullptr;
  for (std::size_t i = 0; i < P.n_owned && !field; ++i) {
    field = !P.r[i].allFinite()                          ? "position"
            : !P.u[i].allFinite()                        ? "velocity"
            : !(std::isfinite(P.rho[i]) && P.rho[i] > 0) ? "density"
                                                         : nullptr;
    bad = i;
  }
  // Every rank throws, so that the run ends on all of them the same way.
  if (sync_->all(field == nullptr)) return;
  if (field)
    throw NonFiniteError(
        fmt::format("non-finite or non-positive {} of particle id {} (index {})", field, P.id[bad], bad), P.id[bad],
        field);
  throw NonFiniteError("non-finite or non-positive state on another rank", -1, "state");
}

template <int Dim> void DeltaLesSph<Dim>::equation_of_state(Particles<Dim>& P) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.wall_begin(); ++i) {
    P.p[i] = terms::pressure(P.rho[i], k_.rho0, k_.c0, k_.p_min);
    P.V[i] = P.m[i] / P.rho[i];
  }
}

// Renormalisation matrix and renormalised gradients (7); ||D|| for (6) and (8); the shifting
// velocity (9) with its limiter, into du (the surface pass then applies the free-surface treatment).
// The pair sums of each term (scheme/terms/gradient_terms.hpp) come from the pair kernel; what
// follows per particle is double.
template <int Dim> void DeltaLesSph<Dim>::gradient_pass(Particles<Dim>& P) {
  L_inv_.resize(P.n_owned);
  fill_state_inputs(P);
  // The terms are chosen once per call: the shifting sum only where du is made (not held), with
  // n = 4 without pow.
  with_pairs([&](const auto& st) {
    using Real = typename std::decay_t<decltype(st)>::Real;
    if (hold_shifting_ || !k_.shifting) gradient_blocks<false, true>(st, P);
    else if (st.gradient.terms.n_shift == Real(4)) gradient_blocks<true, true>(st, P);
    else gradient_blocks<true, false>(st, P);
  });
}

// The gradient pass's blocks for one list of terms: each block's rows from the pair kernel, then
// per particle L_i^-1, lambda_i, <grad rho>^L, ||D|| and, with Shifting, du.
template <int Dim> template <bool Shifting, bool N4, class Store>
void DeltaLesSph<Dim>::gradient_blocks(const Store& st, Particles<Dim>& P) {
  using Real = typename Store::Real;
  using Terms = terms::GradientTerms<Dim, Real, Shifting, N4>;
  const std::size_t n = P.n_owned;
  const PairRowsFn<Terms> kernel = pair_rows_for<Terms>(active_isa());
  const std::size_t n_blocks = (n + reduction_block - 1) / reduction_block;
  std::size_t pairs = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (std::size_t blk = 0; blk < n_blocks; ++blk) {
    const std::size_t i0 = blk * reduction_block, i1 = std::min(n, (blk + 1) * reduction_block);
    std::array<typename Terms::Sums, reduction_block> row;
    kernel(st.fields(P, plates_), st.gradient, nl_.offsets(), nl_.rows(), i0, i1, row.data());
    for (std::size_t i = i0; i < i1; ++i) {
      const typename Terms::Sums& q = row[i - i0];
      const auto& sL = terms::get<terms::GradientTermSums<terms::RenormalisationMatrix<Dim, Real>>>(q.terms);
      const auto& sS = terms::get<terms::GradientTermSums<terms::VelocityGradient<Dim, Real>>>(q.terms);
      const auto& sr = terms::get<terms::GradientTermSums<terms::DensityGradient<Dim, Real>>>(q.terms);
      pairs += q.count;
      Mat<Dim> L, S;
      Vec<Dim> s_rho;
      std::size_t c = 0;
      for (int a = 0; a < Dim; ++a) {
        for (int b = a; b < Dim; ++b) L(a, b) = L(b, a) = sL.sum[c++];
        for (int b = 0; b < Dim; ++b) S(a, b) = sS.sum[a * Dim + b];
        s_rho[a] = sr.sum[a];
      }
      const double lam = q.count > static_cast<std::size_t>(Dim) ? smallest_eigenvalue<Dim>(L) : 0.0;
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
      if constexpr (Shifting) {
        const auto& sh = terms::get<terms::GradientTermSums<terms::ShiftingSum<Dim, Real, N4>>>(q.terms);
        const Vec<Dim> du_star = -k_.U_max * k_.l * Eigen::Map<const Vec<Dim>>(sh.sum.data());
        const double mag = du_star.norm();
        if (mag > 0) du = std::min({mag, 0.5 * sh.max[0], 0.5 * k_.U_max}) / mag * du_star;
      }
      P.du[i] = du;
    }
  }
  pair_count_ += static_cast<double>(pairs);
}

// The float copies of what the pair kernels read of every particle (scheme/pair_kernels.hpp): the
// state and the wall condition, before the gradient pass.
template <int Dim> void DeltaLesSph<Dim>::fill_state_inputs(const Particles<Dim>& P) const {
  with_pairs([&](auto& st) {
    using Real = typename std::decay_t<decltype(st)>::Real;
    const std::size_t N = P.size();
    PairInputs<Dim, Real>& in = st.in;
    in.for_each_array([N](std::vector<Real>& v) { resize_with_headroom(v, N); });
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < N; ++j) {
      const bool wall = !fluid(P, j);
      // The velocity the inviscid terms see: in the wall range, the one the wall model chose.
      const Vec<Dim>& u_inv = j >= P.wall_begin() ? P.u_inviscid[j] : P.u[j];
      for (int a = 0; a < Dim; ++a) {
        in.u[a][j] = static_cast<Real>(P.u[j][a]);
        in.u_inv[a][j] = static_cast<Real>(u_inv[a]);
      }
      in.rho_dev[j] = static_cast<Real>(P.rho[j] - k_.rho0);
      in.p[j] = static_cast<Real>(P.p[j]);
      in.V[j] = static_cast<Real>(P.V[j]);
      in.wall[j] = wall ? Real(1) : Real(0);
    }
  });
}

// ... and what the gradient and surface passes made, before the rates pass.
template <int Dim> void DeltaLesSph<Dim>::fill_gradient_inputs(const Particles<Dim>& P) const {
  with_pairs([&](auto& st) {
    using Real = typename std::decay_t<decltype(st)>::Real;
    const std::size_t N = P.size();
    PairInputs<Dim, Real>& in = st.in;
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < N; ++j) {
      for (int a = 0; a < Dim; ++a) {
        in.du[a][j] = static_cast<Real>(P.du[j][a]);
        in.grad_rho[a][j] = static_cast<Real>(P.grad_rho[j][a]);
      }
      in.mu_T[j] = static_cast<Real>(mu_T(P.normD[j]));
      in.nu_d[j] = static_cast<Real>(k_.Cd_l2 * P.normD[j]);
    }
  });
}

template <int Dim> void DeltaLesSph<Dim>::StageSums::merge(const StageSums& o) {
  for (std::size_t k = 0; k < n_powers; ++k) powers[k].merge(o.powers[k]);
  for (int a = 0; a < Dim; ++a) {
    f_ghost[a].merge(o.f_ghost[a]);
    m_du[a].merge(o.m_du[a]);
    m_f[a].merge(o.m_f[a]);
  }
  for (int a = 0; a < 3; ++a) {
    moment[a].merge(o.moment[a]);
    moment_balance[a].merge(o.moment_balance[a]);
  }
  M.merge(o.M);
  max_acc = std::max(max_acc, o.max_acc);
  max_visc = std::max(max_visc, o.max_visc);
  max_stiffness = std::max(max_stiffness, o.max_stiffness);
  n_free_surface += o.n_free_surface;
  bad = std::min(bad, o.bad);
}

// The rates pass for one list of terms: each block's rows from the rates kernel, then per particle
// its rates and powers into the thread's sums, merged into total (exact: in any order).
template <int Dim> template <class Terms, class Store>
void DeltaLesSph<Dim>::rates_blocks(const Store& st, const Particles<Dim>& P, const BodyForce<Dim>& f,
                                    Rates<Dim>& rates, StageSums& total) const {
  const std::size_t n = P.n_owned;
  const Vec<Dim>& g = f.g;
  const Vec<Dim>& A = f.A;
  constexpr int z = z_axis<Dim>;
  const PairRowsFn<Terms> kernel = pair_rows_for<Terms>(active_isa());
  const std::size_t n_blocks = (n + reduction_block - 1) / reduction_block;
#pragma omp parallel
  {
    StageSums sum;
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < n_blocks; ++b) {
      const std::size_t i0 = b * reduction_block, i1 = std::min(n, (b + 1) * reduction_block);
      std::array<typename Terms::Sums, reduction_block> row;
      kernel(st.fields(P, plates_), st.rates, nl_.offsets(), nl_.rows(), i0, i1, row.data());
      for (std::size_t i = i0; i < i1; ++i) {
        const typename Terms::Sums& q = row[i - i0];
        const double rho_i = P.rho[i], V_i = P.V[i], e_i = P.p[i] / rho_i, m_i = P.m[i];
        const Vec<Dim>& u_i = P.u[i];
        const Vec<Dim>& du_i = P.du[i];
        // The potential energy moved by du: m g du_z, or -m g_t . du for a tank that turns.
        const double g_pot = f.turning ? 1.0 : k_.g, dw_pot = f.turning ? -f.g_t.dot(du_i) : du_i[z];
        terms::ParticleRates<Dim> t = terms::particle_rates(Terms{}, q, {u_i, e_i, V_i, m_i, g_pot, dw_pot});
        rates.drho[i] = t.drho;
        rates.dr[i] = u_i + du_i;
        PowerArray& w = t.w;
        if (!f.turning) {
          rates.du[i] = t.f / rho_i + g;
          // P_NI = u_i . (-m_i A), axis by axis in the order z, x[, y]: for the heave alone exactly
          // -m_i a_tank w_i, the other terms adding zero.
          w[P_non_inertial] = -m_i * A[z] * u_i[z];
          for (int a = 0; a < z; ++a) w[P_non_inertial] += -m_i * A[a] * u_i[a];
        } else {
          const Vec<Dim> f_r = f.at(P.r[i]), f_u = f.coriolis(u_i);
          rates.du[i] = t.f / rho_i + f_r + f_u;
          // The body force of (5) is f_NI(r, u) (tank/frame.hpp); P_NI, the frame's part of P_ext in
          // (11), is u . (-A - alpha x rho - Omega x (Omega x rho)): Coriolis does no work, left out.
          w[P_non_inertial] = m_i * u_i.dot(f_r - f.g_t);
          w[P_gravity_turn] = -m_i * f.dg_t.dot(P.r[i]); // E_P = -sum m g_t . r changes as g_t turns
          for (int a = 0; a < Dim; ++a) sum.m_f[a].add(m_i * (f_r[a] + f_u[a]));
          const Vec3 arm = to_3d<Dim>(Vec<Dim>(P.r[i] - f.pivot));
          const Vec3 m_O = arm.cross(to_3d<Dim>(Vec<Dim>(V_i * t.f_wall)));
          // The angular-momentum balance's share: the moment of m (du/dt - f_NI), the force of
          // the walls and of the other particles on this one.
          const Vec3 m_b = arm.cross(to_3d<Dim>(Vec<Dim>(m_i * (rates.du[i] - f_r - f_u))));
          for (int a = 0; a < 3; ++a) {
            sum.moment[a].add(m_O[a]);
            sum.moment_balance[a].add(m_b[a]);
          }
        }
        for (std::size_t k = 0; k < n_powers; ++k) sum.powers[k].add(w[k]);
        const double mu_T_i = mu_T(P.normD[i]);
        if (k_.diagnostics) {
          diag_.wall_power[i] = w[P_wall_pressure];
          diag_.shift_power[i] = w[P_shifting];
          diag_.stiffness[i] = q.stiffness;
          diag_.acceleration[i] = rates.du[i].norm();
        }
        // The loads along every axis only where they are written (a tank that translates or
        // turns): the heave needs z alone, and the exact sums are a part of this loop's cost.
        for (int a = f.all_axes ? 0 : z; a < Dim; ++a) {
          sum.f_ghost[a].add(V_i * t.f_wall[a]);
          sum.m_du[a].add(m_i * rates.du[i][a]);
        }
        sum.M.add(m_i);
        sum.max_acc = std::max(sum.max_acc, rates.du[i].norm());
        sum.max_visc = std::max(sum.max_visc, k_.mu + mu_T_i);
        sum.max_stiffness = std::max(sum.max_stiffness, q.stiffness);
        sum.n_free_surface += P.free_surface[i] ? 1 : 0;
        if (sum.bad == SIZE_MAX &&
            !(std::isfinite(rates.drho[i]) && rates.du[i].allFinite() && rates.dr[i].allFinite()))
          sum.bad = i;
      }
    }
#pragma omp critical(sloshsph_rates_sums)
    total.merge(sum);
  }
}

// Continuity and momentum (5) with density diffusion (6) and viscosity (8): the pair sums of each
// term (scheme/terms/rates_terms.hpp) from the rates kernel; from them, per particle, the rates,
// the powers of docs/scheme.md section 6 (each term's u_i . f and (p_i / rho_i) drho/dt, fluid and
// wall pairs apart where it says) and the wall loads (terms::particle_rates).
template <int Dim> void DeltaLesSph<Dim>::rates_pass(const Particles<Dim>& P, const BodyForce<Dim>& f,
                                                     Rates<Dim>& rates, StageReport& report) const {
  const std::size_t n = P.n_owned;
  rates.resize(n);
  fill_gradient_inputs(P);
  if (k_.diagnostics) {
    diag_.wall_power.resize(n);
    diag_.shift_power.resize(n);
    diag_.stiffness.resize(n);
    diag_.acceleration.resize(n);
  }
  // The terms are chosen once per call: density diffusion and shifting on or off.
  StageSums sum;
  with_pairs([&](const auto& st) {
    using Real = typename std::decay_t<decltype(st)>::Real;
    if (k_.diffusion) {
      if (k_.shifting) rates_blocks<terms::RatesTerms<Dim, Real, true, true>>(st, P, f, rates, sum);
      else rates_blocks<terms::RatesTerms<Dim, Real, true, false>>(st, P, f, rates, sum);
    } else {
      if (k_.shifting) rates_blocks<terms::RatesTerms<Dim, Real, false, true>>(st, P, f, rates, sum);
      else rates_blocks<terms::RatesTerms<Dim, Real, false, false>>(st, P, f, rates, sum);
    }
  });
  // Across ranks: the same sums and extrema on every one; a non-finite rate on any rank ends the
  // stage on all (NonFiniteError), so that they fail together.
  {
    constexpr std::size_t f0 = n_powers, d0 = f0 + Dim, b0 = d0 + Dim, o0 = b0 + Dim, q0 = o0 + 3, m0 = q0 + 3;
    std::array<ExactSum, m0 + 2> all;
    for (std::size_t k = 0; k < n_powers; ++k) all[k] = sum.powers[k];
    for (int a = 0; a < Dim; ++a) {
      all[f0 + a] = sum.f_ghost[a];
      all[d0 + a] = sum.m_du[a];
      all[b0 + a] = sum.m_f[a];
    }
    for (int a = 0; a < 3; ++a) {
      all[o0 + a] = sum.moment[a];
      all[q0 + a] = sum.moment_balance[a];
    }
    all[m0] = sum.M;
    all[m0 + 1].add(double(sum.n_free_surface));
    sync_->sum(all.data(), all.size());
    for (std::size_t k = 0; k < n_powers; ++k) sum.powers[k] = all[k];
    for (int a = 0; a < Dim; ++a) {
      sum.f_ghost[a] = all[f0 + a];
      sum.m_du[a] = all[d0 + a];
      sum.m_f[a] = all[b0 + a];
    }
    for (int a = 0; a < 3; ++a) {
      sum.moment[a] = all[o0 + a];
      sum.moment_balance[a] = all[q0 + a];
    }
    sum.M = all[m0];
    sum.n_free_surface = static_cast<std::size_t>(all[m0 + 1].value());
    double x[4] = {sum.max_acc, sum.max_visc, sum.max_stiffness, sum.bad < n ? 1.0 : 0.0};
    sync_->max(x, 4);
    sum.max_acc = x[0];
    sum.max_visc = x[1];
    sum.max_stiffness = x[2];
    if (x[3] > 0 && sum.bad >= n) throw NonFiniteError("non-finite rate on another rank", -1, "rates");
  }
  if (const std::size_t i = sum.bad; i < n) {
    const char* field = !std::isfinite(rates.drho[i]) ? "drho/dt" : (!rates.du[i].allFinite() ? "du/dt" : "dr/dt");
    throw NonFiniteError(fmt::format("non-finite {} of particle id {} (index {}) at r = ({})", field, P.id[i], i,
                                     fmt::join(P.r[i].data(), P.r[i].data() + Dim, ", ")),
                         P.id[i], field);
  }
  StageReport rep;
  for (std::size_t k = 0; k < n_powers; ++k) rep.powers[k] = sum.powers[k].value();
  rep.max_acc = sum.max_acc;
  rep.max_visc = sum.max_visc;
  rep.max_stiffness = sum.max_stiffness;
  rep.n_free_surface = sum.n_free_surface;
  constexpr int z = z_axis<Dim>;
  const double M = sum.M.value();
  // The liquid pushes the tank with minus the force the ghosts exert on it; the momentum balance
  // of the liquid in the inertial frame gives the same, M g_eff - sum m du/dt.
  // For a tank that turns the body force varies over the particles: the balance is
  // sum m f_NI(r, u) - sum m du/dt.
  const Vec<Dim>& A = f.A;
  rep.Fz_pairs = -sum.f_ghost[z].value();
  rep.Fz_momentum = f.turning ? sum.m_f[z].value() - sum.m_du[z].value() : -M * (k_.g + A[z]) - sum.m_du[z].value();
  for (int a = 0; a < z; ++a) {
    rep.Fxy_pairs[a] = 0.0 - sum.f_ghost[a].value(); // 0 - x: no "-0" in the outputs
    rep.Fxy_momentum[a] = f.turning ? sum.m_f[a].value() - sum.m_du[a].value() : -M * A[a] - sum.m_du[a].value();
  }
  // The moment likewise: from the pairs, and from the balance -sum (r - r_O) x m (du/dt - f_NI),
  // which also holds the moment of the liquid's own pair forces: zero for central ones (pressure
  // and viscosity, eq. 5 and 8), not for the ALE momentum term, whose pair force is along u.
  for (int a = 0; a < 3; ++a) {
    rep.moment[a] = 0.0 - sum.moment[a].value(); // the liquid's on the tank
    rep.moment_balance[a] = 0.0 - sum.moment_balance[a].value();
  }
  report = rep;
}

template <int Dim> void DeltaLesSph<Dim>::reframe(const Particles<Dim>& P, double a_from, double a_to,
                                                  Rates<Dim>& rates, StageReport& rep) const {
  constexpr int z = z_axis<Dim>;
  const double da = a_to - a_from;
  ExactSum M, sum_m_w, sum_m_dw; // as in the rates pass: independent of the split
  double max_acc = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    rates.du[i][z] -= da; // g_eff = -(g + a) e_z in (5)
    const double m = P.m[i];
    M.add(m);
    sum_m_w.add(m * P.u[i][z]);
    sum_m_dw.add(m * rates.du[i][z]);
    max_acc = std::max(max_acc, rates.du[i].norm());
  }
  std::array<ExactSum, 3> all{M, sum_m_w, sum_m_dw};
  sync_->sum(all.data(), all.size());
  sync_->max(&max_acc, 1);
  rep.powers[P_non_inertial] = -a_to * all[1].value();
  rep.Fz_momentum = -all[0].value() * (k_.g + a_to) - all[2].value();
  rep.max_acc = max_acc;
}

template class DeltaLesSph<2>;
template class DeltaLesSph<3>;

} // namespace sloshsph
