// Mirror ghosts of the rectangular tank (src/boundary/walls.hpp, docs/scheme.md, section 5): counts
// and positions of the images near walls, edges and corners; velocity, pressure, density,
// gradient and shifting images; and the scheme near walls (no spurious free surface, exact
// gradients of the hydrostatic field, free-slip vs no-slip wall friction).
#include "boundary/walls.hpp"
#include "scheme/delta_les_sph.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <vector>

namespace sloshsph {
namespace {

template <class T> class WallTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;

  WallTest() : cfg(test::make_config<Dim>(20, 0.02)), l(cfg.l()), rho0(cfg.fluid.rho0), c0(cfg.scheme.c0) {
    if constexpr (Dim == 2) {
      box << 0.10, 0.06;
    } else {
      box << 0.10, 0.06, 0.06;
    }
  }

  MirrorWalls<Dim> walls(WallType type) const { return MirrorWalls<Dim>(box, type, rho0, c0); }

  // One owned particle at x, with a velocity and density that make every image distinguishable.
  Particles<Dim> single(const Vec<Dim>& x) const {
    auto P = test::make_particles<Dim>({x}, rho0 * 1.003, cfg.dr());
    for (int a = 0; a < Dim; ++a) P.u[0][a] = 0.3 + 0.7 * a;
    P.p[0] = state_pressure(P.rho[0]);
    P.V[0] = P.m[0] / P.rho[0];
    return P;
  }

  // The state equation (3).
  double state_pressure(double rho) const { return c0 * c0 * (rho - rho0); }

  Vec<Dim> centre() const { return 0.5 * box; }

