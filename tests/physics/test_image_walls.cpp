// Moving mirror images (walls.model = "image", src/boundary/image_walls.hpp): in a box they are
// the mirror ghosts, bit for bit; at a curved wall each image is its source reflected across the
// tangent plane at its nearest wall point, with the volume factor of that reflection; they follow
// their sources as make_ghosts would place them; and the cases they cannot serve are refused.
#include "boundary/image_walls.hpp"
#include "boundary/geometry.hpp"
#include "boundary/mesh_tank.hpp"
#include "io/case_file.hpp"
#include "particles/initial_state.hpp"
#include "support/checks.hpp"
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sloshsph;

namespace {

// The state a wall model reads from its sources, made distinguishable per particle.
template <int Dim> void give_state(Particles<Dim>& P, const Config& cfg) {
  for (std::size_t i = 0; i < P.wall_begin(); ++i) {
    const double s = 1e-3 * static_cast<double>(i % 17);
    for (int a = 0; a < Dim; ++a) {
      P.u[i][a] = 0.1 * (a + 1) - s;
      P.grad_rho[i][a] = 3.0 * s - a;
      P.du[i][a] = s * (a - 0.5);
      P.normal[i][a] = a == 0 ? 1.0 : 0.0;
    }
    P.rho[i] = cfg.fluid.rho0 * (1 + s);
    P.p[i] = cfg.scheme.c0 * cfg.scheme.c0 * (P.rho[i] - cfg.fluid.rho0);
    P.V[i] = P.m[i] / P.rho[i];
    P.normD[i] = s;
    P.lambda[i] = 1 - s;
    P.free_surface[i] = i % 5 == 0;
  }
}

template <int Dim> void expect_same_as_mirror(const std::string& file) {
  const Config cfg = test_support::test_case(file, {"walls.model=\"image\""});
  Config mirror_cfg = cfg;
  mirror_cfg.wall_model = WallModelKind::Mirror;
  Particles<Dim> A = initial_state<Dim>(cfg, 0.0), B = A;
  give_state(A, cfg);
  give_state(B, cfg);
  const auto images = make_wall_model<Dim>(cfg), mirrors = make_wall_model<Dim>(mirror_cfg);
  const double reach = 1.2 * cfg.l();
  images->make_ghosts(A, reach);
  mirrors->make_ghosts(B, reach);
  EXPECT_EQ(images->count_images(A, reach), mirrors->count_images(B, reach));
  ASSERT_EQ(A.size(), B.size());
  ASSERT_GT(A.n_wall(), 0u);
  Vec<Dim> g = Vec<Dim>::Zero();
  g[z_axis<Dim>] = -9.81;
  g[0] = 2.5; // a lateral part too: the hydrostatic correction along x
  const BodyForce<Dim> f(g);
  for (auto* W : {images.get(), mirrors.get()}) {
    Particles<Dim>& P = W == images.get() ? A : B;
    W->update_state(P, f);
    W->update_gradients(P, f);
    W->update_surface(P);
    W->update_shifting(P);
  }
  for (std::size_t k = A.wall_begin(); k < A.size(); ++k) {
    ASSERT_EQ(A.source[k], B.source[k]);
    ASSERT_EQ(A.order[k], B.order[k]);
    // Bit for bit where the mirror ghosts' own arithmetic is reproduced; the hydrostatic
    // correction sums over all axes where the mirrors sum over the mirrored ones (the others add
    // exact zeros), the reflected vectors are exact sign flips.
    EXPECT_EQ(A.r[k], B.r[k]) << k;
    EXPECT_EQ(A.u[k], B.u[k]) << k;
    EXPECT_EQ(A.u_inviscid[k], B.u_inviscid[k]) << k;
    EXPECT_EQ(A.p[k], B.p[k]) << k;
    EXPECT_EQ(A.rho[k], B.rho[k]) << k;
    EXPECT_EQ(A.V[k], B.V[k]) << k;
    EXPECT_EQ(A.m[k], B.m[k]) << k;
    EXPECT_EQ(A.grad_rho[k], B.grad_rho[k]) << k;
    EXPECT_EQ(A.du[k], B.du[k]) << k;
    EXPECT_EQ(A.normal[k], B.normal[k]) << k;
    EXPECT_EQ(A.free_surface[k], B.free_surface[k]) << k;
  }
}

} // namespace

TEST(ImageWalls, InABoxTheyAreTheMirrorGhosts2D) { expect_same_as_mirror<2>("cases/test/hydrostatic_2d.toml"); }
TEST(ImageWalls, InABoxTheyAreTheMirrorGhosts3D) { expect_same_as_mirror<3>("cases/test/hydrostatic_3d.toml"); }

