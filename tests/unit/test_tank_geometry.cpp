// The tanks of the case file other than the box (issue 55): the horizontal cylinder
// (boundary/cylinder_tank.hpp) and the box with baffles (boundary/baffled_tank.hpp). Signed
// distance (sign and magnitude at known points), normals (known ones, and the gradient of the
// signed distance), the inside test, the volume below a height (the circular segment, the plates),
// put_back, the factory, and the initial fill (inside, at least half a spacing from every wall).
#include "boundary/baffled_tank.hpp"
#include "boundary/cylinder_tank.hpp"
#include "boundary/walls.hpp"
#include "particles/initial_state.hpp"
#include "support/sph_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sloshsph {
namespace {

constexpr double pi = std::numbers::pi;

template <int Dim> Vec<Dim> at(double x, double z, double y = 0.05) {
  Vec<Dim> p;
  p[0] = x;
  if constexpr (Dim == 3) p[1] = y;
  p[z_axis<Dim>] = z;
  return p;
}

// The normal is the gradient of the signed distance (central differences), and inside agrees
// with the sign, on a grid over the bounding box and a margin around it, away from the kinks.
template <int Dim> void expect_consistent(const TankGeometry<Dim>& g, double margin) {
  const BoundingBox<Dim> b = g.bounding_box();
  const double h = 1e-7;
  int checked = 0;
  const int n = Dim == 2 ? 41 : 13;
  std::array<int, 3> k{0, 0, 0}, count{1, 1, 1};
  for (int a = 0; a < Dim; ++a) count[a] = n;
  for (k[0] = 0; k[0] < count[0]; ++k[0])
    for (k[1] = 0; k[1] < count[1]; ++k[1])
      for (k[2] = 0; k[2] < count[2]; ++k[2]) {
        Vec<Dim> x;
        for (int a = 0; a < Dim; ++a)
          x[a] = b.lo[a] - margin + (b.hi[a] - b.lo[a] + 2 * margin) * (k[a] + 0.37) / count[a];
        const double d = g.signed_distance(x);
        EXPECT_EQ(g.inside(x), d < 0) << x.transpose();
        Vec<Dim> grad;
        for (int a = 0; a < Dim; ++a) {
          Vec<Dim> e = Vec<Dim>::Zero();
          e[a] = h;
          grad[a] = (g.signed_distance(x + e) - g.signed_distance(x - e)) / (2 * h);
        }
        if (std::abs(grad.norm() - 1) > 1e-5) continue; // a kink (two walls equally near)
        EXPECT_NEAR((g.normal(x) - grad).norm(), 0, 1e-5) << x.transpose();
        ++checked;
      }
  EXPECT_GT(checked, count[0] * count[1] * count[2] * 3 / 4);
}

// The volume below z by counting the points of a fine lattice that are inside.
template <int Dim> double counted_volume_below(const TankGeometry<Dim>& g, double z) {
  const BoundingBox<Dim> b = g.bounding_box();
  std::array<int, 3> k{0, 0, 0}, count{1, 1, 1};
  for (int a = 0; a < Dim; ++a) count[a] = a == z_axis<Dim> ? 1200 : Dim == 2 ? 1000 : (a == 0 ? 200 : 50);
  Vec<Dim> step;
  double cell = 1;
  for (int a = 0; a < Dim; ++a) cell *= step[a] = (b.hi[a] - b.lo[a]) / count[a];
  double v = 0;
  for (k[0] = 0; k[0] < count[0]; ++k[0])
    for (k[1] = 0; k[1] < count[1]; ++k[1])
      for (k[2] = 0; k[2] < count[2]; ++k[2]) {
        Vec<Dim> x;
        for (int a = 0; a < Dim; ++a) x[a] = b.lo[a] + (k[a] + 0.5) * step[a];
        if (x[z_axis<Dim>] < z && g.inside(x)) v += cell;
      }
  return v;
}

// ---- the cylinder: R = 0.03 m, in 3D 0.1 m long ----

template <class T> class CylinderTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
  static constexpr double R = 0.03, W = 0.1;
  const CylinderTank<Dim> tank{R, W};
};
TYPED_TEST_SUITE(CylinderTest, test::Dims);