  Config cfg;
  double l, rho0, c0;
  Vec<Dim> box;
};
TYPED_TEST_SUITE(WallTest, test::Dims);

// The image of x across the walls named in mask (0 or box[a] on axis a, the nearer one).
template <int Dim> Vec<Dim> mirror(Vec<Dim> x, unsigned mask, const Vec<Dim>& box) {
  for (int a = 0; a < Dim; ++a)
    if (mask & (1u << a)) x[a] = x[a] < box[a] / 2 ? -x[a] : 2 * box[a] - x[a];
  return x;
}

TYPED_TEST(WallTest, NoGhostAwayFromTheWalls) {
  constexpr int Dim = TestFixture::Dim;
  auto P = this->single(this->centre());
  this->walls(WallType::FreeSlip).make_ghosts(P, this->l);
  EXPECT_EQ(P.n_owned, 1u);
  EXPECT_EQ(P.size(), 1u);
  // Exactly at the reach: no image (the kernel vanishes there).
  Vec<Dim> x = this->centre();
  x[0] = this->l;
  auto Q = this->single(x);
  this->walls(WallType::FreeSlip).make_ghosts(Q, this->l);
  EXPECT_EQ(Q.size(), 1u);
}

TYPED_TEST(WallTest, OneGhostNearEachWall) {
  constexpr int Dim = TestFixture::Dim;
  const auto W = this->walls(WallType::FreeSlip);
  for (int a = 0; a < Dim; ++a) {
    for (bool high : {false, true}) {
      Vec<Dim> x = this->centre();
      x[a] = high ? this->box[a] - 0.3 * this->l : 0.3 * this->l;
      auto P = this->single(x);
      P.id[0] = 42;
      W.make_ghosts(P, this->l);
      ASSERT_EQ(P.size(), 2u) << "axis " << a << (high ? " high" : " low");
      EXPECT_EQ(P.n_owned, 1u);
      EXPECT_EQ(P.source[1], 0u);
      EXPECT_EQ(P.flip[1], 1u << a);
      EXPECT_EQ(P.id[1], 42);
      Vec<Dim> expected = x;
      expected[a] = high ? 2 * this->box[a] - x[a] : -x[a];
      EXPECT_LT((P.r[1] - expected).norm(), 1e-15);
      // The wall lies half-way between the particle and its image.
      EXPECT_NEAR(0.5 * (P.r[1][a] + x[a]), high ? this->box[a] : 0.0, 1e-15);
    }
  }
}

// A periodic x axis: near x = 0 the image is the copy at x + L with the source's state
// unchanged (flip 0: a fluid neighbour); combined with a wall below, the shifted copy is also
// mirrored, and only that one has a hydrostatic correction.
TYPED_TEST(WallTest, PeriodicAxisGivesShiftedCopies) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  const MirrorWalls<Dim> W(this->box, WallType::NoSlip, this->rho0, this->c0, false, 1u);
  Vec<Dim> x = this->centre();
  x[0] = 0.3 * this->l;
  x[z] = 0.4 * this->l; // near the bottom wall too
  auto P = this->single(x);
  W.make_ghosts(P, this->l);
  ASSERT_EQ(P.size(), 4u);
  Vec<Dim> g_eff = Vec<Dim>::Zero();
  g_eff[z] = -9.81;
  W.update_state(P, g_eff);
  int seen = 0;
  for (std::size_t g = 1; g < P.size(); ++g) {
    Vec<Dim> expected = x;
    if (P.flip[g] & (1u << z)) expected[z] = -x[z];
    const bool shifted = std::abs(P.r[g][0] - x[0]) > 0.5 * this->box[0];
    if (shifted) expected[0] = x[0] + this->box[0];
    EXPECT_LT((P.r[g] - expected).norm(), 1e-15);
    EXPECT_EQ(P.flip[g] & 1u, 0u) << "a periodic axis is never mirrored";
    if (P.flip[g] == 0) { // the pure copy: the same state, bit for bit
      ++seen;
      EXPECT_TRUE(shifted);
      EXPECT_EQ(P.u[g], P.u[0]);
      EXPECT_EQ(P.rho[g], P.rho[0]);
      EXPECT_EQ(P.p[g], P.p[0]);
    } else { // mirrored in z: hydrostatic correction across the bottom only
      EXPECT_NEAR(P.p[g], P.p[0] + this->rho0 * 9.81 * 2 * x[z], 1e-9 * this->rho0 * 9.81 * this->l);
      EXPECT_EQ(P.u[g], Vec<Dim>(-P.u[0])); // no-slip, one wall
    }
  }
  EXPECT_EQ(seen, 1);
  // Just outside the high end (inside an RK stage): the copy lands just inside the low end.
  Vec<Dim> y = this->centre();
  y[0] = this->box[0] + 0.1 * this->l;
  auto Q = this->single(y);
  W.make_ghosts(Q, this->l);
  ASSERT_EQ(Q.size(), 2u);
  EXPECT_NEAR(Q.r[1][0], 0.1 * this->l, 1e-15);
}

TYPED_TEST(WallTest, ThreeGhostsNearAnEdge) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  Vec<Dim> x = this->centre();
  x[0] = 0.2 * this->l;                 // near x = 0
  x[z] = this->box[z] - 0.45 * this->l; // near the lid
  auto P = this->single(x);
  this->walls(WallType::FreeSlip).make_ghosts(P, this->l);
  ASSERT_EQ(P.size(), 4u);
  std::vector<unsigned> masks;
  for (std::size_t g = 1; g < P.size(); ++g) {
    masks.push_back(P.flip[g]);
    EXPECT_EQ(P.source[g], 0u);
    EXPECT_LT((P.r[g] - mirror<Dim>(x, P.flip[g], this->box)).norm(), 1e-15) << "mask " << P.flip[g];
  }
  std::sort(masks.begin(), masks.end());
  EXPECT_EQ(masks, (std::vector<unsigned>{1u, 1u << z, 1u | (1u << z)})); // sorted: 1 < 2^z < 1 + 2^z
}