// The disc of radius R = 0.03 m: a particle d inside the wall has one image, d outside on the
// same radius, whose linear part is the reflection across the tangent (orthogonal, det -1), whose
// volume factor is the arc-length ratio (R + d) / (R - d) (central differences, h = dr / 4), and
// whose velocity, gradient and shifting velocity are reflected.
TEST(ImageWalls, AtACurvedWallTheImageIsAcrossTheTangent2D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_2d.toml", {"walls.model=\"image\""});
  const double R = 0.03, d = 0.004, angle = -1.1; // below the centre, to the right
  const Vec<2> e(std::cos(angle), std::sin(angle)), c(R, R);
  Particles<2> P = initial_state<2>(cfg, 0.0);
  P.resize(1);
  P.n_owned = 1;
  P.r[0] = c + (R - d) * e;
  give_state(P, cfg);
  const auto W = make_wall_model<2>(cfg);
  W->make_ghosts(P, cfg.l());
  ASSERT_EQ(P.n_wall(), 1u);
  EXPECT_LT((P.r[1] - (c + (R + d) * e)).norm(), 1e-15);
  const auto& images = dynamic_cast<const ImageWalls<2>&>(*W);
  const Eigen::Matrix2d M = images.reflection(0);
  EXPECT_LT((M * M.transpose() - Eigen::Matrix2d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(M.determinant(), -1.0, 1e-14);
  EXPECT_NEAR(images.volume_factor(0), (R + d) / (R - d), 1e-3);
  W->update_state(P, BodyForce<2>(Vec<2>(0.0, -9.81)));
  W->update_shifting(P);
  EXPECT_NEAR(P.V[1], images.volume_factor(0) * P.V[0], 1e-18);
  // The normal component reversed, the tangential one kept (free-slip inviscid velocity).
  EXPECT_NEAR(P.u_inviscid[1].dot(e), -P.u[0].dot(e), 1e-15);
  const Vec<2> t(-e[1], e[0]);
  EXPECT_NEAR(P.u_inviscid[1].dot(t), P.u[0].dot(t), 1e-15);
  EXPECT_NEAR(P.du[1].dot(e), -P.du[0].dot(e), 1e-15);
  // no-slip (the case's walls): the viscous terms see the reversed velocity.
  EXPECT_EQ(P.u[1], Vec<2>(-P.u[0]));
  // The hydrostatic correction p_s + rho0 g . (r_g - r_s).
  EXPECT_NEAR(P.p[1], P.p[0] + cfg.fluid.rho0 * -9.81 * (P.r[1][1] - P.r[0][1]), 1e-9);
}

// The images' condition on du (ImageWalls::constrain_shifting): within l of the disc's curved
// wall the normal component is removed and the tangential one kept; beyond l, and at a box's
// plane walls, du is left as it is.
TEST(ImageWalls, AtACurvedWallDuLosesItsNormalPart2D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_2d.toml", {"walls.model=\"image\""});
  const double R = 0.03, angle = -1.1, l = cfg.l();
  const Vec<2> e(std::cos(angle), std::sin(angle)), c(R, R), t(-e[1], e[0]);
  Particles<2> P = initial_state<2>(cfg, 0.0);
  P.resize(2);
  P.n_owned = 2;
  P.r[0] = c + (R - 0.5 * l) * e; // within l
  P.r[1] = c + (R - 1.1 * l) * e; // beyond l, within the reach of make_ghosts
  give_state(P, cfg);
  const Vec<2> du = 0.01 * e + 0.02 * t;
  P.du[0] = P.du[1] = du;
  const auto W = make_wall_model<2>(cfg);
  W->make_ghosts(P, 1.2 * l);
  ASSERT_EQ(P.n_wall(), 2u);
  W->constrain_shifting(P);
  EXPECT_NEAR(P.du[0].dot(e), 0.0, 1e-15);
  EXPECT_NEAR(P.du[0].dot(t), 0.02, 1e-15);
  EXPECT_EQ(P.du[1], du);
  // A box: the mirror ghosts' rule, nothing removed.
  const Config box = test_support::test_case("cases/test/hydrostatic_2d.toml", {"walls.model=\"image\""});
  Particles<2> Q = initial_state<2>(box, 0.0);
  for (std::size_t i = 0; i < Q.n_owned; ++i) Q.du[i] = du;
  const auto B = make_wall_model<2>(box);
  B->make_ghosts(Q, box.l());
  ASSERT_GT(Q.n_wall(), 0u);
  B->constrain_shifting(Q);
  for (std::size_t i = 0; i < Q.n_owned; ++i) EXPECT_EQ(Q.du[i], du) << i;
}

// Near the rim of the capped cylinder (the curved wall and an end wall): three images, as a box's
// edge has, the double one across both tangent planes.
TEST(ImageWalls, AtTheRimOfACylinderThreeImages3D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_3d.toml", {"walls.model=\"image\""});
  const double R = 0.03, d = 0.003, y = 0.002;
  Particles<3> P = initial_state<3>(cfg, 0.0);
  P.resize(1);
  P.n_owned = 1;
  P.r[0] = Vec<3>(R, y, d); // above the lowest line
  give_state(P, cfg);
  const auto W = make_wall_model<3>(cfg);
  W->make_ghosts(P, cfg.l());
  ASSERT_EQ(P.n_wall(), 3u);
  EXPECT_LT((P.r[1] - Vec<3>(R, y, -d)).norm(), 1e-15);  // across the curved wall
  EXPECT_LT((P.r[2] - Vec<3>(R, -y, d)).norm(), 1e-15);  // across the end wall y = 0
  EXPECT_LT((P.r[3] - Vec<3>(R, -y, -d)).norm(), 1e-15); // across both
}

