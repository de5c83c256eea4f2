// The renormalised SPH operators of the gradient and surface passes (src/scheme/delta_les_sph.cpp,
// docs/scheme.md, sections 1-3) on lattice patches without walls: exactness for linear fields,
// L = I on a regular lattice, density diffusion vanishing for a linear density, no shifting in
// the interior of a regular lattice, free-surface detection on the patch edges.
#include "boundary/walls.hpp"
#include "scheme/delta_les_sph.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace sloshsph {
namespace {

template <class T> class OperatorTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;

  OperatorTest() : cfg(test::make_config<Dim>()), dr(cfg.dr()), l(cfg.l()), rho0(cfg.fluid.rho0) {}

  // A cube patch of n^Dim particles (n = several kernel radii), optionally perturbed by
  // `perturbation` dr with a fixed seed. Sets lo_/hi_ to the nominal patch box.
  Particles<Dim> patch(double perturbation) {
    const int n = Dim == 2 ? 24 : 14;
    auto pts = test::cube_lattice<Dim>(n, dr);
    if (perturbation > 0) test::perturb<Dim>(pts, perturbation * dr, 20240611u);
    lo = Vec<Dim>::Zero();
    hi = Vec<Dim>::Constant(n * dr);
    return test::make_particles<Dim>(pts, rho0, dr);
  }

  // Particles whose kernel support (plus the perturbation and one spacing of slack) is full.
  std::vector<std::size_t> interior(const Particles<Dim>& P) const { return test::interior<Dim>(P, lo, hi, l + dr); }

  // A linear velocity field u = A x with a non-zero strain rate (and some spin).
  static Mat<Dim> velocity_gradient() {
    Mat<Dim> A;
    if constexpr (Dim == 2) {
      A << 0.8, 2.1, -0.6, -0.3;
    } else {
      A << 0.8, 2.1, -0.4, -0.6, -0.3, 1.2, 0.5, -0.9, 0.7;
    }
    return A; // 1/s
  }

  static Vec<Dim> density_slope() { // 1/m: rho = rho0 (1 + a . x), about 1% over the patch
    Vec<Dim> a;
    if constexpr (Dim == 2) {
      a << 0.3, -0.5;
    } else {
      a << 0.3, -0.5, 0.2;
    }
    return a;
  }

  // Linear density with masses m = rho dr^Dim (so V = dr^Dim) and linear velocity.
  void set_linear_fields(Particles<Dim>& P) const {
    const Mat<Dim> A = velocity_gradient();
    const Vec<Dim> a = density_slope();
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      P.rho[i] = rho0 * (1.0 + a.dot(P.r[i]));
      P.m[i] = P.rho[i] * std::pow(dr, Dim);
      P.u[i] = A * P.r[i];
    }
  }

  Config cfg;
  double dr, l, rho0;
  Vec<Dim> lo, hi;
  NoWalls<Dim> no_walls;
};
TYPED_TEST_SUITE(OperatorTest, test::Dims);

TYPED_TEST(OperatorTest, LinearDensityGradientIsExactOnPerturbedLattice) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.15);
  this->set_linear_fields(P);
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  const Vec<Dim> exact = this->rho0 * this->density_slope();
  const auto inner = this->interior(P);
  ASSERT_GT(inner.size(), 20u);
  double worst = 0;
  for (std::size_t i : inner) worst = std::max(worst, (P.grad_rho[i] - exact).norm() / exact.norm());
  EXPECT_LT(worst, 1e-10);
  // Renormalisation makes the operator exact wherever L is invertible, edges included.
  double worst_all = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i)
    if (P.lambda[i] > 0.2) worst_all = std::max(worst_all, (P.grad_rho[i] - exact).norm() / exact.norm());
  EXPECT_LT(worst_all, 1e-9);
}