TYPED_TEST(CylinderTest, SignedDistanceAtKnownPoints) {
  constexpr int Dim = TestFixture::Dim;
  const double R = TestFixture::R;
  const auto& c = this->tank;
  EXPECT_NEAR(c.signed_distance(at<Dim>(R, R)), -R, 1e-15);          // the axis (W/2 from the ends)
  EXPECT_NEAR(c.signed_distance(at<Dim>(R, 0.001)), -0.001, 1e-15);  // above the lowest point
  EXPECT_NEAR(c.signed_distance(at<Dim>(R, -0.002)), 0.002, 1e-15);  // below it
  EXPECT_NEAR(c.signed_distance(at<Dim>(R + 0.04, R)), 0.01, 1e-15); // beside
  EXPECT_EQ(c.signed_distance(at<Dim>(0, R)), 0.0);                  // on the wall
  const double s = R / std::sqrt(2.0);                               // 45 degrees
  EXPECT_NEAR(c.signed_distance(at<Dim>(R + s, R - s)), 0.0, 1e-15);
  EXPECT_NEAR(c.signed_distance(at<Dim>(0, 0)), (std::sqrt(2.0) - 1) * R, 1e-15); // the box's corner
  EXPECT_NEAR(c.signed_distance(at<Dim>(R + 0.6 * R, R + 0.8 * R * 0.5)), std::hypot(0.6, 0.4) * R - R, 1e-15);
  if constexpr (Dim == 3) {
    EXPECT_NEAR(c.signed_distance(at<3>(R, R, 0.001)), -0.001, 1e-15);            // near an end wall
    EXPECT_NEAR(c.signed_distance(at<3>(R, R, -0.003)), 0.003, 1e-15);            // beyond it
    EXPECT_NEAR(c.signed_distance(at<3>(2 * R + 0.003, R, 0.104)), 0.005, 1e-15); // beyond the rim
    EXPECT_NEAR(c.signed_distance(at<3>(R, 0.002, 0.05)), -0.002, 1e-15);         // mid-length
  }
}

TYPED_TEST(CylinderTest, InsideIsStrictlyWithinTheWalls) {
  constexpr int Dim = TestFixture::Dim;
  const double R = TestFixture::R;
  const auto& c = this->tank;
  EXPECT_TRUE(c.inside(at<Dim>(R, R)));
  EXPECT_TRUE(c.inside(at<Dim>(R, 1e-9)));
  EXPECT_FALSE(c.inside(at<Dim>(R, 0)));
  EXPECT_FALSE(c.inside(at<Dim>(0.001, 0.001))); // in the box's corner, outside the cylinder
  if constexpr (Dim == 3) {
    EXPECT_FALSE(c.inside(at<3>(R, R, 0)));
    EXPECT_FALSE(c.inside(at<3>(R, R, 0.1001)));
  }
}