TYPED_TEST(WallTest, SevenGhostsNearACorner) {
  constexpr int Dim = TestFixture::Dim;
  if constexpr (Dim == 3) {
    Vec<Dim> x;
    x << this->box[0] - 0.1 * this->l, 0.5 * this->l, 0.7 * this->l;
    auto P = this->single(x);
    this->walls(WallType::NoSlip).make_ghosts(P, this->l);
    ASSERT_EQ(P.size(), 8u);
    std::vector<unsigned> masks;
    for (std::size_t g = 1; g < P.size(); ++g) {
      masks.push_back(P.flip[g]);
      EXPECT_LT((P.r[g] - mirror<Dim>(x, P.flip[g], this->box)).norm(), 1e-15);
    }
    std::sort(masks.begin(), masks.end());
    EXPECT_EQ(masks, (std::vector<unsigned>{1, 2, 3, 4, 5, 6, 7}));
  } else {
    // 2D: a corner is an edge of two walls: three images.
    Vec<Dim> x(0.1 * this->l, 0.6 * this->l);
    auto P = this->single(x);
    this->walls(WallType::NoSlip).make_ghosts(P, this->l);
    EXPECT_EQ(P.size(), 4u);
  }
}

TYPED_TEST(WallTest, GhostRangeIsRebuiltInSourceOrder) {
  constexpr int Dim = TestFixture::Dim;
  const double dr = this->cfg.dr();
  auto pts = test::cube_lattice<Dim>(8, dr); // in the low corner of the box
  auto P = test::make_particles<Dim>(pts, this->rho0, dr);
  const auto W = this->walls(WallType::FreeSlip);
  W.make_ghosts(P, this->l);
  const auto first = P;
  ASSERT_GT(P.n_ghost(), 0u);
  for (std::size_t g = P.n_owned + 1; g < P.size(); ++g) EXPECT_LE(P.source[g - 1], P.source[g]);
  // Rebuilding from the same owned positions gives the same ghosts (the old range is replaced).
  W.make_ghosts(P, this->l);
  ASSERT_EQ(P.size(), first.size());
  for (std::size_t g = P.n_owned; g < P.size(); ++g) {
    EXPECT_EQ(P.r[g], first.r[g]);
    EXPECT_EQ(P.flip[g], first.flip[g]);
  }
  // Count per particle: 2^k - 1 for k walls within reach.
  std::size_t expected = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    int k = 0;
    for (int a = 0; a < Dim; ++a) k += (P.r[i][a] < this->l || this->box[a] - P.r[i][a] < this->l) ? 1 : 0;
    expected += (std::size_t{1} << k) - 1;
  }
  EXPECT_EQ(P.n_ghost(), expected);
}

TYPED_TEST(WallTest, FreeSlipReflectsTheNormalVelocityOnly) {
  constexpr int Dim = TestFixture::Dim;
  Vec<Dim> x = Vec<Dim>::Constant(0.3 * this->l); // near every low wall: 2^Dim - 1 images
  auto P = this->single(x);
  const auto W = this->walls(WallType::FreeSlip);
  EXPECT_FALSE(W.no_slip());
  W.make_ghosts(P, this->l);
  W.update_state(P, Vec<Dim>(Vec<Dim>::Zero()));
  ASSERT_EQ(P.size(), (std::size_t{1} << Dim));
  for (std::size_t g = 1; g < P.size(); ++g) {
    for (int a = 0; a < Dim; ++a) {
      const double expected = (P.flip[g] & (1u << a)) ? -P.u[0][a] : P.u[0][a];
      EXPECT_EQ(P.u[g][a], expected) << "mask " << P.flip[g] << " axis " << a;
    }
    EXPECT_EQ(P.u_inviscid[g], P.u[g]) << "mask " << P.flip[g]; // the inviscid terms see the same
    // The pair mean has no normal component across each mirrored wall.
    for (int a = 0; a < Dim; ++a) {
      if (P.flip[g] & (1u << a)) {
        EXPECT_EQ(P.u[g][a] + P.u[0][a], 0.0);
      }
    }
  }
}

