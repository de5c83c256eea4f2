// The tank's shape (src/boundary/geometry.hpp): the box's inside test, signed distance, normal,
// volume and bounding box in 2D and 3D, with and without periodic axes; the safety net's put-back;
// the factory; and the places that need a box refusing another shape.
#include "boundary/geometry.hpp"
#include "boundary/walls.hpp"
#include "particles/initial_state.hpp"
#include "run/fill_count.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloshsph {
namespace {

template <class T> class GeometryTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
  static constexpr int z = z_axis<Dim>;

  GeometryTest() {
    if constexpr (Dim == 2) {
      size << 0.10, 0.06;
    } else {
      size << 0.10, 0.04, 0.06;
    }
  }

  Vec<Dim> at(double x, double zz, double y = 0.02) const {
    Vec<Dim> p;
    p[0] = x;
    if constexpr (Dim == 3) p[1] = y;
    p[z] = zz;
    return p;
  }
  Vec<Dim> unit(int a, double sign) const {
    Vec<Dim> e = Vec<Dim>::Zero();
    e[a] = sign;
    return e;
  }

  Vec<Dim> size;
};
TYPED_TEST_SUITE(GeometryTest, test::Dims);

TYPED_TEST(GeometryTest, InsideIsStrictlyWithinTheWalls) {
  constexpr int Dim = TestFixture::Dim;
  const BoxTank<Dim> box(this->size);
  EXPECT_TRUE(box.inside(0.5 * this->size));
  EXPECT_TRUE(box.inside(this->at(1e-9, 0.03)));
  EXPECT_FALSE(box.inside(this->at(0.0, 0.03)));  // on the wall
  EXPECT_FALSE(box.inside(this->at(0.10, 0.03))); // on the other
  EXPECT_FALSE(box.inside(this->at(0.05, -1e-6)));
  EXPECT_FALSE(box.inside(this->at(0.05, 0.07)));
  EXPECT_FALSE(box.inside(this->at(0.11, 0.03)));
  if constexpr (Dim == 3) {
    EXPECT_FALSE(box.inside(this->at(0.05, 0.03, -0.001)));
    EXPECT_FALSE(box.inside(this->at(0.05, 0.03, 0.041)));
  }
}

TYPED_TEST(GeometryTest, SignedDistanceIsNegativeInsideAndExactOutside) {
  constexpr int Dim = TestFixture::Dim;
  const BoxTank<Dim> box(this->size);
  // Inside: minus the distance to the nearest wall.
  EXPECT_NEAR(box.signed_distance(this->at(0.004, 0.03)), -0.004, 1e-15);
  EXPECT_NEAR(box.signed_distance(this->at(0.05, 0.055)), -0.005, 1e-15);
  EXPECT_NEAR(box.signed_distance(this->at(0.097, 0.03)), -0.003, 1e-15);
  EXPECT_NEAR(box.signed_distance(0.5 * this->size), -0.5 * this->size.minCoeff(), 1e-15);
  EXPECT_EQ(box.signed_distance(this->at(0.0, 0.03)), 0.0);
  // Outside a face: the distance to it; outside an edge: to the edge.
  EXPECT_NEAR(box.signed_distance(this->at(-0.002, 0.03)), 0.002, 1e-15);
  EXPECT_NEAR(box.signed_distance(this->at(0.05, 0.064)), 0.004, 1e-15);
  EXPECT_NEAR(box.signed_distance(this->at(0.103, -0.004)), 0.005, 1e-15);
  if constexpr (Dim == 3) {
    EXPECT_NEAR(box.signed_distance(this->at(0.05, 0.03, 0.0015)), -0.0015, 1e-15);
    EXPECT_NEAR(box.signed_distance(this->at(-0.001, 0.062, 0.042)), 3e-3, 1e-15); // corner: sqrt(1 + 4 + 4) mm
  }
}

TYPED_TEST(GeometryTest, NormalPointsOutOfTheNearestWall) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = TestFixture::z;
  const BoxTank<Dim> box(this->size);
  EXPECT_EQ(box.normal(this->at(0.004, 0.03)), this->unit(0, -1));
  EXPECT_EQ(box.normal(this->at(0.097, 0.03)), this->unit(0, 1));
  EXPECT_EQ(box.normal(this->at(0.05, 0.002)), this->unit(z, -1));
  EXPECT_EQ(box.normal(this->at(0.05, 0.058)), this->unit(z, 1));
  EXPECT_NEAR((box.normal(this->at(0.05, 0.07)) - this->unit(z, 1)).norm(), 0.0, 1e-15); // outside a face
  // Outside an edge: from the edge towards the point.
  const Vec<Dim> n = box.normal(this->at(0.103, -0.004));
  EXPECT_NEAR(n[0], 0.6, 1e-12); // q = 3 mm and 4 mm, each to the rounding of a difference
  EXPECT_NEAR(n[z], -0.8, 1e-12);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
  if constexpr (Dim == 3) {
    EXPECT_EQ(box.normal(this->at(0.05, 0.03, 0.039)), this->unit(1, 1));
    EXPECT_EQ(box.normal(this->at(0.05, 0.03, 0.001)), this->unit(1, -1));
  }
  // The normal is the gradient of the signed distance.
  const Vec<Dim> x = this->at(0.091, 0.053, 0.017);
  const double h = 1e-7;
  for (int a = 0; a < Dim; ++a) {
    const Vec<Dim> e = this->unit(a, h);
    EXPECT_NEAR((box.signed_distance(x + e) - box.signed_distance(x - e)) / (2 * h), box.normal(x)[a], 1e-6);
  }
}