TYPED_TEST(OperatorTest, LinearVelocityGradientIsExactOnPerturbedLattice) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.2);
  this->set_linear_fields(P);
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  const Mat<Dim> A = this->velocity_gradient();
  const Mat<Dim> D = 0.5 * (A + A.transpose());
  const double normD = std::sqrt(2.0 * D.squaredNorm());
  for (std::size_t i : this->interior(P)) {
    EXPECT_LT((scheme.velocity_gradient(P, i) - A).norm(), 1e-10 * A.norm()) << "particle " << i;
    EXPECT_NEAR(P.normD[i], normD, 1e-10 * normD) << "particle " << i;
  }
}

// The lattice sum sum_k F(|k| dr) (k_x dr)^2 dr^Dim over the integer vectors k != 0: the
// diagonal of L for a particle with a full regular neighbourhood (L is this times I).
template <int Dim> double lattice_sum(const WendlandC2<Dim>& W, double dr) {
  const int K = static_cast<int>(std::ceil(W.support() / dr)) + 1;
  double s = 0;
  std::array<int, 3> k{0, 0, 0};
  for (k[0] = -K; k[0] <= K; ++k[0])
    for (k[1] = -K; k[1] <= K; ++k[1])
      for (k[2] = (Dim == 3 ? -K : 0); k[2] <= (Dim == 3 ? K : 0); ++k[2]) {
        Vec<Dim> x;
        for (int a = 0; a < Dim; ++a) x[a] = k[a] * dr;
        const double r = x.norm();
        if (r > 0) s += W.F(r) * x[0] * x[0] * std::pow(dr, Dim);
      }
  return s;
}

TYPED_TEST(OperatorTest, RenormalisationMatrixIsIdentityOnRegularLattice) {
  constexpr int Dim = TestFixture::Dim;
  // The default support (2.7 dr in 3D, 4 dr in 2D) and 4 dr in both.
  for (double radius : {0.0, 4.0}) {
    SCOPED_TRACE(::testing::Message() << "kernel_radius " << radius);
    this->cfg.scheme.kernel_radius = radius;
    this->l = this->cfg.l();
    auto P = this->patch(0.0);
    DeltaLesSph<Dim> scheme(this->cfg);
    test::evaluate<Dim>(scheme, P, this->no_walls);
    const double s = lattice_sum<Dim>(scheme.kernel(), this->dr);
    // The lattice sum is close to the continuous value 1; at l = 2.7 dr (3D default) it is
    // 0.9841 only: the coarse support under-integrates.
    EXPECT_NEAR(s, 1.0, this->l < 3.5 * this->dr ? 2e-2 : 1e-3);
    const auto inner = this->interior(P);
    ASSERT_GT(inner.size(), 20u);
    double worst_L = 0, worst_lambda = 0, worst_I = 0;
    for (std::size_t i : inner) {
      const Mat<Dim> L = test::renormalisation_matrix<Dim>(scheme, P, i);
      worst_L = std::max(worst_L, (L - s * Mat<Dim>::Identity()).cwiseAbs().maxCoeff());
      worst_I = std::max(worst_I, (L - Mat<Dim>::Identity()).cwiseAbs().maxCoeff());
      worst_lambda = std::max(worst_lambda, std::abs(P.lambda[i] - s));
      EXPECT_LT((L - L.transpose()).norm(), 1e-14);
    }
    EXPECT_LT(worst_L, 1e-12) << "max |L - s I| in the interior, s = " << s;
    EXPECT_LT(worst_lambda, 1e-12) << "max |lambda - s| in the interior, s = " << s;
    EXPECT_LT(worst_I, this->l < 3.5 * this->dr ? 2e-2 : 1e-3) << "max |L - I| in the interior";
  }
}

TYPED_TEST(OperatorTest, LambdaIsTheSmallestEigenvalueOfL) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.2);
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const double lam = std::max(0.0, test::smallest_eigenvalue<Dim>(test::renormalisation_matrix<Dim>(scheme, P, i)));
    EXPECT_NEAR(P.lambda[i], lam, 1e-9) << "particle " << i;
    EXPECT_GE(P.lambda[i], 0.0);
  }
}

