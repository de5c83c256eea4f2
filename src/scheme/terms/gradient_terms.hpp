#pragma once
// The sums of the gradient pass, eqs. (7) and (9), each a type: its pair values, written as the
// kernel computes them, each summed over the row or, for a bound, maximised over it (the per-particle
// algebra that turns them into L_i^-1, <grad rho>^L, ||D|| and du is DeltaLesSph::gradient_pass).
// The same Row and Pair as the rates pass's terms (scheme/terms/term_list.hpp), and the same row
// loop sums them (scheme/pair_kernels.ipp); instantiated with the pair precision in the kernels and
// with double in the tests. Notation as in rates_terms.hpp: x_ji = x_j - x_i, gradW = F x_ji.
#include "scheme/terms/term_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace sloshsph::terms {

// The run's constants the gradient terms read.
template <class Real> struct GradientConstants {
  Real W_ratio;    // a_n / W(dr): W(r) / W(dr) = W_ratio t^4 (2 q + 1)
  Real R, n_shift; // eq. (9)
};

// One pair's values of a gradient term: Sums values summed over the row, Maxima maximised.
template <class Real, int Sums, int Maxima = 0> struct GradientValue {
  std::array<Real, Sums> sum;
  std::array<Real, Maxima> max;
};

// (7) the renormalisation matrix L_i = sum x_ji (x) gradW V_j, symmetric: its upper triangle, row
// by row, as F V_j x_ji,a x_ji,b.
template <int Dim, class Real> struct RenormalisationMatrix {
  static constexpr int dim = Dim, sums = Dim * (Dim + 1) / 2, maxima = 0;
  SLOSHSPH_TERM_FN static GradientValue<Real, sums> pair(const GradientConstants<Real>&, const Row<Dim, Real>&,
                                                         const Pair<Dim, Real>& j) {
    GradientValue<Real, sums> v;
    const Real FV = j.F * j.V;
    int c = 0;
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a)
#pragma GCC unroll 3
      for (int b = a; b < Dim; ++b) v.sum[c++] = FV * (j.r[a] * j.r[b]);
    return v;
  }
};

// (7) <grad u>^L_i = S L_i^-1 with S = sum u_ji (x) gradW V_j, row by row (S[a][b] at a Dim + b),
// with the velocity the viscous terms see (a wall image's wall condition).
template <int Dim, class Real> struct VelocityGradient {
  static constexpr int dim = Dim, sums = Dim * Dim, maxima = 0;
  SLOSHSPH_TERM_FN static GradientValue<Real, sums> pair(const GradientConstants<Real>&, const Row<Dim, Real>& i,
                                                         const Pair<Dim, Real>& j) {
    GradientValue<Real, sums> v;
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a)
#pragma GCC unroll 3
      for (int b = 0; b < Dim; ++b) v.sum[a * Dim + b] = ((j.u[a] - i.u[a]) * j.gW[b]) * j.V;
    return v;
  }
};

// (7) <grad rho>^L_i = L_i^-1 sum (rho_j - rho_i) gradW V_j.
template <int Dim, class Real> struct DensityGradient {
  static constexpr int dim = Dim, sums = Dim, maxima = 0;
  SLOSHSPH_TERM_FN static GradientValue<Real, sums> pair(const GradientConstants<Real>&, const Row<Dim, Real>&,
                                                         const Pair<Dim, Real>& j) {
    GradientValue<Real, sums> v;
    const Real drV = j.drho * j.V;
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) v.sum[a] = drV * j.gW[a];
    return v;
  }
};

// (9) the shifting sum, sum [1 + R (W_ij / W(dr))^n] gradW V_j, and for its limiter max_j |u_ji|.
// N4: n = 4 (the paper's) without pow, which would keep the loop from being vectorised. Off (du
// held, or no shifting): Off<ShiftingSum>.
template <int Dim, class Real, bool N4> struct ShiftingSum {
  static constexpr int dim = Dim, sums = Dim, maxima = 1;
  SLOSHSPH_TERM_FN static GradientValue<Real, sums, maxima> pair(const GradientConstants<Real>& k,
                                                                 const Row<Dim, Real>& i, const Pair<Dim, Real>& j) {
    GradientValue<Real, sums, maxima> v;
    const Real x = k.W_ratio * ((j.t * j.t) * (j.t * j.t)) * (Real(2.0) * j.q + Real(1.0)); // W_ij / W(dr)
    Real xn;
    if constexpr (N4) xn = (x * x) * (x * x);
    else xn = std::pow(x, k.n_shift);
    const Real c9 = (Real(1.0) + k.R * xn) * j.V;
    Real u2 = Real(0.0);
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) {
      v.sum[a] = c9 * j.gW[a];
      const Real u_ji = j.u[a] - i.u[a];
      u2 = u2 + u_ji * u_ji;
    }
    v.max[0] = j.in ? std::sqrt(u2) : Real(0.0);
    return v;
  }
};

// A row's sums of a gradient term (double; maxima in the pair precision, exact in double).
template <class Term> struct GradientTermSums {
  std::array<double, Term::sums> sum;
  [[no_unique_address]] std::array<double, Term::maxima> max;
};

// The terms of the gradient pass; the row loop sums each into its own lanes, so their order is
// only that of the lanes.
template <int Dim, class R, class... Terms> struct GradientTermList {
  static constexpr int dim = Dim;
  using Real = R;
  using TermConstants = GradientConstants<Real>;
  struct Sums {
    Each<GradientTermSums<Terms>...> terms;
    std::size_t count; // pairs within the support
  };
};

// The gradient pass's terms; Shifting = false (du held, or no shifting) leaves the shifting sum out.
template <int Dim, class Real, bool Shifting, bool N4 = true> using GradientTerms =
    GradientTermList<Dim, Real, RenormalisationMatrix<Dim, Real>, VelocityGradient<Dim, Real>,
                     DensityGradient<Dim, Real>,
                     std::conditional_t<Shifting, ShiftingSum<Dim, Real, N4>, Off<ShiftingSum<Dim, Real, true>>>>;

} // namespace sloshsph::terms