TYPED_TEST(CylinderTest, NormalsPointOutOfTheLiquid) {
  constexpr int Dim = TestFixture::Dim;
  const double R = TestFixture::R;
  const auto& c = this->tank;
  EXPECT_NEAR((c.normal(at<Dim>(R, 0.005)) - at<Dim>(0, -1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((c.normal(at<Dim>(R + 0.01, R + 0.01)) - at<Dim>(1, 1, 0).normalized()).norm(), 0, 1e-15);
  EXPECT_NEAR((c.normal(at<Dim>(R + 0.05, R)) - at<Dim>(1, 0, 0)).norm(), 0, 1e-15); // outside
  if constexpr (Dim == 3) {
    EXPECT_NEAR((c.normal(at<3>(R, R, 0.001)) - at<3>(0, 0, -1)).norm(), 0, 1e-15);
  }
  expect_consistent<Dim>(c, 0.01);
}

// The circular segment A(h) = R^2 acos((R - h) / R) - (R - h) sqrt(h (2R - h)), times W in 3D:
// known values, the factor, the clamping, and a count of a fine lattice.
TYPED_TEST(CylinderTest, VolumeBelowIsTheCircularSegment) {
  constexpr int Dim = TestFixture::Dim;
  const double R = TestFixture::R, W = Dim == 3 ? TestFixture::W : 1.0;
  const auto& c = this->tank;
  EXPECT_NEAR(c.volume(), pi * R * R * W, 1e-17);
  EXPECT_NEAR(c.volume_below(R, 1.0), 0.5 * pi * R * R * W, 1e-17);
  EXPECT_NEAR(c.volume_below(0.5 * R, 1.0), R * R * (pi / 3 - std::sqrt(3.0) / 4) * W, 1e-17); // 120 degrees
  EXPECT_NEAR(c.volume_below(1.5 * R, 1.0), (pi - (pi / 3 - std::sqrt(3.0) / 4)) * R * R * W, 1e-17);
  EXPECT_EQ(c.volume_below(-0.01, 1.0), 0.0);
  EXPECT_NEAR(c.volume_below(1.0, 1.0), c.volume(), 1e-18);
  EXPECT_NEAR(c.volume_below(0.02, 900 * 9.81), 900 * 9.81 * c.volume_below(0.02, 1.0), 1e-12);
  for (const double h : {0.004, 0.02, 0.045}) {
    const double theta = 2 * std::acos((R - h) / R); // the segment's central angle
    EXPECT_NEAR(c.volume_below(h, 1.0), 0.5 * R * R * (theta - std::sin(theta)) * W, 1e-17) << h;
    EXPECT_NEAR(counted_volume_below<Dim>(c, h), c.volume_below(h, 1.0), 5e-3 * c.volume_below(h, 1.0)) << h;
  }
  const BoundingBox<Dim> b = c.bounding_box();
  EXPECT_EQ(b.lo, Vec<Dim>::Zero());
  EXPECT_EQ(b.hi, at<Dim>(2 * R, 2 * R, W));
}

TYPED_TEST(CylinderTest, PutBackReflectsInsideTheCurvedWall) {
  constexpr int Dim = TestFixture::Dim;
  const double R = TestFixture::R, margin = 1e-4, depth = 1e-3;
  const auto& c = this->tank;
  const double s = 1 / std::sqrt(2.0);
  Vec<Dim> x = at<Dim>(R + (R + 2e-4) * s, R - (R + 2e-4) * s), u = at<Dim>(1, -1, 0.5); // 0.2 mm out
  EXPECT_TRUE(c.put_back(x, u, margin, depth));
  EXPECT_NEAR(c.signed_distance(x), -std::min(2 * margin + 2e-4, depth), 1e-15);
  EXPECT_NEAR(u.dot(c.normal(x)), 0, 1e-15); // the velocity into the wall is gone
  if constexpr (Dim == 3) {
    EXPECT_EQ(u[1], 0.5);
  }
  Vec<Dim> y = at<Dim>(R, R), v = at<Dim>(1, 1, 1);
  EXPECT_FALSE(c.put_back(y, v, margin, depth));
  EXPECT_EQ(y, at<Dim>(R, R));
}

// ---- the box with baffles: 0.10 x (0.10 x) 0.06 m, one plate 4 mm thick at x = 0.05 ----

template <class T> class BaffleTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
  static constexpr int z = z_axis<Dim>;
  static Vec<Dim> size() { return at<Dim>(0.10, 0.06, 0.10); }
  // The plate with an opening z in [z_lo, z_hi] (and y in [0.03, 0.07] in 3D).
  static BaffledTank<Dim> tank(double z_lo, double z_hi) {
    Plate<Dim> p;
    p.x0 = 0.048;
    p.x1 = 0.052;
    p.open = true;
    p.lo[z] = z_lo;
    p.hi[z] = z_hi;
    if constexpr (Dim == 3) {
      p.lo[1] = 0.03;
      p.hi[1] = 0.07;
    }
    return BaffledTank<Dim>(size(), {p});
  }
};
TYPED_TEST_SUITE(BaffleTest, test::Dims);

TYPED_TEST(BaffleTest, InsideLeavesOutThePlate) {
  constexpr int Dim = TestFixture::Dim;
  const auto t = TestFixture::tank(0.0, 0.01);
  EXPECT_TRUE(t.inside(at<Dim>(0.05, 0.005)));  // in the opening
  EXPECT_FALSE(t.inside(at<Dim>(0.05, 0.02)));  // in the plate
  EXPECT_FALSE(t.inside(at<Dim>(0.048, 0.02))); // on its face
  EXPECT_TRUE(t.inside(at<Dim>(0.047, 0.02)));
  EXPECT_FALSE(t.inside(at<Dim>(0.05, 0.01))); // on the opening's edge
  EXPECT_FALSE(t.inside(at<Dim>(0.02, 0.0)));  // on the bottom
  if constexpr (Dim == 3) {                    // beside the opening
    EXPECT_FALSE(t.inside(at<3>(0.05, 0.005, 0.025)));
  }
}

TYPED_TEST(BaffleTest, SignedDistanceAtKnownPoints) {
  constexpr int Dim = TestFixture::Dim;
  const auto t = TestFixture::tank(0.0, 0.01);
  // In the liquid: the nearer of the box's walls and the plate.
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.045, 0.03)), -0.003, 1e-15); // the plate's face
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.058, 0.03)), -0.006, 1e-15); // the other face
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.05, 0.004)), -0.004, 1e-15); // the opening: the bottom
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.05, 0.007)), -0.003, 1e-15); // the opening: the plate above
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.046, 0.007)), -std::hypot(0.002, 0.003), 1e-15); // its edge
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.01, 0.03)), -0.01, 1e-15);                       // the box
  // In the plate: the distance to the liquid.
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.05, 0.03)), 0.002, 1e-15);
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.0505, 0.011)), 0.001, 1e-15); // just above the opening
  // Outside the box: below the opening, its floor; above, the compartments' corners.
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.05, -0.003)), 0.003, 1e-15);
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.05, 0.064)), std::hypot(0.002, 0.004), 1e-15);
  EXPECT_NEAR(t.signed_distance(at<Dim>(0.103, 0.03)), 0.003, 1e-15);
  // A plate standing on the bottom (opening from 2 cm up): beneath it, the corners too.
  const auto standing = TestFixture::tank(0.02, 0.06);
  EXPECT_NEAR(standing.signed_distance(at<Dim>(0.051, -0.003)), std::hypot(0.001, 0.003), 1e-15);
  EXPECT_NEAR(standing.signed_distance(at<Dim>(0.05, 0.01)), 0.002, 1e-15);
  EXPECT_NEAR(standing.signed_distance(at<Dim>(0.05, 0.019)), 0.001, 1e-15);
  if constexpr (Dim == 3) {
    EXPECT_NEAR(t.signed_distance(at<3>(0.05, 0.005, 0.032)), -0.002, 1e-15); // the opening's side
    EXPECT_NEAR(t.signed_distance(at<3>(0.05, 0.005, 0.025)), 0.002, 1e-15);  // the plate beside it
  }
}

