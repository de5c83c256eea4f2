// The pair kernels' bodies, compiled once per instruction set: each pair_kernels_<isa>.cpp defines
// SLOSHSPH_ISA_NS and includes this file (CMakeLists.txt gives each its -march). Every operation
// is an IEEE float operation on one lane, with no contraction into FMA and no reassociation, so
// all builds give the same bits; only how many lanes run at once differs.
#include "scheme/pair_kernels.hpp"

#include <algorithm>
#include <cmath>

#ifndef SLOSHSPH_ISA_NS
#error "define SLOSHSPH_ISA_NS before including pair_kernels.ipp"
#endif

namespace sloshsph::SLOSHSPH_ISA_NS {
namespace {

constexpr int W = rates_lanes;

// 2ab / (a + b), zero when both are zero (eqs. 6 and 8), as terms::harmonic_mean.
template <class Real> inline Real harmonic_mean(Real a, Real b) {
  const Real s = a + b;
  // Divided unconditionally (by 1 where s = 0), then selected: a division under a condition is
  // control flow that only masked vector units (AVX-512) can vectorise.
  const Real h = Real(2) * a * b / (s > Real(0) ? s : Real(1));
  return s > Real(0) ? h : Real(0);
}

// Per-lane partial sums of one row.
template <int Dim, class Real> struct Lanes {
  Real conv_fluid[W], conv_wall[W], ale[W], diffusion[W], stiffness[W];
  Real fp_fluid[Dim][W], fp_wall[Dim][W], fa_fluid[Dim][W], fa_wall[Dim][W];
  Real fv_fluid[Dim][W], fv_wall[Dim][W], ft_fluid[Dim][W], ft_wall[Dim][W];
};

// Sums the lanes in double, in lane order (the same on every instruction set).
template <class Real> inline double lane_sum(const Real (&x)[W]) {
  double s = 0;
  for (int k = 0; k < W; ++k) s += static_cast<double>(x[k]);
  return s;
}

// The next block of a row's neighbours within the support, in row order, into idx (padded with i
// itself: at r = 0 every term is zero); returns how many are real. The test is in double on the
// particles' own positions, the pass loops' test before the kernels, so the lane each pair lands
// in depends only on the pairs within the support: not on the list's skin, nor on when it was built
// (restarts stay bitwise), and the skin shell costs no lane.
template <int Dim> [[gnu::always_inline]] inline int next_block(const double* pos, const double (&x_i)[Dim],
                                                                double r2_min, double l2, std::size_t i,
                                                                NeighbourRow& row, unsigned (&idx)[W]) {
  int m = 0;
  for (unsigned j; m < W && row.next(j);) {
    double r2 = 0;
    for (int a = 0; a < Dim; ++a) {
      const double d = pos[std::size_t{j} * Dim + a] - x_i[a];
      r2 += d * d;
    }
    idx[m] = j;
    m += (r2 >= r2_min && r2 < l2) ? 1 : 0;
  }
  for (int l = m; l < W; ++l) idx[l] = static_cast<unsigned>(i);
  return m;
}

// Per-lane partial sums of one gradient row.
template <int Dim, class Real> struct GradientLanes {
  Real L[Dim * (Dim + 1) / 2][W], S[Dim][Dim][W], s_rho[Dim][W], shift[Dim][W], max_u[W];
};

template <int Dim, class Real, bool Shifting, bool N4>
void gradient_row(const PairFields<Dim, Real>& f, const GradientKernelConstants<Real>& k, std::size_t i,
                  NeighbourRow row, GradientSums<Dim>& out) {
  double x_i[Dim];
  Real u_i[Dim];
  const Real* uv[Dim];
  for (int a = 0; a < Dim; ++a) {
    x_i[a] = f.r[i * Dim + a];
    u_i[a] = f.u[a][i];
    uv[a] = f.u[a];
  }
  const double* const pos = f.r;
  const Real *const dev = f.rho_dev, *const Vv = f.V;
  const Real dev_i = dev[i];
  const Real inv_h = k.inv_h, c_F = k.c_F, W_ratio = k.W_ratio, R = k.R;
  const Real n_shift = k.n_shift;
  GradientLanes<Dim, Real> s{};
  unsigned idx[W];
  std::size_t count = 0;
  for (int m; (m = next_block<Dim>(pos, x_i, k.r2_min_d, k.l2_d, i, row, idx)) > 0;) {
    count += static_cast<std::size_t>(m);
#pragma omp simd
    for (int l = 0; l < W; ++l) {
      const unsigned j = idx[l];
      Real r[Dim], r2 = Real(0.0);
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) {
        r[a] = static_cast<Real>(pos[std::size_t{j} * Dim + a] - x_i[a]);
        r2 = r2 + r[a] * r[a];
      }
      const bool in = l < m;                                         // else padding
      const Real q = in ? std::sqrt(r2) * inv_h : Real(2.0);         // sqrt(0) = 0 for padding: no trap
      const Real t = std::max(Real(1.0) - Real(0.5) * q, Real(0.0)); // 0 for padding
      const Real F = c_F * (t * t * t);
      const Real V_j = Vv[j];
      Real gW[Dim], u_ji[Dim];
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) {
        gW[a] = F * r[a];
        u_ji[a] = uv[a][j] - u_i[a];
      }
      // (7): L_i, the sums of <grad u>^L_i and <grad rho>^L_i.
      const Real FV = F * V_j;
      int c = 0;
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a)
#pragma GCC unroll 3
        for (int b2 = a; b2 < Dim; ++b2) s.L[c++][l] += FV * (r[a] * r[b2]);
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a)
#pragma GCC unroll 3
        for (int b2 = 0; b2 < Dim; ++b2) s.S[a][b2][l] += (u_ji[a] * gW[b2]) * V_j;
      const Real drV = (dev[j] - dev_i) * V_j;
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) s.s_rho[a][l] += drV * gW[a];
      if constexpr (Shifting) {
        // (9): [1 + R (W_ij / W(dr))^n] gradW V_j; n = 4 (the paper's) without pow, which would
        // keep the loop from being vectorised.
        const Real x = W_ratio * ((t * t) * (t * t)) * (Real(2.0) * q + Real(1.0));
        Real xn;
        if constexpr (N4) xn = (x * x) * (x * x);
        else xn = std::pow(x, n_shift);
        const Real c9 = (Real(1.0) + R * xn) * V_j;
        Real u2 = Real(0.0);
#pragma GCC unroll 3
        for (int a = 0; a < Dim; ++a) {
          s.shift[a][l] += c9 * gW[a];
          u2 = u2 + u_ji[a] * u_ji[a];
        }
        const Real u_norm = std::sqrt(u2);
        s.max_u[l] = std::max(s.max_u[l], in ? u_norm : Real(0.0));
      }
    }
  }
  for (int c = 0; c < Dim * (Dim + 1) / 2; ++c) out.L[c] = lane_sum(s.L[c]);
  for (int a = 0; a < Dim; ++a) {
    for (int b2 = 0; b2 < Dim; ++b2) out.S[a][b2] = lane_sum(s.S[a][b2]);
    out.s_rho[a] = lane_sum(s.s_rho[a]);
    out.shift[a] = lane_sum(s.shift[a]);
  }
  Real mu = Real(0.0);
  for (int l = 0; l < W; ++l) mu = std::max(mu, s.max_u[l]);
  out.max_u = mu;
  out.count = count;
}