TYPED_TEST(WallTest, NoSlipReversesTheVelocityOncePerWall) {
  constexpr int Dim = TestFixture::Dim;
  Vec<Dim> x = Vec<Dim>::Constant(0.3 * this->l);
  auto P = this->single(x);
  const auto W = this->walls(WallType::NoSlip);
  EXPECT_TRUE(W.no_slip());
  W.make_ghosts(P, this->l);
  W.update_state(P, Vec<Dim>(Vec<Dim>::Zero()));
  ASSERT_EQ(P.size(), (std::size_t{1} << Dim));
  for (std::size_t g = 1; g < P.size(); ++g) {
    const int k = std::popcount(P.flip[g]);
    const Vec<Dim> expected = (k % 2 ? -1.0 : 1.0) * P.u[0];
    EXPECT_EQ(P.u[g], expected) << "mask " << P.flip[g];
    // The inviscid terms see the free-slip image: normal components reflected, tangential kept.
    for (int a = 0; a < Dim; ++a)
      EXPECT_EQ(P.u_inviscid[g][a], (P.flip[g] & (1u << a)) ? -P.u[0][a] : P.u[0][a]) << "mask " << P.flip[g];
  }
}

TYPED_TEST(WallTest, PressureCarriesTheHydrostaticCorrection) {
  constexpr int Dim = TestFixture::Dim;
  for (double a_tank : {0.0, 25.0, -91.2}) { // -9.3 g: g_eff points up
    Vec<Dim> g_eff = -(9.81 + a_tank) * e_z<Dim>();
    Vec<Dim> x;
    x.setConstant(0.25 * this->l);
    x[0] = this->box[0] - 0.6 * this->l;
    for (WallType type : {WallType::FreeSlip, WallType::NoSlip}) {
      auto P = this->single(x);
      const auto W = this->walls(type);
      W.make_ghosts(P, this->l);
      W.update_state(P, g_eff);
      ASSERT_EQ(P.size(), (std::size_t{1} << Dim));
      for (std::size_t g = 1; g < P.size(); ++g) {
        const double p_g = P.p[0] + this->rho0 * g_eff.dot(P.r[g] - P.r[0]);
        EXPECT_NEAR(P.p[g], p_g, 1e-12 * std::abs(p_g) + 1e-12);
        EXPECT_NEAR(P.rho[g], this->rho0 + p_g / (this->c0 * this->c0), 1e-12 * this->rho0);
        // rho_g obeys the state equation (3) with the ghost pressure.
        EXPECT_NEAR(this->state_pressure(P.rho[g]), P.p[g], 1e-9 * (std::abs(P.p[g]) + 1));
        EXPECT_EQ(P.m[g], P.m[0]);
        EXPECT_EQ(P.V[g], P.V[0]);
      }
    }
  }
}

TYPED_TEST(WallTest, GhostPressureContinuesAHydrostaticField) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  const double a_tank = 12.0, g = 9.81 + a_tank, H = 0.03;
  const Vec<Dim> g_eff = -g * e_z<Dim>();
  auto pts = test::cube_lattice<Dim>(6, this->cfg.dr());
  auto P = test::make_particles<Dim>(pts, this->rho0, this->cfg.dr());
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    P.p[i] = this->rho0 * g * (H - P.r[i][z]);
    P.rho[i] = this->rho0 + P.p[i] / (this->c0 * this->c0);
  }
  const auto W = this->walls(WallType::FreeSlip);
  W.make_ghosts(P, this->l);
  W.update_state(P, g_eff);
  for (std::size_t k = P.n_owned; k < P.size(); ++k) {
    const double p = this->rho0 * g * (H - P.r[k][z]);
    EXPECT_NEAR(P.p[k], p, 1e-10 * this->rho0 * g * H);
  }
}