TYPED_TEST(OperatorTest, DensityDiffusionVanishesForLinearDensity) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.15);
  this->set_linear_fields(P); // the linear velocity gives ||D|| > 0, hence delta_ij > 0
  Config off = this->cfg;
  off.scheme.density_diffusion = false;
  DeltaLesSph<Dim> with(this->cfg), without(off);
  auto Q = P;
  const auto on_eval = test::evaluate<Dim>(with, P, this->no_walls);
  const auto off_eval = test::evaluate<Dim>(without, Q, this->no_walls);
  // Scale of one diffusion term without the gradient correction, with the capped delta.
  const double delta_max = this->cfg.scheme.delta_cap * this->l * this->cfg.scheme.c0;
  const auto& nl = with.neighbours();
  const auto inner = this->interior(P);
  ASSERT_GT(inner.size(), 20u);
  double worst = 0, worst_rel_drho = 0, worst_abs = 0;
  for (std::size_t i : inner) {
    ASSERT_GT(P.normD[i], 0.0);
    double scale = 0;
    for (const std::size_t j : nl.neighbours(i)) {
      scale += delta_max * 2.0 * std::abs(P.rho[j] - P.rho[i]) * with.kernel().F((P.r[j] - P.r[i]).norm()) * P.V[j];
    }
    const double D_i = on_eval.rates.drho[i] - off_eval.rates.drho[i];
    worst = std::max(worst, std::abs(D_i) / scale);
    worst_abs = std::max(worst_abs, std::abs(D_i));
    worst_rel_drho = std::max(worst_rel_drho, std::abs(D_i) / std::abs(off_eval.rates.drho[i]));
  }
  EXPECT_LT(worst, 1e-10) << "max |D_i| / sum_j |delta psi . gradW V_j| (uncorrected)";
  EXPECT_LT(worst_rel_drho, 5e-12) << "max |D_i| / |drho/dt|";

  // Control: a quadratic perturbation of the density is diffused (the test above is not trivial).
  auto R = P;
  for (std::size_t i = 0; i < R.n_owned; ++i) {
    const double s = (R.r[i] - 0.5 * (this->lo + this->hi)).squaredNorm() / (this->l * this->l);
    R.rho[i] += 1e-3 * this->rho0 * s;
    R.m[i] = R.rho[i] * std::pow(this->dr, Dim);
  }
  auto S = R;
  const auto q_on = test::evaluate<Dim>(with, R, this->no_walls);
  const auto q_off = test::evaluate<Dim>(without, S, this->no_walls);
  double smallest = 1e300;
  for (std::size_t i : inner) smallest = std::min(smallest, std::abs(q_on.rates.drho[i] - q_off.rates.drho[i]));
  EXPECT_GT(smallest, 1e4 * worst_abs) << "quadratic density: smallest |D_i| in the interior";
}

TYPED_TEST(OperatorTest, NoShiftingInTheInteriorOfRegularLattice) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.0);
  this->set_linear_fields(P); // non-zero max_j |u_ij|, so the limiter does not hide du
  ASSERT_TRUE(this->cfg.scheme.shifting);
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  const double U = this->cfg.scheme.U_max;
  for (std::size_t i : this->interior(P)) EXPECT_LT(P.du[i].norm(), 1e-12 * U) << "particle " << i;

  // Control: on the perturbed lattice the interior particles are shifted.
  auto Q = this->patch(0.15);
  this->set_linear_fields(Q);
  test::evaluate<Dim>(scheme, Q, this->no_walls);
  std::size_t moved = 0;
  const auto inner = this->interior(Q);
  for (std::size_t i : inner) moved += Q.du[i].norm() > 1e-6 * U ? 1 : 0;
  EXPECT_EQ(moved, inner.size());
}

