// The terms of the gradient pass (src/scheme/terms/gradient_terms.hpp, eqs. 7 and 9): each pair
// value against the formula it stands for, written independently with Eigen and the double
// kernel, and the pair kernel's row sums (scheme.pair_precision = "double") against the terms'
// double reference summed pair by pair (tests/unit/support/rates_reference.hpp), through what the
// gradient pass makes of them: lambda, <grad rho>^L, <grad u>^L and du.
#include "boundary/walls.hpp"
#include "scheme/delta_les_sph.hpp"
#include "scheme/terms/gradient_terms.hpp"
#include "support/rates_reference.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace sloshsph {
namespace {

template <class T> class GradientTermsTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
  GradientTermsTest() : cfg(test::make_config<Dim>()) {}

  // A perturbed cube patch with smooth, non-linear u and rho (so that no sum is trivially zero).
  Particles<Dim> patch() {
    const int n = Dim == 2 ? 20 : 12;
    const double dr = cfg.dr();
    auto pts = test::cube_lattice<Dim>(n, dr);
    test::perturb<Dim>(pts, 0.2 * dr, 20261224u);
    auto P = test::make_particles<Dim>(pts, cfg.fluid.rho0, dr);
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      const Vec<Dim>& x = P.r[i];
      const double s = std::sin(40.0 * x[0]) * std::cos(25.0 * x[Dim - 1]);
      P.rho[i] = cfg.fluid.rho0 * (1.0 + 0.01 * s);
      P.m[i] = P.rho[i] * std::pow(dr, Dim);
      for (int a = 0; a < Dim; ++a) P.u[i][a] = 0.3 * std::cos(30.0 * x[a] + a) + 0.1 * s;
    }
    lo = Vec<Dim>::Zero();
    hi = Vec<Dim>::Constant(n * dr);
    return P;
  }

  Config cfg;
  Vec<Dim> lo, hi;
  NoWalls<Dim> no_walls;
};
TYPED_TEST_SUITE(GradientTermsTest, test::Dims);

// Each term's pair value is the formula of (7) or (9) it stands for; a padding lane (F = 0,
// in = false) gives zeros.
TYPED_TEST(GradientTermsTest, PairValuesAreTheirFormulas) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch();
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  const auto& W = scheme.kernel();
  const terms::GradientConstants<double> k = test::gradient_constants_of<Dim>(this->cfg, scheme);
  const double W_dr = W.W(this->cfg.dr()), R = this->cfg.scheme.R_shift, n = this->cfg.scheme.n_shift;
  ASSERT_EQ(n, 4.0);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < P.n_owned; i += 7) {
    const terms::Row<Dim, double> row = test::row_of<Dim>(this->cfg, scheme, P, i);
    for (const std::size_t j : scheme.neighbours().neighbours(i)) {
      const terms::Pair<Dim, double> q = test::pair_of<Dim>(this->cfg, scheme, P, i, j);
      if (!q.in) continue;
      ++pairs;
      const Vec<Dim> r_ji = P.r[j] - P.r[i];
      const double r = r_ji.norm();
      const Vec<Dim> gW = W.grad(r_ji, r);
      const Mat<Dim> L = r_ji * gW.transpose() * P.V[j];
      const Mat<Dim> S = (P.u[j] - P.u[i]) * gW.transpose() * P.V[j];
      const Vec<Dim> s_rho = (P.rho[j] - P.rho[i]) * gW * P.V[j];
      const Vec<Dim> shift = (1.0 + R * std::pow(W.W(r) / W_dr, n)) * gW * P.V[j];
      const double scale_L = L.norm(), scale_S = S.norm(), scale_rho = s_rho.norm(), scale_shift = shift.norm();
      ASSERT_GT(scale_L * scale_S * scale_rho * scale_shift, 0.0);

      const auto vL = terms::RenormalisationMatrix<Dim, double>::pair(k, row, q);
      std::size_t c = 0;
      for (int a = 0; a < Dim; ++a)
        for (int b = a; b < Dim; ++b) EXPECT_NEAR(vL.sum[c++], L(a, b), 1e-14 * scale_L);
      const auto vS = terms::VelocityGradient<Dim, double>::pair(k, row, q);
      for (int a = 0; a < Dim; ++a)
        for (int b = 0; b < Dim; ++b) EXPECT_NEAR(vS.sum[a * Dim + b], S(a, b), 1e-14 * scale_S);
      const auto vr = terms::DensityGradient<Dim, double>::pair(k, row, q);
      for (int a = 0; a < Dim; ++a) EXPECT_NEAR(vr.sum[a], s_rho[a], 1e-14 * scale_rho);
      const auto v4 = terms::ShiftingSum<Dim, double, true>::pair(k, row, q);
      const auto vn = terms::ShiftingSum<Dim, double, false>::pair(k, row, q); // pow(x, 4)
      for (int a = 0; a < Dim; ++a) {
        EXPECT_NEAR(v4.sum[a], shift[a], 1e-14 * scale_shift);
        EXPECT_NEAR(vn.sum[a], shift[a], 1e-14 * scale_shift);
      }
      EXPECT_NEAR(v4.max[0], (P.u[j] - P.u[i]).norm(), 1e-15);
      EXPECT_EQ(v4.max[0], vn.max[0]);
    }
  }
  EXPECT_GT(pairs, 1000u);

  // Padding: j = i, F = 0, t = 0, not in the support.
  const terms::Row<Dim, double> row = test::row_of<Dim>(this->cfg, scheme, P, 0);
  terms::Pair<Dim, double> pad = test::pair_of<Dim>(this->cfg, scheme, P, 0, 1);
  pad.in = false;
  pad.F = pad.t = 0.0;
  for (int a = 0; a < Dim; ++a) pad.r[a] = pad.gW[a] = 0.0;
  for (double v : terms::RenormalisationMatrix<Dim, double>::pair(k, row, pad).sum) EXPECT_EQ(v, 0.0);
  for (double v : terms::VelocityGradient<Dim, double>::pair(k, row, pad).sum) EXPECT_EQ(v, 0.0);
  for (double v : terms::DensityGradient<Dim, double>::pair(k, row, pad).sum) EXPECT_EQ(v, 0.0);
  const auto sp = terms::ShiftingSum<Dim, double, true>::pair(k, row, pad);
  for (double v : sp.sum) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(sp.max[0], 0.0);
}