// Sources moved by less than the skin: move_ghosts puts every image where make_ghosts would, bit
// for bit, and with the same volume factor (a curved mesh wall: the vertical cylinder of 96 sides).
TEST(ImageWalls, TheyFollowTheirSourcesAsMakeGhostsPlacesThem) {
  // Unpacked: the packing of this fill (13 s) changes nothing the test looks at.
  const Config cfg =
      test_support::test_case("cases/validation/rotating_cylinder.toml", {"walls.model=\"image\"", "fill.packing=0"});
  const auto W = make_wall_model<3>(cfg);
  Particles<3> P = initial_state<3>(cfg, 0.0);
  const double reach = 1.2 * cfg.l();
  W->make_ghosts(P, reach);
  ASSERT_GT(P.n_wall(), 0u);
  // Each source moved, unless that changes the faces within reach (then make_ghosts would make
  // other images: the next rebuild's business).
  const auto geometry = make_tank_geometry<3>(cfg);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    NearFaces<3> before, after;
    geometry->faces_near(P.r[i], reach, before);
    const Vec<3> x = P.r[i] + 0.05 * cfg.dr() * Vec<3>(std::sin(1.0 * i), std::cos(2.0 * i), 0.3);
    geometry->faces_near(x, reach, after);
    bool same = before.count == after.count;
    for (int k = 0; same && k < before.count; ++k) same = before.face[k].id == after.face[k].id;
    if (same) {
      P.r[i] = x;
      ++moved;
    }
  }
  EXPECT_GT(moved, P.n_owned * 9 / 10);
  W->move_ghosts(P);
  const auto& images = dynamic_cast<const ImageWalls<3>&>(*W);
  std::vector<double> J(P.n_wall());
  for (std::size_t k = 0; k < P.n_wall(); ++k) J[k] = images.volume_factor(k);
  Particles<3> Q = P;
  W->make_ghosts(Q, reach);
  ASSERT_EQ(Q.size(), P.size());
  std::size_t curved = 0;
  for (std::size_t g = P.wall_begin(); g < P.size(); ++g) {
    EXPECT_EQ(P.r[g], Q.r[g]) << g;
    EXPECT_EQ(J[g - P.wall_begin()], images.volume_factor(g - P.wall_begin())) << g;
    curved += J[g - P.wall_begin()] != 1.0;
  }
  EXPECT_GT(curved, 0u); // the side wall's images have factors, the bottom's do not
}

// The images of the disc move faster than their sources by up to (R + d) / (R - d): the
// neighbour list's reuse allows for it (NeighbourList::valid), and a swayed disc, in which the
// liquid slides along the curved wall, gives the same bits with the list rebuilt at every stage
// and reused over a skin of 0.3 l; across planes the stretch is 1 (the mirror ghosts' rule).
TEST(ImageWalls, SkinBitwiseIndependentInASwayedDisc2D) {
  const Config cfg = test_support::test_case(
      "cases/test/cylinder_2d.toml", {"walls.model=\"image\"", "motion_x.law=\"harmonic\"", "motion_x.amplitude=0.002",
                                      "motion_x.frequency=2.5", "end_time=0.1"});
  const auto reused = test_support::expect_skin_independent<2>(cfg, 400);
  // The stretch of the last build: above 1, below that of the deepest image at the reach.
  const auto& images = dynamic_cast<const ImageWalls<2>&>(reused->walls());
  const double R = 0.03, reach = 1.3 * cfg.l();
  EXPECT_GT(images.image_stretch(), 1.1);
  EXPECT_LT(images.image_stretch(), 1.1 * 1.05 * (R + reach) / (R - reach));
  Config box = test_support::test_case("cases/test/hydrostatic_2d.toml", {"walls.model=\"image\"", "end_time=0.01"});
  Simulation<2> in_box(box);
  in_box.run(nullptr, 2);
  EXPECT_EQ(in_box.walls().image_stretch(), 1.0);
}

// The STL cylinder's smooth patches: its 96 sides are one face, its two caps two more.
TEST(ImageWalls, AFacetedCylinderHasThreeFaces) {
  const Config cfg = test_support::test_case("cases/validation/rotating_cylinder.toml");
  const auto geometry = make_tank_geometry<3>(cfg);
  EXPECT_EQ(dynamic_cast<const MeshTank&>(*geometry).face_count(), 3u);
}

// Baffles and periodic axes are refused with the keys named.
TEST(ImageWalls, BafflesAndPeriodicAxesAreRefused) {
  try {
    (void)test_support::test_case("cases/test/baffle_2d.toml", {"walls.model=\"image\""});
    FAIL() << "baffles with images accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("walls.model"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tank.baffles"), std::string::npos) << e.what();
  }
  try {
    (void)test_support::test_case("cases/validation/taylor_green.toml", {"walls.model=\"image\""});
    FAIL() << "periodic axes with images accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("walls.periodic"), std::string::npos) << e.what();
  }
}