template <int Dim, class Real, bool Shifting, bool N4 = true>
void gradient_rows_of(const PairFields<Dim, Real>& f, const GradientKernelConstants<Real>& k,
                      const std::size_t* offsets, const std::uint8_t* rows, std::size_t i0, std::size_t i1,
                      GradientSums<Dim>* out) {
  for (std::size_t i = i0; i < i1; ++i)
    gradient_row<Dim, Real, Shifting, N4>(f, k, i, NeighbourRow(rows + offsets[i], rows + offsets[i + 1]), out[i - i0]);
}

} // namespace

template <int Dim, class Real> void gradient_rows(const PairFields<Dim, Real>& f,
                                                  const GradientKernelConstants<Real>& k, bool shifting,
                                                  const std::size_t* offsets, const std::uint8_t* rows, std::size_t i0,
                                                  std::size_t i1, GradientSums<Dim>* out) {
  const auto kernel = !shifting              ? gradient_rows_of<Dim, Real, false>
                      : k.n_shift == Real(4) ? gradient_rows_of<Dim, Real, true, true>
                                             : gradient_rows_of<Dim, Real, true, false>;
  kernel(f, k, offsets, rows, i0, i1, out);
}

namespace {

template <int Dim, class Real, bool Diffusion, bool Shifting>
void rates_row(const PairFields<Dim, Real>& f, const RatesKernelConstants<Real>& k, std::size_t i, NeighbourRow row,
               RowSums<Dim>& out) {
  double x_i[Dim];
  Real u_i[Dim], du_i[Dim], gr_i[Dim];
  for (int a = 0; a < Dim; ++a) {
    x_i[a] = f.r[i * Dim + a];
    u_i[a] = f.u[a][i];
    du_i[a] = f.du[a][i];
    gr_i[a] = f.grad_rho[a][i];
  }
  const Real rho_i = static_cast<Real>(f.rho[i]), dev_i = f.rho_dev[i], p_i = f.p[i];
  const Real inv_rho_i = Real(1.0) / rho_i, mu_T_i = f.mu_T[i], nu_d_i = f.nu_d[i];
  // The field pointers as locals: loop-invariant for the vectoriser.
  const double* const pos = f.r;
  const Real *uv[Dim], *ui[Dim], *dv[Dim], *gv[Dim];
  for (int a = 0; a < Dim; ++a) {
    uv[a] = f.u[a];
    ui[a] = f.u_inv[a];
    dv[a] = f.du[a];
    gv[a] = f.grad_rho[a];
  }
  const Real *const dev = f.rho_dev, *const pv = f.p, *const Vv = f.V, *const mtv = f.mu_T, *const ndv = f.nu_d,
                    *const wv = f.wall;
  // The constants as locals too (a load through k inside a condition would be a masked load).
  const Real inv_h = k.inv_h, c_F = k.c_F, K = k.K, mu = k.mu, rho0 = k.rho0;
  const Real delta_max = k.delta_max, mu_T_max = k.mu_T_max, ale_self = k.ale_self;
  Lanes<Dim, Real> s{};
  unsigned idx[W];
  for (int m; (m = next_block<Dim>(pos, x_i, k.r2_min_d, k.l2_d, i, row, idx)) > 0;) {
#pragma omp simd
    for (int l = 0; l < W; ++l) {
      const unsigned j = idx[l];
      Real r[Dim], r2 = Real(0.0);
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) {
        r[a] = static_cast<Real>(pos[std::size_t{j} * Dim + a] - x_i[a]); // x_ji, differenced in double
        r2 = r2 + r[a] * r[a];
      }
      // Padding lanes have F = 0: every term below is zero.
      const bool in = l < m;
      const Real r2_safe = in ? r2 : Real(1.0);
      const Real r_safe = std::sqrt(r2_safe);
      const Real t = in ? std::max(Real(1.0) - Real(0.5) * (r_safe * inv_h), Real(0.0)) : Real(0.0);
      const Real F = c_F * (t * t * t); // -W'(r)/r, kernel/wendland.hpp
      const Real inv_r2 = Real(1.0) / r2_safe;
      const Real V_j = Vv[j], wall = wv[j], fluid = Real(1.0) - wall;
      Real gW[Dim];
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) gW[a] = F * r[a];
      // (5) continuity, Lagrangian part, with the inviscid velocity u_j_inv - u_i.
      Real uinv_gW = Real(0.0), uji_r = Real(0.0);
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) {
        uinv_gW = uinv_gW + (ui[a][j] - u_i[a]) * gW[a];
        uji_r = uji_r + (uv[a][j] - u_i[a]) * r[a];
      }
      const Real conv = -rho_i * uinv_gW * V_j;
      s.conv_fluid[l] += conv * fluid;
      s.conv_wall[l] += conv * wall;
      const Real drho_ji = dev[j] - dev_i; // rho_j - rho_i
      // (6): delta_ij psi_ji . gradW V_j, with psi_ji . gradW = 2 jump F (r_ji . r_ji / r^2 = 1).
      Real delta = Real(0.0);
      if constexpr (Diffusion) {
        delta = std::min(harmonic_mean(nu_d_i, ndv[j]), delta_max);
        Real gr_r = Real(0.0);
#pragma GCC unroll 3
        for (int a = 0; a < Dim; ++a) gr_r = gr_r + (gr_i[a] + gv[a][j]) * r[a];
        const Real jump = drho_ji - Real(0.5) * gr_r;
        s.diffusion[l] += delta * Real(2.0) * jump * F * V_j;
      }
      // (5) momentum, pressure part: -(p_i + p_j) gradW V_j.
      const Real pV = -(p_i + pv[j]) * V_j;
      // (8): K visc pi_ij gradW V_j with pi_ij = u_ji . r_ji / r^2, for mu and for mu^T_ij (capped).
      const Real mu_T_ij = std::min(harmonic_mean(mu_T_i, mtv[j]), mu_T_max);
      const Real pi_V = uji_r * inv_r2 * V_j;
      const Real cv = K * mu * pi_V, ct = K * mu_T_ij * pi_V;
      s.stiffness[l] += F * V_j * (Real(2.0) * delta + K * (mu + mu_T_ij) * inv_rho_i);
      // (5) ALE parts: continuity [-rho_i du_ji + rho_j du_j + rho_i du_i] . gradW V_j, written as
      // [(rho_j - rho_i) du_j + ale_self rho_i du_i] . gradW V_j (ale_self = 2); momentum
      // rho0 (u_j (du_j . gradW) + u_i (du_i . gradW)) V_j with the inviscid u_j.
      Real du_j_gW = Real(0.0), du_i_gW = Real(0.0);
      if constexpr (Shifting) {
#pragma GCC unroll 3
        for (int a = 0; a < Dim; ++a) {
          du_j_gW = du_j_gW + dv[a][j] * gW[a];
          du_i_gW = du_i_gW + du_i[a] * gW[a];
        }
        s.ale[l] += (drho_ji * du_j_gW + ale_self * rho_i * du_i_gW) * V_j;
      }
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) {
        const Real fp = pV * gW[a], fv = cv * gW[a], ft = ct * gW[a];
        s.fp_fluid[a][l] += fp * fluid;
        s.fp_wall[a][l] += fp * wall;
        s.fv_fluid[a][l] += fv * fluid;
        s.fv_wall[a][l] += fv * wall;
        s.ft_fluid[a][l] += ft * fluid;
        s.ft_wall[a][l] += ft * wall;
        if constexpr (Shifting) {
          const Real fa = rho0 * V_j * (ui[a][j] * du_j_gW + u_i[a] * du_i_gW);
          s.fa_fluid[a][l] += fa * fluid;
          s.fa_wall[a][l] += fa * wall;
        }
      }
    }
  }
  out.conv_fluid = lane_sum(s.conv_fluid);
  out.conv_wall = lane_sum(s.conv_wall);
  out.ale = lane_sum(s.ale);
  out.diffusion = lane_sum(s.diffusion);
  out.stiffness = lane_sum(s.stiffness);
  for (int a = 0; a < Dim; ++a) {
    out.fp_fluid[a] = lane_sum(s.fp_fluid[a]);
    out.fp_wall[a] = lane_sum(s.fp_wall[a]);
    out.fa_fluid[a] = lane_sum(s.fa_fluid[a]);
    out.fa_wall[a] = lane_sum(s.fa_wall[a]);
    out.fv_fluid[a] = lane_sum(s.fv_fluid[a]);
    out.fv_wall[a] = lane_sum(s.fv_wall[a]);
    out.ft_fluid[a] = lane_sum(s.ft_fluid[a]);
    out.ft_wall[a] = lane_sum(s.ft_wall[a]);
  }
}