TYPED_TEST(BaffleTest, NormalsPointOutOfTheLiquid) {
  constexpr int Dim = TestFixture::Dim;
  const auto t = TestFixture::tank(0.0, 0.01);
  EXPECT_EQ(t.normal(at<Dim>(0.045, 0.03)), at<Dim>(1, 0, 0)); // towards the plate
  EXPECT_EQ(t.normal(at<Dim>(0.058, 0.03)), at<Dim>(-1, 0, 0));
  EXPECT_EQ(t.normal(at<Dim>(0.05, 0.007)), at<Dim>(0, 1, 0));  // the opening's ceiling
  EXPECT_EQ(t.normal(at<Dim>(0.0495, 0.03)), at<Dim>(1, 0, 0)); // in the plate: away from the face
  EXPECT_EQ(t.normal(at<Dim>(0.048, 0.03)), at<Dim>(1, 0, 0));  // on the face
  expect_consistent<Dim>(t, 0.005);
  expect_consistent<Dim>(TestFixture::tank(0.02, 0.06), 0.005);
}

TYPED_TEST(BaffleTest, VolumeBelowTakesOutThePlate) {
  constexpr int Dim = TestFixture::Dim;
  const double W = Dim == 3 ? 0.1 : 1.0, open_w = Dim == 3 ? 0.04 : 1.0;
  const auto t = TestFixture::tank(0.0, 0.01);
  EXPECT_NEAR(t.volume(), 0.1 * W * 0.06 - 0.004 * (W * 0.06 - open_w * 0.01), 1e-17);
  EXPECT_NEAR(t.volume_below(0.005, 1.0), 0.1 * W * 0.005 - 0.004 * (W - open_w) * 0.005, 1e-17);
  EXPECT_NEAR(t.volume_below(0.03, 2.0), 2 * (0.1 * W * 0.03 - 0.004 * (W * 0.03 - open_w * 0.01)), 1e-17);
  for (const double h : {0.005, 0.03})
    EXPECT_NEAR(counted_volume_below<Dim>(t, h), t.volume_below(h, 1.0), 3e-3 * t.volume_below(h, 1.0)) << h;
}