TYPED_TEST(WallTest, GradientImagesKeepTheHydrostaticGradient) {
  constexpr int Dim = TestFixture::Dim;
  const Vec<Dim> g_eff = -(9.81 - 4.0) * e_z<Dim>();
  const Vec<Dim> grad_h = this->rho0 * g_eff / (this->c0 * this->c0);
  Vec<Dim> x = Vec<Dim>::Constant(0.2 * this->l);
  auto P = this->single(x);
  const auto W = this->walls(WallType::NoSlip);
  W.make_ghosts(P, this->l);
  W.update_state(P, g_eff);
  // A hydrostatic gradient is unchanged by every image.
  P.grad_rho[0] = grad_h;
  P.normD[0] = 3.5;
  P.lambda[0] = 0.61;
  W.update_gradients(P, g_eff);
  for (std::size_t g = 1; g < P.size(); ++g) {
    EXPECT_LT((P.grad_rho[g] - grad_h).norm(), 1e-14 * grad_h.norm()) << "mask " << P.flip[g];
    EXPECT_EQ(P.normD[g], 3.5);
    EXPECT_EQ(P.lambda[g], 0.61);
  }
  // A perturbation on top of it is mirrored (normal components reversed).
  Vec<Dim> delta;
  for (int a = 0; a < Dim; ++a) delta[a] = 0.1 * (a + 1);
  P.grad_rho[0] = grad_h + delta;
  W.update_gradients(P, g_eff);
  for (std::size_t g = 1; g < P.size(); ++g) {
    const Vec<Dim> expected = grad_h + MirrorWalls<Dim>::reflect(delta, P.flip[g]);
    EXPECT_LT((P.grad_rho[g] - expected).norm(), 1e-14 * expected.norm()) << "mask " << P.flip[g];
  }
}

TYPED_TEST(WallTest, ShiftingAndNormalsAreMirrored) {
  constexpr int Dim = TestFixture::Dim;
  Vec<Dim> x = Vec<Dim>::Constant(0.2 * this->l);
  x[0] = this->box[0] - 0.5 * this->l;
  auto P = this->single(x);
  const auto W = this->walls(WallType::FreeSlip);
  W.make_ghosts(P, this->l);
  for (int a = 0; a < Dim; ++a) {
    P.du[0][a] = 0.01 * (a + 1);
    P.normal[0][a] = a == 0 ? 0.6 : 0.8 / std::sqrt(double(Dim - 1));
  }
  P.free_surface[0] = 1;
  W.update_surface(P);
  W.update_shifting(P);
  ASSERT_EQ(P.size(), (std::size_t{1} << Dim));
  for (std::size_t g = 1; g < P.size(); ++g) {
    for (int a = 0; a < Dim; ++a) {
      const double s = (P.flip[g] & (1u << a)) ? -1.0 : 1.0;
      EXPECT_EQ(P.du[g][a], s * P.du[0][a]);
      EXPECT_EQ(P.normal[g][a], s * P.normal[0][a]);
    }
    EXPECT_EQ(P.free_surface[g], 1);
  }
}

// The fluid at rest in the tank: a regular lattice with its first layer dr/2 from the walls,
// filled to depth H, hydrostatic density.
template <int Dim> Particles<Dim> resting_layer(const Config& cfg, const Vec<Dim>& box, double H, double g) {
  const double dr = cfg.dr();
  std::array<int, Dim> n;
  for (int a = 0; a < Dim; ++a) n[a] = static_cast<int>(std::lround(box[a] / dr));
  n[Dim - 1] = static_cast<int>(std::lround(H / dr));
  auto P = test::make_particles<Dim>(test::lattice<Dim>(n, dr), cfg.fluid.rho0, dr);
  const double c0 = cfg.scheme.c0, rho0 = cfg.fluid.rho0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    P.rho[i] = rho0 + rho0 * g * (H - P.r[i][Dim - 1]) / (c0 * c0);
    P.m[i] = P.rho[i] * std::pow(dr, Dim);
  }
  return P;
}