template <int Dim, class Real, bool Diffusion, bool Shifting>
void rates_rows_of(const PairFields<Dim, Real>& f, const RatesKernelConstants<Real>& k, const std::size_t* offsets,
                   const std::uint8_t* rows, std::size_t i0, std::size_t i1, RowSums<Dim>* out) {
  for (std::size_t i = i0; i < i1; ++i)
    rates_row<Dim, Real, Diffusion, Shifting>(f, k, i, NeighbourRow(rows + offsets[i], rows + offsets[i + 1]),
                                              out[i - i0]);
}

} // namespace

// The term set is chosen once per call: an absent term is a variant without it, not a test per pair.
template <int Dim, class Real> void rates_rows(const PairFields<Dim, Real>& f, const RatesKernelConstants<Real>& k,
                                               const std::size_t* offsets, const std::uint8_t* rows, std::size_t i0,
                                               std::size_t i1, RowSums<Dim>* out) {
  if (k.diffusion)
    (k.shifting ? rates_rows_of<Dim, Real, true, true> : rates_rows_of<Dim, Real, true, false>)(f, k, offsets, rows, i0,
                                                                                                i1, out);
  else
    (k.shifting ? rates_rows_of<Dim, Real, false, true> : rates_rows_of<Dim, Real, false, false>)(f, k, offsets, rows,
                                                                                                  i0, i1, out);
}

#define SLOSHSPH_INSTANTIATE(Dim, Real)                                                                            \
  template void gradient_rows<Dim, Real>(const PairFields<Dim, Real>&, const GradientKernelConstants<Real>&, bool, \
                                         const std::size_t*, const std::uint8_t*, std::size_t, std::size_t,        \
                                         GradientSums<Dim>*);                                                      \
  template void rates_rows<Dim, Real>(const PairFields<Dim, Real>&, const RatesKernelConstants<Real>&,             \
                                      const std::size_t*, const std::uint8_t*, std::size_t, std::size_t,           \
                                      RowSums<Dim>*);
SLOSHSPH_INSTANTIATE(2, float)
SLOSHSPH_INSTANTIATE(3, float)
SLOSHSPH_INSTANTIATE(2, double)
SLOSHSPH_INSTANTIATE(3, double)
#undef SLOSHSPH_INSTANTIATE

} // namespace sloshsph::SLOSHSPH_ISA_NS