// ---- the cylinder with a baffle: R = 0.03 m (3D: 0.1 m long), a plate 4 mm thick at x = 0.035,
// open for z in [0, 0.01] (and y in [0.03, 0.07] in 3D) ----

template <class T> class CylinderBaffleTest : public ::testing::Test {
 protected:
  static constexpr int Dim = T::value;
  static constexpr int z = z_axis<Dim>;
  static constexpr double R = 0.03, W = 0.1;
  static BaffledTank<Dim> tank() {
    Plate<Dim> p;
    p.x0 = 0.033;
    p.x1 = 0.037;
    p.open = true;
    p.lo[z] = 0.0;
    p.hi[z] = 0.01;
    if constexpr (Dim == 3) {
      p.lo[1] = 0.03;
      p.hi[1] = 0.07;
    }
    return BaffledTank<Dim>(std::make_unique<CylinderTank<Dim>>(R, W), {p});
  }
};
TYPED_TEST_SUITE(CylinderBaffleTest, test::Dims);

// Inside: the disc (the capped cylinder) less the plate; the distances inside exact (the nearer
// of the curved wall and the plate), outside the larger of the two depths.
TYPED_TEST(CylinderBaffleTest, TheDiscLessThePlate) {
  constexpr int Dim = TestFixture::Dim;
  const auto t = TestFixture::tank();
  const double R = TestFixture::R;
  const double y = 0.05; // the middle of the 3D cylinder (at() ignores it in 2D)
  auto P = [&](double x, double zz) { return at<Dim>(x, zz, y); };
  EXPECT_TRUE(t.inside(P(0.035, 0.005)));                          // in the opening
  EXPECT_FALSE(t.inside(P(0.035, 0.03)));                          // in the plate
  EXPECT_TRUE(t.inside(P(0.02, 0.03)));                            // in the liquid
  EXPECT_FALSE(t.inside(P(0.002, 0.002)));                         // outside the disc
  EXPECT_NEAR(t.signed_distance(P(0.03, 0.03)), -0.003, 1e-15);    // the plate's face is nearer than the wall
  EXPECT_NEAR(t.signed_distance(P(0.015, 0.03)), -0.015, 1e-15);   // the curved wall
  EXPECT_NEAR(t.signed_distance(P(0.035, 0.03)), 0.002, 1e-15);    // in the plate: to its faces
  EXPECT_NEAR(t.signed_distance(P(0.035, 0.0105)), 0.0005, 1e-15); // just above the opening
  EXPECT_NEAR(t.signed_distance(P(0.03, -0.002)), 0.002, 1e-15);   // below the bottom line
  EXPECT_NEAR(t.signed_distance(P(0.035, 2 * R + 0.003)), std::hypot(0.005, R + 0.003) - R,
              1e-15); // above the plate's top, beyond the wall
  EXPECT_EQ(t.normal(P(0.03, 0.03)), (at<Dim>(1, 0, 0)));
  EXPECT_EQ(t.normal(P(0.0345, 0.03)), (at<Dim>(1, 0, 0))); // in the plate: away from the nearer face
  expect_consistent<Dim>(t, 0.005);
}

