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

constexpr int W = pair_lanes;

// Sums the lanes in double, in lane order (the same on every instruction set).
template <class Real> inline double lane_sum(const Real (&x)[W]) {
  double s = 0;
  for (int k = 0; k < W; ++k) s += static_cast<double>(x[k]);
  return s;
}
// The largest lane (exact in any precision).
template <class Real> inline double lane_max(const Real (&x)[W]) {
  Real s = Real(0.0);
  for (int k = 0; k < W; ++k) s = std::max(s, x[k]);
  return static_cast<double>(s);
}

// The next block of a row's neighbours within the support, in row order, into idx (padded with i
// itself: at r = 0 every term is zero); returns how many are real. The test is the row walk's
// (neighbours/support_row.hpp), so the lane each pair lands in depends only on the pairs within
// the support (not on the list's skin, nor on when it was built), and the skin shell costs no lane.
template <int Dim>
[[gnu::always_inline]] inline int next_block(SupportRow<Dim>& walk, std::size_t i, unsigned (&idx)[W]) {
  int m = 0;
  double r_ji[Dim], r2;
  for (unsigned j; m < W;) {
    bool within;
    if (!walk.step(j, r_ji, r2, within)) break;
    idx[m] = j;
    m += within ? 1 : 0; // branch-free: the skin shell's pairs are overwritten
  }
  for (int l = m; l < W; ++l) idx[l] = static_cast<unsigned>(i);
  return m;
}

// How the terms of a list are laid out in a row's lanes: one array of W per value of a term's sums,
// the terms one after the other in the list's order (one plain array, as the vectoriser likes it).
// A rates term (scheme/terms/rates_terms.hpp) has a drho part and a force part, each summed over
// every pair or fluid and wall pairs apart; a gradient term (gradient_terms.hpp) has sums and maxima.
constexpr int lane_rows(terms::Sum s, int n) { return s == terms::Sum::all ? n : s == terms::Sum::split ? 2 * n : 0; }
template <class Term> constexpr int term_rows() {
  if constexpr (requires { Term::sums; }) return Term::sums + Term::maxima;
  else return lane_rows(Term::drho_sum, 1) + lane_rows(Term::force_sum, Term::dim);
}
template <class... Terms> constexpr int lane_rows_of = (0 + ... + term_rows<Terms>());
// The first row of term T of the list Terms.
template <class T, class... Terms> constexpr int first_row() {
  int r = 0;
  bool found = false;
  ((found = found || std::is_same_v<T, Terms>, r += found ? 0 : term_rows<Terms>()), ...);
  return r;
}