TYPED_TEST(GeometryTest, VolumeAndBoundingBox) {
  constexpr int Dim = TestFixture::Dim;
  const BoxTank<Dim> box(this->size);
  const double section = Dim == 3 ? 0.10 * 0.04 : 0.10;
  EXPECT_NEAR(box.volume(), section * 0.06, 1e-18);
  EXPECT_NEAR(box.volume_below(0.03, 1.0), section * 0.03, 1e-18);
  EXPECT_EQ(box.volume_below(-1.0, 1.0), 0.0);
  EXPECT_EQ(box.volume_below(1.0, 1.0), box.volume());
  // The factor is multiplied in first: the bits of the budget's rho0 g L W H.
  const double rho0 = 900.0, g = 9.81;
  const double W = Dim == 3 ? this->size[1] : 1.0;
  EXPECT_EQ(box.volume_below(0.03, rho0 * g), rho0 * g * this->size[0] * W * 0.03);
  EXPECT_EQ(box.bounding_box().lo, Vec<Dim>::Zero());
  EXPECT_EQ(box.bounding_box().hi, this->size);
  EXPECT_TRUE(box.is_box());
  EXPECT_EQ(box.periodic(), 0u);
}

TYPED_TEST(GeometryTest, PeriodicAxesHaveNoWalls) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = TestFixture::z;
  const BoxTank<Dim> box(this->size, 1u); // periodic in x
  EXPECT_EQ(box.periodic(), 1u);
  EXPECT_TRUE(box.inside(this->at(-0.02, 0.03)));
  EXPECT_TRUE(box.inside(this->at(0.0, 0.03)));
  EXPECT_FALSE(box.inside(this->at(0.05, 0.0)));
  // Near the periodic end, the nearest wall is a walled axis's.
  const Vec<Dim> x = this->at(0.001, 0.01);
  EXPECT_NEAR(box.signed_distance(x), -0.01, 1e-15);
  EXPECT_EQ(box.normal(x), this->unit(z, -1));
  EXPECT_EQ(box.bounding_box().hi, this->size); // one period
  // No wall at all: every axis periodic.
  const BoxTank<Dim> open(this->size, (1u << Dim) - 1);
  EXPECT_EQ(open.signed_distance(x), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(open.normal(x), Vec<Dim>::Zero());
  EXPECT_TRUE(open.inside(this->at(-1.0, 2.0)));
}

TYPED_TEST(GeometryTest, PutBackReflectsAboutTheMarginAndWrapsPeriodicAxes) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = TestFixture::z;
  const double margin = 5e-5, depth = 5e-4;
  const BoxTank<Dim> box(this->size);
  // Inside, farther than the margin: untouched.
  Vec<Dim> x = this->at(0.05, 0.03), u = Vec<Dim>::Constant(-0.3);
  EXPECT_FALSE(box.put_back(x, u, margin, depth));
  EXPECT_EQ(x, this->at(0.05, 0.03));
  EXPECT_EQ(u, Vec<Dim>::Constant(-0.3));
  // Just beyond the bottom: mirrored about the surface `margin` above it, w into the wall dropped.
  x = this->at(0.05, -1e-5);
  u = this->unit(z, -0.4) + this->unit(0, 0.2);
  EXPECT_TRUE(box.put_back(x, u, margin, depth));
  EXPECT_EQ(x[z], 2 * margin + 1e-5);
  EXPECT_EQ(x[0], 0.05);
  EXPECT_EQ(u, this->unit(0, 0.2));
  // Far beyond the high x wall: kept `depth` from it; the velocity out of the tank dropped.
  x = this->at(0.103, 0.03);
  u = this->unit(0, 1.5);
  EXPECT_TRUE(box.put_back(x, u, margin, depth));
  EXPECT_EQ(x[0], 0.10 - depth);
  EXPECT_EQ(u, Vec<Dim>::Zero());
  // A velocity already away from the wall is kept.
  x = this->at(0.05, 0.06 - 1e-5);
  u = this->unit(z, -0.1);
  EXPECT_TRUE(box.put_back(x, u, margin, depth));
  EXPECT_EQ(u, this->unit(z, -0.1));
  // Periodic in x: back into [0, L) by whole periods, nothing to book.
  const BoxTank<Dim> periodic(this->size, 1u);
  x = this->at(-0.01, 0.03);
  u = this->unit(0, -1.0);
  EXPECT_FALSE(periodic.put_back(x, u, margin, depth));
  EXPECT_NEAR(x[0], 0.09, 1e-15);
  EXPECT_EQ(u, this->unit(0, -1.0));
  x = this->at(0.25, 0.03);
  EXPECT_FALSE(periodic.put_back(x, u, margin, depth));
  EXPECT_NEAR(x[0], 0.05, 1e-15);
  x = this->at(-1e-300, 0.03); // -tiny + L rounds to L: it goes to 0
  EXPECT_FALSE(periodic.put_back(x, u, margin, depth));
  EXPECT_EQ(x[0], 0.0);
}

