// The pair kernels' bodies, compiled once per instruction set: each pair_kernels_<isa>.cpp defines
// SLOSHSPH_ISA_NS and includes this file (CMakeLists.txt gives each its -march). Every operation
// is an IEEE float operation on one lane, with no contraction into FMA and no reassociation, so
// all builds give the same bits; only how many lanes run at once differs.
#include "scheme/pair_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#ifndef SLOSHSPH_ISA_NS
#error "define SLOSHSPH_ISA_NS before including pair_kernels.ipp"
#endif

namespace sloshsph::SLOSHSPH_ISA_NS {
namespace {

constexpr int W = rates_lanes;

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

// The lanes of a row: one array of W per part of a term's sums, the terms' parts one after the
// other in the list's order (one plain array, as the vectoriser likes it).
constexpr int lane_rows(terms::Sum s, int n) { return s == terms::Sum::all ? n : s == terms::Sum::split ? 2 * n : 0; }
template <class Term> constexpr int term_rows = lane_rows(Term::drho_sum, 1) + lane_rows(Term::force_sum, Term::dim);
template <class... Terms> constexpr int lane_rows_of = (0 + ... + term_rows<Terms>);
// The first row of term T of the list Terms.
template <class T, class... Terms> constexpr int first_row() {
  int r = 0;
  bool found = false;
  ((found = found || std::is_same_v<T, Terms>, r += found ? 0 : term_rows<Terms>), ...);
  return r;
}

// One part's values into its lanes (rows [row, row + N), or [row, row + 2N) for fluid, then wall).
template <terms::Sum S, int N, class Real, class Value>
inline void add(Real (*s)[W], int row, int l, const Value& v, Real fluid, Real wall) {
#pragma GCC unroll 3
  for (int n = 0; n < N; ++n) {
    if constexpr (S == terms::Sum::all) s[row + n][l] += v[n];
    if constexpr (S == terms::Sum::split) {
      s[row + n][l] += v[n] * fluid;
      s[row + N + n][l] += v[n] * wall;
    }
  }
}
template <terms::Sum S, int N, class Real>
inline void sum_lanes(const Real (*s)[W], int row, terms::ChannelSums<N, S>& out) {
  for (int n = 0; n < N; ++n) {
    if constexpr (S == terms::Sum::all) out.all[n] = lane_sum(s[row + n]);
    if constexpr (S == terms::Sum::split) {
      out.fluid[n] = lane_sum(s[row + n]);
      out.wall[n] = lane_sum(s[row + N + n]);
    }
  }
}

template <class Term, int Dim, class Real>
inline void add_pair(Real (*s)[W], int row, int l, const terms::Constants<Real>& k, const terms::Row<Dim, Real>& i,
                     const terms::Pair<Dim, Real>& j, Real fluid, Real wall) {
  if constexpr (term_rows<Term> != 0) {
    const terms::PairValue<Dim, Real> v = Term::pair(k, i, j);
    add<Term::drho_sum, 1>(s, row, l, &v.drho, fluid, wall);
    add<Term::force_sum, Dim>(s, row + lane_rows(Term::drho_sum, 1), l, v.f, fluid, wall);
  }
}
template <class Term, int Dim, class Real>
inline void sum_term(const Real (*s)[W], int row, terms::TermSums<Term>& out) {
  sum_lanes(s, row, out.drho);
  sum_lanes(s, row + lane_rows(Term::drho_sum, 1), out.force);
}

// The row loop of the rates pass, written once for every list of terms: the row's pairs within the
// support in blocks of W (next_block), each term's pair value into its lanes, then the lanes summed.
template <int Dim, class Real, class... Terms>
void rates_row(const terms::TermList<Dim, Real, Terms...>&, const PairFields<Dim, Real>& f,
               const RatesKernelConstants<Real>& k, std::size_t i, NeighbourRow nbr,
               typename terms::TermList<Dim, Real, Terms...>::Sums& out) {
  using List = terms::TermList<Dim, Real, Terms...>;
  double x_i[Dim];
  terms::Row<Dim, Real> row;
  for (int a = 0; a < Dim; ++a) {
    x_i[a] = f.r[i * Dim + a];
    row.u[a] = f.u[a][i];
    row.du[a] = f.du[a][i];
    row.grad_rho[a] = f.grad_rho[a][i];
  }
  row.rho = static_cast<Real>(f.rho[i]);
  row.inv_rho = Real(1.0) / row.rho;
  row.p = f.p[i];
  row.mu_T = f.mu_T[i];
  row.nu_d = f.nu_d[i];
  const Real dev_i = f.rho_dev[i];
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
  const Real inv_h = k.inv_h, c_F = k.c_F;
  const terms::Constants<Real> kt = k.terms;
  constexpr int stiffness = lane_rows_of<Terms...>;
  Real s[stiffness + 1][W]{}; // the terms' rows, then the stiffness
  unsigned idx[W];
  for (int m; (m = next_block<Dim>(pos, x_i, k.r2_min_d, k.l2_d, i, nbr, idx)) > 0;) {
#pragma omp simd
    for (int l = 0; l < W; ++l) {
      const unsigned j = idx[l];
      terms::Pair<Dim, Real> q;
      Real r2 = Real(0.0);
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) {
        q.r[a] = static_cast<Real>(pos[std::size_t{j} * Dim + a] - x_i[a]); // x_ji, differenced in double
        r2 = r2 + q.r[a] * q.r[a];
      }
      // Padding lanes have F = 0: every term is zero.
      const bool in = l < m;
      const Real r2_safe = in ? r2 : Real(1.0);
      const Real r_safe = std::sqrt(r2_safe);
      const Real t = in ? std::max(Real(1.0) - Real(0.5) * (r_safe * inv_h), Real(0.0)) : Real(0.0);
      q.F = c_F * (t * t * t); // -W'(r)/r, kernel/wendland.hpp
      q.inv_r2 = Real(1.0) / r2_safe;
      q.V = Vv[j];
      const Real wall = wv[j], fluid = Real(1.0) - wall;
#pragma GCC unroll 3
      for (int a = 0; a < Dim; ++a) {
        q.gW[a] = q.F * q.r[a];
        q.u[a] = uv[a][j];
        q.u_inv[a] = ui[a][j];
        q.du[a] = dv[a][j];
        q.grad_rho[a] = gv[a][j];
      }
      q.drho = dev[j] - dev_i; // rho_j - rho_i
      q.p = pv[j];
      q.mu_T = mtv[j];
      q.nu_d = ndv[j];
      (add_pair<Terms>(s, first_row<Terms, Terms...>(), l, kt, row, q, fluid, wall), ...);
      s[stiffness][l] += List::stiffness(kt, row, q);
    }
  }
  (sum_term<Terms, Dim>(s, first_row<Terms, Terms...>(), terms::get<terms::TermSums<Terms>>(out.terms)), ...);
  out.stiffness = lane_sum(s[stiffness]);
}

} // namespace