TYPED_TEST(OperatorTest, ShiftingRespectsItsLimiter) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.2);
  this->set_linear_fields(P);
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  const auto& nl = scheme.neighbours();
  const double U = this->cfg.scheme.U_max;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    double max_u = 0;
    for (const unsigned j : nl.neighbours(i)) max_u = std::max(max_u, (P.u[j] - P.u[i]).norm());
    EXPECT_LE(P.du[i].norm(), 0.5 * U * (1 + 1e-14)) << i;
    EXPECT_LE(P.du[i].norm(), 0.5 * max_u * (1 + 1e-14)) << i;
  }
  // Shifting off: du = 0 everywhere.
  Config off = this->cfg;
  off.scheme.shifting = false;
  DeltaLesSph<Dim> plain(off);
  test::evaluate<Dim>(plain, P, this->no_walls);
  for (std::size_t i = 0; i < P.n_owned; ++i) EXPECT_EQ(P.du[i].norm(), 0.0);
}

// shifting_per_step: with hold_shifting, an evaluation at a moved state keeps du, the flags and
// the normals of the last one (the RK4 stages 2 to 4); without, it computes them again.
TYPED_TEST(OperatorTest, HoldShiftingKeepsDuFlagsAndNormals) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.2);
  this->set_linear_fields(P);
  DeltaLesSph<Dim> scheme(this->cfg);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  const std::vector<Vec<Dim>> du0(P.du.begin(), P.du.begin() + P.n_owned);
  const std::vector<Vec<Dim>> n0(P.normal.begin(), P.normal.begin() + P.n_owned);
  const std::vector<char> fs0(P.free_surface.begin(), P.free_surface.begin() + P.n_owned);
  std::size_t moved_du = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) moved_du += P.du[i].norm() > 0 ? 1 : 0;
  ASSERT_GT(moved_du, P.n_owned / 4); // the perturbed patch shifts (away from its surface)
  // A stage state: every particle moved by a third of dr along a field that is not uniform.
  for (std::size_t i = 0; i < P.n_owned; ++i) P.r[i][0] += 0.33 * this->dr * std::sin(1e3 * P.r[i][0] + i);
  scheme.hold_shifting(true);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    EXPECT_EQ(P.du[i], du0[i]) << i;
    EXPECT_EQ(P.normal[i], n0[i]) << i;
    EXPECT_EQ(P.free_surface[i], fs0[i]) << i;
  }
  scheme.hold_shifting(false);
  test::evaluate<Dim>(scheme, P, this->no_walls);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) changed += P.du[i] != du0[i] ? 1 : 0;
  EXPECT_GT(changed, P.n_owned / 4);
}

TYPED_TEST(OperatorTest, FreeSurfaceOnPatchEdgesOnly) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->patch(0.0);
  DeltaLesSph<Dim> scheme(this->cfg);
  const auto e = test::evaluate<Dim>(scheme, P, this->no_walls);
  const double dr = this->dr;
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    flagged += P.free_surface[i] ? 1 : 0;
    EXPECT_GE(P.lambda[i], 0.0);
    EXPECT_LE(P.lambda[i], 1.0 + 1e-3);
    // The outermost layer (first particle row inside each face of the patch).
    if (!test::inside<Dim>(P.r[i], this->lo, this->hi, dr)) {
      EXPECT_LT(P.lambda[i], this->cfg.scheme.fs_lambda_interior) << "edge particle " << i;
      EXPECT_TRUE(P.free_surface[i]) << "edge particle " << i;
    }
  }
  EXPECT_EQ(e.report.n_free_surface, flagged);
  // lambda = 1 up to the lattice sum of the kernel (0.984 at the 3D default l = 2.7 dr).
  const double tol = this->l < 3.5 * dr ? 2e-2 : 1e-3;
  for (std::size_t i : this->interior(P)) {
    EXPECT_NEAR(P.lambda[i], 1.0, tol) << i;
    EXPECT_FALSE(P.free_surface[i]) << i;
  }
  // Top row away from the lateral edges: outward normal e_z.
  constexpr int z = z_axis<Dim>;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    if (this->hi[z] - P.r[i][z] > dr) continue;
    Vec<Dim> lo = this->lo, hi = this->hi;
    lo[z] = -1;
    hi[z] = 1;
    if (!test::inside<Dim>(P.r[i], lo, hi, this->l + dr)) continue;
    EXPECT_GT(P.normal[i].dot(e_z<Dim>()), 0.99) << "top particle " << i;
  }
}

} // namespace
} // namespace sloshsph