TYPED_TEST(WallTest, WallsDoNotLookLikeAFreeSurface) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  // A smaller box than the paper's so that the 3D test stays fast: 16 x 10 (x 10) x 12 layers.
  Config cfg = this->cfg;
  const double dr = cfg.dr();
  Vec<Dim> box = Vec<Dim>::Constant(10 * dr);
  box[0] = 16 * dr;
  box[z] = 20 * dr;
  const double H = 12 * dr, a_tank = 3.0, g = cfg.scheme.gravity + a_tank;
  auto P = resting_layer<Dim>(cfg, box, H, g);
  for (WallType type : {WallType::FreeSlip, WallType::NoSlip}) {
    MirrorWalls<Dim> W(box, type, cfg.fluid.rho0, cfg.scheme.c0);
    DeltaLesSph<Dim> scheme(cfg);
    auto Q = P;
    const auto e = test::evaluate<Dim>(scheme, Q, W, a_tank);
    const double tol = cfg.l() < 3.5 * dr ? 2e-2 : 1e-3; // lattice sum of the kernel (see test_operators)
    const Vec<Dim> grad_h = -cfg.fluid.rho0 * g * e_z<Dim>() / (cfg.scheme.c0 * cfg.scheme.c0);
    for (std::size_t i = 0; i < Q.n_owned; ++i) {
      const double depth = H - Q.r[i][z];
      if (depth < 0.6 * dr) { // top row: free surface
        EXPECT_TRUE(Q.free_surface[i]) << "top particle " << i;
        EXPECT_LT(Q.lambda[i], cfg.scheme.fs_lambda_interior);
      } else if (depth > cfg.l() + dr) { // below the surface, walls or not
        EXPECT_FALSE(Q.free_surface[i]) << "particle " << i << " at depth " << depth / dr << " dr";
        EXPECT_NEAR(Q.lambda[i], 1.0, tol) << "particle " << i;
        // The ghosts continue the hydrostatic density linearly: the gradient stays exact.
        EXPECT_LT((Q.grad_rho[i] - grad_h).norm(), 1e-9 * grad_h.norm()) << "particle " << i;
        // The ghosts continue the lattice: no shifting next to the walls either.
        EXPECT_LT(Q.du[i].norm(), 1e-12 * cfg.scheme.U_max) << "particle " << i;
      }
    }
    // At rest, the two load estimates agree, and are close to the weight M (g + a) (within the
    // lattice sum of the kernel: -0.984 M g at the 3D default support).
    double M = 0;
    for (std::size_t i = 0; i < Q.n_owned; ++i) M += Q.m[i];
    EXPECT_NEAR(e.report.Fz_pairs, e.report.Fz_momentum, 1e-10 * M * g);
    EXPECT_NEAR(e.report.Fz_pairs, -M * g, 2 * tol * M * g);
  }
}

// Near a free-slip bottom, a hydrostatic density with a pure strain u = s (x - x_c) e_x - s z e_z
// is continued linearly by the ghosts (the strain is compatible with the free-slip images and the
// ghost density carries the hydrostatic correction): the velocity gradient is exact and the
// density diffusion (6) vanishes right down to the wall, though ||D|| > 0 activates it.
TYPED_TEST(WallTest, LinearFieldsStayExactNextToAFreeSlipBottom) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  Config cfg = this->cfg;
  const double dr = cfg.dr(), l = cfg.l(), rho0 = this->rho0, c0 = this->c0;
  const double a_tank = -4.0, g = cfg.scheme.gravity + a_tank, H = 0.03, s = 3.0;
  std::array<int, Dim> n;
  n.fill(Dim == 2 ? 30 : 18);
  n[z] = Dim == 2 ? 12 : 8;
  Vec<Dim> origin = 0.5 * this->box - 0.5 * dr * Vec<Dim>::Constant(n[0]);
  if constexpr (Dim == 3) origin[1] = 0.5 * this->box[1] - 0.5 * dr * n[1];
  origin[z] = 0;
  auto P = test::make_particles<Dim>(test::lattice<Dim>(n, dr, origin), rho0, dr);
  test::perturb<Dim>(P.r, 0.1 * dr, 31u);
  for (auto& x : P.r) x[z] = std::max(x[z], 0.05 * dr); // stay inside the tank
  const double x_c = 0.5 * this->box[0];
  Mat<Dim> A = Mat<Dim>::Zero();
  A(0, 0) = s;
  A(z, z) = -s;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    P.rho[i] = rho0 + rho0 * g * (H - P.r[i][z]) / (c0 * c0);
    P.m[i] = P.rho[i] * std::pow(dr, Dim);
    P.u[i] = s * (P.r[i][0] - x_c) * Vec<Dim>::Unit(0) - s * P.r[i][z] * Vec<Dim>::Unit(z);
  }
  const auto W = this->walls(WallType::FreeSlip);
  Config off = cfg;
  off.scheme.density_diffusion = false;
  DeltaLesSph<Dim> with(cfg), without(off);
  auto Q = P;
  const auto e_on = test::evaluate<Dim>(with, P, W, a_tank);
  const auto e_off = test::evaluate<Dim>(without, Q, W, a_tank);
  for (std::size_t k = P.n_owned; k < P.size(); ++k) ASSERT_EQ(P.flip[k], 1u << z) << "bottom images only";
  // Particles whose support is full (fluid plus images): away from the slab's sides and top.
  Vec<Dim> lo = origin, hi = origin + dr * Vec<Dim>::Constant(n[0]);
  if constexpr (Dim == 3) hi[1] = origin[1] + dr * n[1];
  lo[z] = -1.0;
  hi[z] = n[z] * dr;
  const auto inner = test::interior<Dim>(P, lo, hi, l + dr);
  std::size_t near_wall = 0;
  const Vec<Dim> grad_h = -rho0 * g * e_z<Dim>() / (c0 * c0);
  for (std::size_t i : inner) {
    near_wall += P.r[i][z] < l ? 1 : 0;
    EXPECT_LT((with.velocity_gradient(P, i) - A).norm(), 1e-10 * A.norm())
        << "particle " << i << " at z = " << P.r[i][z] / dr << " dr";
    EXPECT_LT((P.grad_rho[i] - grad_h).norm(), 1e-9 * grad_h.norm()) << "particle " << i;
    ASSERT_GT(P.normD[i], 0.0);
    const double D_i = e_on.rates.drho[i] - e_off.rates.drho[i];
    EXPECT_LT(std::abs(D_i), 1e-11 * std::abs(e_off.rates.drho[i]) + 1e-9 * rho0 * s)
        << "particle " << i << " at z = " << P.r[i][z] / dr << " dr";
  }
  EXPECT_GT(near_wall, 5u);
}

