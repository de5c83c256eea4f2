// Wendland C2 kernel (src/kernel/wendland.hpp, docs/scheme.md, section 1.2): normalisation, derivative,
// F(r) = -W'(r)/r, direction of the gradient, compact support.
#include "kernel/wendland.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace sloshsph {
namespace {

constexpr double kPi = std::numbers::pi;

template <class T> class KernelTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
};
TYPED_TEST_SUITE(KernelTest, test::Dims);

// Surface of the unit sphere in Dim dimensions times r^(Dim-1): the radial measure.
template <int Dim> double shell(double r) { return Dim == 2 ? 2.0 * kPi * r : 4.0 * kPi * r * r; }

// Composite Simpson on [a, b] with n (even) intervals.
template <class Fn> double simpson(Fn f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(a + k * h);
  return s * h / 3.0;
}

TYPED_TEST(KernelTest, IntegratesToOne) {
  constexpr int Dim = TestFixture::Dim;
  for (double l : {1.0, 0.004, 2.7e-3, 1.3}) {
    const WendlandC2<Dim> W(l);
    EXPECT_DOUBLE_EQ(W.support(), l);
    EXPECT_DOUBLE_EQ(W.h(), l / 2);
    // The integrand is a polynomial of degree <= 7 on [0, l]: Simpson converges fast.
    const double integral = simpson([&](double r) { return W.W(r) * shell<Dim>(r); }, 0.0, l, 2000);
    EXPECT_NEAR(integral, 1.0, 1e-12) << "l = " << l;
  }
}

TYPED_TEST(KernelTest, ValuesMatchTheFormula) {
  constexpr int Dim = TestFixture::Dim;
  const double l = 0.01, h = l / 2;
  const WendlandC2<Dim> W(l);
  const double a = Dim == 2 ? 7.0 / (4.0 * kPi * h * h) : 21.0 / (16.0 * kPi * h * h * h);
  EXPECT_DOUBLE_EQ(W.W(0.0), a);
  EXPECT_DOUBLE_EQ(W.W(h), a * std::pow(0.5, 4) * 3.0); // q = 1
  // Positive and strictly decreasing inside the support.
  double prev = W.W(0.0);
  for (int k = 1; k < 200; ++k) {
    const double w = W.W(k * l / 200);
    EXPECT_GT(w, 0.0);
    EXPECT_LT(w, prev);
    prev = w;
  }
}

TYPED_TEST(KernelTest, DerivativeMatchesCentralDifferences) {
  constexpr int Dim = TestFixture::Dim;
  const double l = 0.004;
  const WendlandC2<Dim> W(l);
  const double eps = 1e-6 * l;
  const double scale = std::abs(W.dWdr(0.2 * l)); // of the order of max |W'|
  for (int k = 1; k < 100; ++k) {
    const double r = k * l / 100;
    const double fd = (W.W(r + eps) - W.W(r - eps)) / (2 * eps);
    EXPECT_NEAR(W.dWdr(r), fd, 1e-7 * scale) << "r/l = " << r / l;
    EXPECT_LE(W.dWdr(r), 0.0);
    // F = -W'/r >= 0 and consistent with dWdr.
    EXPECT_GE(W.F(r), 0.0);
    EXPECT_NEAR(W.F(r) * r, -W.dWdr(r), 1e-14 * scale);
  }
}

TYPED_TEST(KernelTest, FIsFiniteAtTheOrigin) {
  constexpr int Dim = TestFixture::Dim;
  const double l = 0.004, h = l / 2;
  const WendlandC2<Dim> W(l);
  const double a = Dim == 2 ? 7.0 / (4.0 * kPi * h * h) : 21.0 / (16.0 * kPi * h * h * h);
  ASSERT_TRUE(std::isfinite(W.F(0.0)));
  EXPECT_DOUBLE_EQ(W.F(0.0), 5.0 * a / (h * h));
  EXPECT_EQ(W.dWdr(0.0), 0.0);
  // F is the limit of -W'(r)/r (from finite differences of W) as r -> 0.
  const double r = 1e-4 * l, eps = 1e-7 * l;
  const double fd = -(W.W(r + eps) - W.W(r - eps)) / (2 * eps) / r;
  EXPECT_NEAR(W.F(0.0), fd, 1e-3 * W.F(0.0));
  // The gradient of a coincident pair is the zero vector, not NaN.
  const Vec<Dim> g = W.grad(Vec<Dim>::Zero(), 0.0);
  EXPECT_TRUE(g.allFinite());
  EXPECT_EQ(g.norm(), 0.0);
}

TYPED_TEST(KernelTest, GradientPointsFromITowardsJ) {
  constexpr int Dim = TestFixture::Dim;
  const double l = 0.004;
  const WendlandC2<Dim> W(l);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> coord(-l, l);
  int tested = 0;
  while (tested < 200) {
    const Vec<Dim> r_i = Vec<Dim>::NullaryExpr([&] { return coord(gen); });
    const Vec<Dim> r_j = Vec<Dim>::NullaryExpr([&] { return coord(gen); });
    const Vec<Dim> r_ji = r_j - r_i;
    const double r = r_ji.norm();
    if (r >= l || r < 1e-3 * l) continue;
    ++tested;
    const Vec<Dim> g = W.grad(r_ji, r);
    // Parallel to r_ji, same orientation, magnitude |W'(r)|.
    EXPECT_GT(g.dot(r_ji), 0.0);
    EXPECT_NEAR(g.norm(), std::abs(W.dWdr(r)), 1e-12 * g.norm());
    EXPECT_NEAR((g - g.dot(r_ji) / (r * r) * r_ji).norm(), 0.0, 1e-12 * g.norm());
    // Moving j a little towards i increases W: grad_i W_ij is the gradient with respect to x_i.
    const double eps = 1e-7 * l;
    for (int a = 0; a < Dim; ++a) {
      Vec<Dim> e = Vec<Dim>::Zero();
      e[a] = eps;
      const double fd = (W.W((r_j - (r_i + e)).norm()) - W.W((r_j - (r_i - e)).norm())) / (2 * eps);
      // d W(|r_j - r_i|) / d r_i = -W'(r) r_ji / r = +|W'| r_ji / r.
      EXPECT_NEAR(fd, g[a], 1e-5 * std::abs(W.dWdr(0.2 * l)));
    }
  }
}

TYPED_TEST(KernelTest, ZeroBeyondTheSupport) {
  constexpr int Dim = TestFixture::Dim;
  const double l = 0.004;
  const WendlandC2<Dim> W(l);
  for (double s : {1.0, 1.0 + 1e-12, 1.5, 2.0, 10.0, 1e6}) {
    const double r = s * l;
    EXPECT_EQ(W.W(r), 0.0) << s;
    EXPECT_EQ(W.F(r), 0.0) << s;
    EXPECT_EQ(W.dWdr(r), 0.0) << s;
    const Vec<Dim> r_ji = Vec<Dim>::Constant(r / std::sqrt(double(Dim)));
    EXPECT_EQ(W.grad(r_ji, r_ji.norm()).norm(), 0.0) << s;
  }
  // C2 at the edge of the support: W, W' and F vanish continuously.
  const double r = l * (1 - 1e-4);
  EXPECT_LT(W.W(r), 1e-15 * W.W(0.0));
  EXPECT_LT(std::abs(W.dWdr(r)), 1e-10 * std::abs(W.dWdr(0.2 * l)));
}

} // namespace
} // namespace sloshsph