// The volume below z: the disc's segment less the plate's section of it (quadrature), against a
// count of a fine lattice and, with no plate, the segment itself.
TYPED_TEST(CylinderBaffleTest, VolumeBelowTakesOutThePlatesSection) {
  constexpr int Dim = TestFixture::Dim;
  const auto t = TestFixture::tank();
  const CylinderTank<Dim> plain(TestFixture::R, TestFixture::W);
  for (const double h : {0.005, 0.02, 0.045}) {
    if (h > 0.01) {
      EXPECT_LT(t.volume_below(h, 1.0), plain.volume_below(h, 1.0)) << h;
    }
    EXPECT_NEAR(counted_volume_below<Dim>(t, h), t.volume_below(h, 1.0), 3e-3 * t.volume_below(h, 1.0)) << h;
  }
  EXPECT_NEAR(t.volume_below(0.03, 2.0), 2 * t.volume_below(0.03, 1.0), 1e-18);
  // Below the opening's top the plate takes out only its parts beside the opening (3D) or none.
  const double below = plain.volume_below(0.005, 1.0) - t.volume_below(0.005, 1.0);
  if constexpr (Dim == 2) {
    EXPECT_NEAR(below, 0.0, 1e-18);
  } else {
    EXPECT_GT(below, 0.0);
  }
}

// ---- the factory and the fill ----

TYPED_TEST(BaffleTest, TheFactoryBuildsTheCasesShapes) {
  constexpr int Dim = TestFixture::Dim;
  Config cfg = test::make_config<Dim>(12, 0.03);
  cfg.tank.length = 0.06;
  cfg.tank.width = 0.04;
  cfg.tank.height = 0.06;
  cfg.tank.shape = TankShape::Cylinder;
  const auto c = make_tank_geometry<Dim>(cfg);
  ASSERT_NE(dynamic_cast<const CylinderTank<Dim>*>(c.get()), nullptr);
  EXPECT_FALSE(c->is_box());
  EXPECT_EQ(dynamic_cast<const CylinderTank<Dim>&>(*c).radius(), 0.03);
  EXPECT_THROW(make_wall_model<Dim>(cfg, *c), std::invalid_argument); // mirror ghosts need a box
  cfg.tank.shape = TankShape::Box;
  cfg.tank.length = 0.10;
  cfg.tank.baffles = {{0.05, 0.004, {0.0, 0.01}, {}}};
  const auto b = make_tank_geometry<Dim>(cfg);
  const auto* baffled = dynamic_cast<const BaffledTank<Dim>*>(b.get());
  ASSERT_NE(baffled, nullptr);
  ASSERT_EQ(baffled->plates().size(), 1u);
  EXPECT_DOUBLE_EQ(baffled->plates()[0].x0, 0.048);
  EXPECT_DOUBLE_EQ(baffled->plates()[0].x1, 0.052);
  if constexpr (Dim == 3) { // no hole_y: the whole width
    EXPECT_EQ(baffled->plates()[0].hi[1], 0.04);
  }
  cfg.tank.baffles.clear();
  EXPECT_TRUE(make_tank_geometry<Dim>(cfg)->is_box());
  // Baffles in the cylinder.
  cfg.tank.shape = TankShape::Cylinder;
  cfg.tank.length = 0.06;
  cfg.tank.baffles = {{0.03, 0.004, {0.0, 0.01}, {}}};
  const auto cb = make_tank_geometry<Dim>(cfg);
  const auto* in_cylinder = dynamic_cast<const BaffledTank<Dim>*>(cb.get());
  ASSERT_NE(in_cylinder, nullptr);
  ASSERT_NE(in_cylinder->cylinder(), nullptr);
  EXPECT_EQ(in_cylinder->cylinder()->radius(), 0.03);
  EXPECT_EQ(in_cylinder->bounding_box().hi, cb->bounding_box().hi);
  EXPECT_FALSE(cb->inside(at<Dim>(0.002, 0.002, 0.02))); // outside the disc, where the box is inside
}