TYPED_TEST(GeometryTest, TheFactoryMakesTheCasesBox) {
  constexpr int Dim = TestFixture::Dim;
  Config cfg = test::make_config<Dim>();
  cfg.tank.length = 0.2;
  cfg.tank.width = 0.05;
  cfg.tank.height = 0.08;
  cfg.periodic = 1u;
  const auto g = make_tank_geometry<Dim>(cfg);
  EXPECT_TRUE(g->is_box());
  EXPECT_EQ(g->bounding_box().hi, tank_box<Dim>(cfg));
  EXPECT_EQ(g->periodic(), 1u);
  EXPECT_NEAR(g->volume(), 0.2 * (Dim == 3 ? 0.05 : 1.0) * 0.08, 1e-17);
}

// Every particle of the initial fill lies inside the tank, at least half a spacing from the walls.
TYPED_TEST(GeometryTest, TheFillIsInsideTheTank) {
  constexpr int Dim = TestFixture::Dim;
  Config cfg = test::make_config<Dim>(10, 0.03);
  cfg.tank.length = 0.10;
  cfg.tank.width = 0.04;
  cfg.tank.height = 0.06;
  const auto g = make_tank_geometry<Dim>(cfg);
  const Particles<Dim> P = initial_state<Dim>(cfg, *g, 0.0);
  ASSERT_GT(P.n_owned, 0u);
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    EXPECT_TRUE(g->inside(P.r[i]));
    EXPECT_LE(g->signed_distance(P.r[i]), -0.5 * cfg.dr() * (1 - 1e-9));
  }
}

// A shape that is not a box (a stand-in for issue 55's tanks): the mirror walls, which need a box,
// refuse it; the counted fill (sloshsph info) is that of the built state, point by point, with
// the dummy walls' range.
template <int Dim> class Ball final : public TankGeometry<Dim> {
 public:
  bool inside(const Vec<Dim>& x) const override { return signed_distance(x) < 0; }
  double signed_distance(const Vec<Dim>& x) const override { return (x - centre()).norm() - 0.05; }
  Vec<Dim> normal(const Vec<Dim>& x) const override { return (x - centre()).normalized(); }
  double volume() const override { return 0; }
  double volume_below(double, double) const override { return 0; }
  BoundingBox<Dim> bounding_box() const override { return {Vec<Dim>::Zero(), Vec<Dim>::Constant(0.1)}; }
  unsigned periodic() const override { return 0; }
  bool is_box() const override { return false; }
  bool put_back(Vec<Dim>&, Vec<Dim>&, double, double) const override { return false; }

 private:
  static Vec<Dim> centre() { return Vec<Dim>::Constant(0.05); }
};

TYPED_TEST(GeometryTest, MirrorWallsNeedABoxAndTheFillOfAnyShapeIsCountedPointByPoint) {
  constexpr int Dim = TestFixture::Dim;
  Config cfg = test::make_config<Dim>();
  const Ball<Dim> ball;
  EXPECT_THROW(make_wall_model<Dim>(cfg, ball), std::invalid_argument);
  cfg.wall_model = WallModelKind::Dummy;
  const FillCount c = count_fill<Dim>(cfg, ball, cfg.l());
  EXPECT_TRUE(c.exact);
  Particles<Dim> P = initial_state<Dim>(cfg, ball, 0.0);
  EXPECT_EQ(c.fluid, double(P.n_owned)); // the lattice points of the ball, below the fill height
  make_wall_model<Dim>(cfg, ball)->make_ghosts(P, cfg.l());
  EXPECT_EQ(c.ghosts, double(P.n_ghost()));
  EXPECT_GT(c.ghosts, 0.0);
}

} // namespace
} // namespace sloshsph