// The term set is chosen once per call (the rates pass picks Terms): an absent term is a list without
// it, not a test per pair.
template <class Terms> void rates_rows(const PairFields<Terms::dim, typename Terms::Real>& f,
                                       const RatesKernelConstants<typename Terms::Real>& k, const std::size_t* offsets,
                                       const std::uint8_t* rows, std::size_t i0, std::size_t i1,
                                       typename Terms::Sums* out) {
  for (std::size_t i = i0; i < i1; ++i)
    rates_row(Terms{}, f, k, i, NeighbourRow(rows + offsets[i], rows + offsets[i + 1]), out[i - i0]);
}

#define SLOSHSPH_INSTANTIATE(Dim, Real)                                                                            \
  template void gradient_rows<Dim, Real>(const PairFields<Dim, Real>&, const GradientKernelConstants<Real>&, bool, \
                                         const std::size_t*, const std::uint8_t*, std::size_t, std::size_t,        \
                                         GradientSums<Dim>*);                                                      \
  SLOSHSPH_INSTANTIATE_RATES(terms::RatesTerms<Dim, Real, false, false>)                                           \
  SLOSHSPH_INSTANTIATE_RATES(terms::RatesTerms<Dim, Real, false, true>)                                            \
  SLOSHSPH_INSTANTIATE_RATES(terms::RatesTerms<Dim, Real, true, false>)                                            \
  SLOSHSPH_INSTANTIATE_RATES(terms::RatesTerms<Dim, Real, true, true>)
#define SLOSHSPH_INSTANTIATE_RATES(...)                                                                     \
  template void rates_rows<__VA_ARGS__>(const PairFields<__VA_ARGS__::dim, __VA_ARGS__::Real>&,             \
                                        const RatesKernelConstants<__VA_ARGS__::Real>&, const std::size_t*, \
                                        const std::uint8_t*, std::size_t, std::size_t, __VA_ARGS__::Sums*);
SLOSHSPH_INSTANTIATE(2, float)
SLOSHSPH_INSTANTIATE(3, float)
SLOSHSPH_INSTANTIATE(2, double)
SLOSHSPH_INSTANTIATE(3, double)
#undef SLOSHSPH_INSTANTIATE
#undef SLOSHSPH_INSTANTIATE_RATES

} // namespace sloshsph::SLOSHSPH_ISA_NS