// One part's values into its lanes (rows [row, row + N), or [row, row + 2N) for fluid, then wall).
template <terms::Sum S, int N, class Real, class Value>
inline void add(Real (*s)[W], int row, int l, const Value& v, Real fluid, Real wall) {
#pragma GCC unroll 9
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

// One pair's value of a rates term into its lanes, and its lanes into its row sums.
template <class Term, int Dim, class Real>
inline void add_pair(Real (*s)[W], int row, int l, const terms::Constants<Real>& k, const terms::Row<Dim, Real>& i,
                     const terms::Pair<Dim, Real>& j, Real fluid, Real wall) {
  if constexpr (term_rows<Term>() != 0) {
    const terms::PairValue<Dim, Real> v = Term::pair(k, i, j);
    add<Term::drho_sum, 1>(s, row, l, &v.drho, fluid, wall);
    add<Term::force_sum, Dim>(s, row + lane_rows(Term::drho_sum, 1), l, v.f, fluid, wall);
  }
}
template <class Term, class Real> inline void sum_term(const Real (*s)[W], int row, terms::TermSums<Term>& out) {
  sum_lanes(s, row, out.drho);
  sum_lanes(s, row + lane_rows(Term::drho_sum, 1), out.force);
}

// The same for a gradient term: its sums, then its maxima.
template <class Term, int Dim, class Real>
inline void add_pair(Real (*s)[W], int row, int l, const terms::GradientConstants<Real>& k,
                     const terms::Row<Dim, Real>& i, const terms::Pair<Dim, Real>& j, Real, Real) {
  if constexpr (term_rows<Term>() != 0) {
    const auto v = Term::pair(k, i, j);
    add<terms::Sum::all, Term::sums>(s, row, l, v.sum, Real(0.0), Real(0.0));
#pragma GCC unroll 3
    for (int n = 0; n < Term::maxima; ++n) s[row + Term::sums + n][l] = std::max(s[row + Term::sums + n][l], v.max[n]);
  }
}
template <class Term, class Real>
inline void sum_term(const Real (*s)[W], int row, terms::GradientTermSums<Term>& out) {
  for (int n = 0; n < Term::sums; ++n) out.sum[n] = lane_sum(s[row + n]);
  for (int n = 0; n < Term::maxima; ++n) out.max[n] = lane_max(s[row + Term::sums + n]);
}

// A list's lanes: its terms' rows and the rows the list adds (the rates' stiffness), a pair into
// them, and the lanes into the row's sums.
template <class List> struct ListLanes;
template <int Dim, class Real, class... Terms> struct ListLanes<terms::TermList<Dim, Real, Terms...>> {
  using List = terms::TermList<Dim, Real, Terms...>;
  static constexpr int stiffness = lane_rows_of<Terms...>, rows = stiffness + 1;
  [[gnu::always_inline]] static void add(Real (*s)[W], int l, const terms::Constants<Real>& k,
                                         const terms::Row<Dim, Real>& i, const terms::Pair<Dim, Real>& j, Real fluid,
                                         Real wall) {
    (add_pair<Terms>(s, first_row<Terms, Terms...>(), l, k, i, j, fluid, wall), ...);
    s[stiffness][l] += List::stiffness(k, i, j);
  }
  static void sum(const Real (*s)[W], std::size_t, typename List::Sums& out) {
    (sum_term<Terms>(s, first_row<Terms, Terms...>(), terms::get<terms::TermSums<Terms>>(out.terms)), ...);
    out.stiffness = lane_sum(s[stiffness]);
  }
};
template <int Dim, class Real, class... Terms> struct ListLanes<terms::GradientTermList<Dim, Real, Terms...>> {
  using List = terms::GradientTermList<Dim, Real, Terms...>;
  static constexpr int rows = lane_rows_of<Terms...>;
  [[gnu::always_inline]] static void add(Real (*s)[W], int l, const terms::GradientConstants<Real>& k,
                                         const terms::Row<Dim, Real>& i, const terms::Pair<Dim, Real>& j, Real fluid,
                                         Real wall) {
    (add_pair<Terms>(s, first_row<Terms, Terms...>(), l, k, i, j, fluid, wall), ...);
  }
  static void sum(const Real (*s)[W], std::size_t count, typename List::Sums& out) {
    (sum_term<Terms>(s, first_row<Terms, Terms...>(), terms::get<terms::GradientTermSums<Terms>>(out.terms)), ...);
    out.count = count;
  }
};

// The row loop, written once for every list of terms of either pass: the row's pairs within the
// support in blocks of W (next_block), the pair's geometry and what the terms read of i and j,
// each term's pair values into its lanes, then the lanes summed in lane order. What a list does
// not read (the gradient terms read no du, p, ...) the compiler drops.
template <class List> void row_sums(const PairFields<List::dim, typename List::Real>& f,
                                    const KernelConstants<typename List::Real, typename List::TermConstants>& k,
                                    std::size_t i, NeighbourRow nbr, typename List::Sums& out) {
  constexpr int Dim = List::dim;
  using Real = typename List::Real;
  using Lanes = ListLanes<List>;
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
  const typename List::TermConstants kt = k.terms;
  Real s[Lanes::rows][W]{};
  unsigned idx[W];
  std::size_t count = 0;
  SupportRow<Dim> walk(nbr, pos, i, k.r2_min_d, k.l2_d, f.plates);
  for (int m; (m = next_block<Dim>(walk, i, idx)) > 0;) {
    count += static_cast<std::size_t>(m);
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
      // Padding lanes have t = 0, so F = 0: every term is zero.
      q.in = l < m;
      const Real r2_safe = q.in ? r2 : Real(1.0);
      q.q = std::sqrt(r2_safe) * inv_h;
      q.t = q.in ? std::max(Real(1.0) - Real(0.5) * q.q, Real(0.0)) : Real(0.0);
      q.F = c_F * (q.t * q.t * q.t); // -W'(r)/r, kernel/wendland.hpp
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
      Lanes::add(s, l, kt, row, q, fluid, wall);
    }
  }
  Lanes::sum(s, count, out);
}

} // namespace

// The term set is chosen once per call (the pass picks Terms): an absent term is a list without
// it, not a test per pair.
template <class Terms> void pair_rows(const PairFields<Terms::dim, typename Terms::Real>& f,
                                      const KernelConstants<typename Terms::Real, typename Terms::TermConstants>& k,
                                      const std::size_t* offsets, const std::uint8_t* rows, std::size_t i0,
                                      std::size_t i1, typename Terms::Sums* out) {
  for (std::size_t i = i0; i < i1; ++i)
    row_sums<Terms>(f, k, i, NeighbourRow(rows + offsets[i], rows + offsets[i + 1]), out[i - i0]);
}

#define SLOSHSPH_INSTANTIATE(Dim, Real)                                   \
  SLOSHSPH_INSTANTIATE_ROWS(terms::GradientTerms<Dim, Real, false>)       \
  SLOSHSPH_INSTANTIATE_ROWS(terms::GradientTerms<Dim, Real, true, true>)  \
  SLOSHSPH_INSTANTIATE_ROWS(terms::GradientTerms<Dim, Real, true, false>) \
  SLOSHSPH_INSTANTIATE_ROWS(terms::RatesTerms<Dim, Real, false, false>)   \
  SLOSHSPH_INSTANTIATE_ROWS(terms::RatesTerms<Dim, Real, false, true>)    \
  SLOSHSPH_INSTANTIATE_ROWS(terms::RatesTerms<Dim, Real, true, false>)    \
  SLOSHSPH_INSTANTIATE_ROWS(terms::RatesTerms<Dim, Real, true, true>)
#define SLOSHSPH_INSTANTIATE_ROWS(...)                                                                        \
  template void pair_rows<__VA_ARGS__>(const PairFields<__VA_ARGS__::dim, __VA_ARGS__::Real>&,                \
                                       const KernelConstants<__VA_ARGS__::Real, __VA_ARGS__::TermConstants>&, \
                                       const std::size_t*, const std::uint8_t*, std::size_t, std::size_t,     \
                                       __VA_ARGS__::Sums*);
SLOSHSPH_INSTANTIATE(2, float)
SLOSHSPH_INSTANTIATE(3, float)
SLOSHSPH_INSTANTIATE(2, double)
SLOSHSPH_INSTANTIATE(3, double)
#undef SLOSHSPH_INSTANTIATE
#undef SLOSHSPH_INSTANTIATE_ROWS

} // namespace sloshsph::SLOSHSPH_ISA_NS