// The pair kernel's row sums, through the gradient pass, against the double reference summed
// over the pairs within the support: lambda_i, <grad rho>^L_i, <grad u>^L_i and, outside the
// free-surface region (where the surface pass leaves du as made), the limited du of (9).
TYPED_TEST(GradientTermsTest, KernelSumsAreTheTermsSums) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch();
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  const terms::GradientConstants<double> k = test::gradient_constants_of<Dim>(this->cfg, scheme);
  const double l = this->cfg.l(), U = this->cfg.scheme.U_max;
  std::size_t renormalised = 0, shifted = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const terms::Row<Dim, double> row = test::row_of<Dim>(this->cfg, scheme, P, i);
    Mat<Dim> L = Mat<Dim>::Zero(), S = Mat<Dim>::Zero();
    Vec<Dim> s_rho = Vec<Dim>::Zero(), shift = Vec<Dim>::Zero();
    double max_u = 0;
    bool region = P.free_surface[i] != 0;
    for (const std::size_t j : scheme.neighbours().neighbours(i)) {
      const terms::Pair<Dim, double> q = test::pair_of<Dim>(this->cfg, scheme, P, i, j);
      if (!q.in) continue;
      region = region || P.free_surface[j] != 0;
      const auto vL = terms::RenormalisationMatrix<Dim, double>::pair(k, row, q);
      const auto vS = terms::VelocityGradient<Dim, double>::pair(k, row, q);
      const auto vr = terms::DensityGradient<Dim, double>::pair(k, row, q);
      const auto vs = terms::ShiftingSum<Dim, double, true>::pair(k, row, q);
      std::size_t c = 0;
      for (int a = 0; a < Dim; ++a) {
        for (int b = a; b < Dim; ++b) {
          L(a, b) += vL.sum[c++];
          L(b, a) = L(a, b);
        }
        for (int b = 0; b < Dim; ++b) S(a, b) += vS.sum[a * Dim + b];
        s_rho[a] += vr.sum[a];
        shift[a] += vs.sum[a];
      }
      max_u = std::max(max_u, vs.max[0]);
    }
    const double lam = test::smallest_eigenvalue<Dim>(L);
    EXPECT_NEAR(P.lambda[i], std::max(lam, 0.0), 1e-12) << "particle " << i;
    // Below lambda = 0.05 the pass falls back to the plain gradient (L^-1 = I).
    const Mat<Dim> L_inv = lam > 0.05 ? Mat<Dim>(L.inverse()) : Mat<Dim>::Identity();
    renormalised += lam > 0.05 ? 1 : 0;
    const Vec<Dim> grad_rho = L_inv * s_rho;
    EXPECT_LT((P.grad_rho[i] - grad_rho).norm(), 1e-10 * grad_rho.norm()) << "particle " << i;
    const Mat<Dim> G = S * L_inv;
    EXPECT_LT((scheme.velocity_gradient(P, i) - G).norm(), 1e-10 * G.norm()) << "particle " << i;
    if (region || P.lambda[i] < this->cfg.scheme.fs_lambda_freeze) continue;
    const Vec<Dim> du_star = -U * l * shift;
    const double mag = du_star.norm();
    ASSERT_GT(mag, 0.0);
    const Vec<Dim> du = std::min({mag, 0.5 * max_u, 0.5 * U}) / mag * du_star;
    EXPECT_LT((P.du[i] - du).norm(), 1e-10 * du.norm()) << "particle " << i;
    shifted += P.du[i].norm() > 0 ? 1 : 0;
  }
  EXPECT_GT(renormalised, P.n_owned / 2);
  EXPECT_GT(shifted, P.n_owned / 10);
}

// Off<ShiftingSum>: no lanes, no sums; the list without it sums the same L, S and s_rho (the
// lanes of the terms are their own, whatever else the list holds).
TYPED_TEST(GradientTermsTest, ShiftingSumOffLeavesTheOtherSums) {
  constexpr int Dim = TestFixture::Dim;
  using Off = terms::Off<terms::ShiftingSum<Dim, double, true>>;
  static_assert(Off::sums == 0 && Off::maxima == 0);
  static_assert(sizeof(typename terms::GradientTerms<Dim, double, false>::Sums) <
                sizeof(typename terms::GradientTerms<Dim, double, true>::Sums));
  auto P = this->patch();
  DeltaLesSph<Dim> with(this->cfg);
  test::evaluate<Dim>(with, P, this->no_walls);
  const auto lambda = P.lambda;
  const auto grad_rho = P.grad_rho;
  const auto normD = P.normD;
  Config off = this->cfg;
  off.scheme.shifting = false;
  DeltaLesSph<Dim> without(off);
  test::evaluate<Dim>(without, P, this->no_walls);
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    EXPECT_EQ(P.lambda[i], lambda[i]) << i;
    EXPECT_EQ(P.grad_rho[i], grad_rho[i]) << i;
    EXPECT_EQ(P.normD[i], normD[i]) << i;
    EXPECT_EQ(P.du[i], Vec<Dim>::Zero()) << i;
  }
}

} // namespace
} // namespace sloshsph