TYPED_TEST(WallTest, FreeSlipHasNoFrictionForTangentialFlow) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = z_axis<Dim>;
  // A slab next to the bottom only (far from the lateral walls), sliding along x.
  Config cfg = this->cfg;
  const double dr = cfg.dr();
  std::array<int, Dim> n;
  n.fill(Dim == 2 ? 12 : 8);
  n[z] = 5;
  Vec<Dim> origin = 0.5 * this->box - 0.5 * dr * Vec<Dim>::Constant(n[0]);
  if constexpr (Dim == 3) origin[1] = 0.5 * this->box[1] - 0.5 * dr * n[1];
  origin[z] = 0;
  auto pts = test::lattice<Dim>(n, dr, origin);
  auto P = test::make_particles<Dim>(pts, cfg.fluid.rho0, dr);
  for (std::size_t i = 0; i < P.n_owned; ++i) P.u[i] = 0.2 * Vec<Dim>::Unit(0);
  cfg.scheme.shifting = false;
  DeltaLesSph<Dim> scheme(cfg);
  auto free = P, stuck = P;
  const auto W_free = this->walls(WallType::FreeSlip);
  const auto W_stuck = this->walls(WallType::NoSlip);
  const auto ef = test::evaluate<Dim>(scheme, free, W_free);
  for (std::size_t g = free.n_owned; g < free.size(); ++g) ASSERT_EQ(free.flip[g], 1u << z) << "bottom images only";
  EXPECT_EQ(ef.report.powers[P_viscous_wall], 0.0);
  const auto es = test::evaluate<Dim>(scheme, stuck, W_stuck);
  EXPECT_LT(es.report.powers[P_viscous_wall], 0.0);
  // No-slip friction decelerates the bottom row along the flow.
  for (std::size_t i = 0; i < stuck.n_owned; ++i) {
    if (stuck.r[i][z] < dr) {
      EXPECT_LT(es.rates.du[i][0], 0.0) << i;
    }
  }
  // ... and the friction is part of P_viscous + P_turbulent.
  EXPECT_LE(es.report.powers[P_viscous] + es.report.powers[P_turbulent],
            es.report.powers[P_viscous_wall] * (1 - 1e-12));
}

} // namespace
} // namespace sloshsph