// The fill of a cylinder and of a baffled box: inside, at least half a spacing from every wall
// (the plate's faces and the curved wall cut the lattice anywhere), hydrostatic from the flat
// surface, and as much liquid as the volume below the fill height, to the lattice's resolution.
TYPED_TEST(BaffleTest, TheFillKeepsHalfASpacingFromEveryWall) {
  constexpr int Dim = TestFixture::Dim;
  for (const bool cylinder : {true, false}) {
    Config cfg = test::make_config<Dim>(12, 0.036);
    cfg.tank.width = 0.04;
    cfg.tank.height = 0.06;
    cfg.wall_model = WallModelKind::Dummy;
    cfg.fill.meniscus = false;
    if (cylinder) {
      cfg.tank.length = 0.06;
      cfg.tank.shape = TankShape::Cylinder;
    } else {
      cfg.tank.length = 0.10;
      cfg.tank.baffles = {{0.05, 0.0043, {0.0, 0.012}, {}}}; // faces off the lattice
    }
    const auto g = make_tank_geometry<Dim>(cfg);
    const Particles<Dim> P = initial_state<Dim>(cfg, *g, 0.0);
    const Lattice<Dim> lat = fill_lattice<Dim>(cfg, *g);
    ASSERT_GT(P.n_owned, 0u);
    int in_opening = 0;
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      EXPECT_TRUE(g->inside(P.r[i]));
      EXPECT_LE(g->signed_distance(P.r[i]), -0.5 * lat.spacing.minCoeff() * (1 - 1e-9)) << P.r[i].transpose();
      EXPECT_NEAR(P.p[i], cfg.fluid.rho0 * cfg.scheme.gravity * (cfg.fill.height - P.r[i][z_axis<Dim>]), 1e-9);
      if (!cylinder && std::abs(P.r[i][0] - 0.05) < 0.002) ++in_opening;
    }
    if (!cylinder) {
      EXPECT_GT(in_opening, 0);
    }
    const double V = g->volume_below(cfg.fill.height, 1.0), filled = double(P.n_owned) * lat.cell_volume;
    std::printf("%s, %dD: %zu particles, %.4g of the volume below H\n", cylinder ? "cylinder" : "baffle", Dim,
                P.n_owned, filled / V);
    EXPECT_NEAR(filled / V, 1.0, 0.15); // the band of half a spacing left empty
  }
}

// Closed plates have faces for the moving images (BaffledTank::faces_near): along x the nearer wall
// of the point's compartment, laterally the box's, each labelled with the side it stands for; a
// plate with an opening has none (its rim is a convex edge).
TYPED_TEST(BaffleTest, ClosedPlatesHaveFacesForImages) {
  constexpr int Dim = TestFixture::Dim;
  constexpr int z = TestFixture::z;
  Plate<Dim> p;
  p.x0 = 0.048;
  p.x1 = 0.052;
  const BaffledTank<Dim> t(TestFixture::size(), {p});
  NearFaces<Dim> nf;
  ASSERT_TRUE(t.faces_near(at<Dim>(0.04, 0.03, 0.05), 0.01, nf)); // before the plate, mid-depth
  ASSERT_EQ(nf.count, 1);
  EXPECT_EQ(nf.face[0].id, 2 * Dim);
  EXPECT_EQ(nf.face[0].point, at<Dim>(0.048, 0.03, 0.05));
  EXPECT_EQ(nf.face[0].normal, at<Dim>(1, 0, 0));
  ASSERT_TRUE(t.faces_near(at<Dim>(0.055, 0.005, 0.05), 0.01, nf)); // beyond it, near the floor
  ASSERT_EQ(nf.count, 2);
  EXPECT_EQ(nf.face[0].id, 2 * Dim + 1);
  EXPECT_EQ(nf.face[0].normal, at<Dim>(-1, 0, 0));
  EXPECT_EQ(nf.face[0].point[0], 0.052);
  EXPECT_EQ(nf.face[1].id, 2 * z);                                 // the floor, as BoxTank's
  ASSERT_TRUE(t.faces_near(at<Dim>(0.005, 0.03, 0.05), 0.01, nf)); // at the box's end wall
  ASSERT_EQ(nf.count, 1);
  EXPECT_EQ(nf.face[0].id, 0);
  EXPECT_EQ(t.plate_side(0), 0);
  EXPECT_EQ(t.plate_side(2 * Dim), -1); // plate 0's low face: its low side
  EXPECT_EQ(t.plate_side(2 * Dim + 1), 1);
  EXPECT_TRUE(t.closed());
  EXPECT_FALSE(TestFixture::tank(0.0, 0.01).faces_near(at<Dim>(0.04, 0.03, 0.05), 0.01, nf));
  EXPECT_FALSE(TestFixture::tank(0.0, 0.01).closed());
}

} // namespace
} // namespace sloshsph
