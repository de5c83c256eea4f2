// The fill's packing against the walls (particles/packing.hpp, fill.packing; issue 55): in a box
// the lattice is already the packing's rest state; in the disc it takes the first layer off the
// curved wall and comes to rest, stays inside, gives the particles the liquid's volume, and its
// result does not depend on the thread count. The hydrostatic check of the packed disc with moving
// images is TankShapes.HydrostaticCylinderImages2D.
#include "boundary/geometry.hpp"
#include "particles/initial_state.hpp"
#include "particles/packing.hpp"
#include "support/checks.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

using namespace sloshsph;

namespace {

// The fill's sites before packing (the lattice points initial_state keeps), in lattice order.
template <int Dim> std::vector<Vec<Dim>> lattice_sites(const Config& cfg) {
  Config unpacked = cfg;
  unpacked.fill.packing = 0;
  return initial_state<Dim>(unpacked, 0.0).r;
}

// Distance of x from the wall of the disc of radius 0.03 m centred at (R, R), inside positive.
double depth_in_disc(const Vec<2>& x) { return 0.03 - (x - Vec<2>(0.03, 0.03)).norm(); }

} // namespace

// The case's default: moving images in a tank that is not a box are packed, a box is not, nor
// are the dummy walls (whose particles stand on the lattice continued outward).
TEST(Packing, OnByDefaultForImagesAtCurvedWallsOnly) {
  const auto iterations = [](const char* file, std::vector<std::string> set) {
    return packing_iterations(test_support::test_case(file, set));
  };
  EXPECT_EQ(iterations("cases/test/cylinder_2d.toml", {"walls.model=\"image\""}), kDefaultPackingIterations);
  EXPECT_EQ(iterations("cases/test/cylinder_2d.toml", {}), 0);
  EXPECT_EQ(iterations("cases/test/hydrostatic_2d.toml", {"walls.model=\"image\""}), 0);
  EXPECT_EQ(iterations("cases/test/cylinder_2d.toml", {"walls.model=\"image\"", "fill.packing=7"}), 7);
}

// In a box with moving images (the mirror ghosts) and the surface's mirror, the lattice is
// symmetric about every particle's neighbourhood: packing moves nothing beyond round-off.
TEST(Packing, TheBoxLatticeIsAlreadyPacked2D) {
  const Config cfg =
      test_support::test_case("cases/test/hydrostatic_2d.toml", {"walls.model=\"image\"", "fill.meniscus=false"});
  const auto geometry = make_tank_geometry<2>(cfg);
  std::vector<Vec<2>> r = lattice_sites<2>(cfg);
  const std::vector<Vec<2>> r0 = r;
  const PackingReport rep = pack_fill<2>(cfg, *geometry, cfg.fill.height, std::pow(cfg.dr(), 2), 20, r);
  EXPECT_EQ(rep.iterations, 20);
  EXPECT_LT(rep.first_step, 1e-12);
  EXPECT_LT(rep.moved, 1e-12);
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_LT((r[i] - r0[i]).norm(), 1e-12 * cfg.dr()) << i;
}

// The disc (l / R = 1/3): the lattice leaves particles 0.15 dr from the wall; packed, none is
// closer than 0.35 dr, every one is inside and below the surface, the steps have settled,
// and the particles share the liquid's volume (the disc's segment below H) equally.
TEST(Packing, TakesTheFirstLayerOffTheCurvedWall2D) {
  const Config cfg = test_support::test_case("cases/test/cylinder_2d.toml", {"walls.model=\"image\""});
  const auto geometry = make_tank_geometry<2>(cfg);
  const double dr = cfg.dr();
  std::vector<Vec<2>> r = lattice_sites<2>(cfg);
  double closest0 = 1;
  for (const Vec<2>& x : r) closest0 = std::min(closest0, depth_in_disc(x) / dr);
  EXPECT_LT(closest0, 0.2);
  const PackingReport rep = pack_fill<2>(cfg, *geometry, cfg.fill.height, dr * dr, packing_iterations(cfg), r);
  EXPECT_EQ(rep.iterations, kDefaultPackingIterations);
  EXPECT_LT(rep.last_step, 2e-3); // settled to a fifth of a percent of a spacing per iteration
  EXPECT_LT(rep.moved, 1.0);
  double closest = 1;
  for (const Vec<2>& x : r) {
    EXPECT_TRUE(geometry->inside(x));
    EXPECT_LT(x[1], cfg.fill.height);
    closest = std::min(closest, depth_in_disc(x) / dr);
  }
  std::printf("closest to the wall: %.3f dr on the lattice, %.3f dr packed; steps %.2e -> %.2e dr\n", closest0, closest,
              rep.first_step, rep.last_step);
  EXPECT_GT(closest, 0.35);
  // initial_state packs the same way and gives each particle the volume's share.
  const Particles<2> P = initial_state<2>(cfg, 0.0);
  ASSERT_EQ(P.n_owned, r.size());
  double volume = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    EXPECT_EQ(P.r[i], r[i]) << i;
    volume += P.m[i] / P.rho[i];
  }
  EXPECT_NEAR(volume, geometry->volume_below(cfg.fill.height, 1.0), 1e-12 * volume);
}

// The packing's sums run over neighbour rows in their order, each particle's step from the
// previous positions alone: the same bits on one thread and two.
TEST(Packing, ThreadsBitwiseIdentical3D) {
  const Config cfg =
      test_support::test_case("cases/test/cylinder_3d.toml", {"walls.model=\"image\"", "fill.packing=30"});
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const Particles<3> one = initial_state<3>(cfg, 0.0);
  omp_set_num_threads(2);
  const Particles<3> two = initial_state<3>(cfg, 0.0);
  omp_set_num_threads(before);
  ASSERT_EQ(one.n_owned, two.n_owned);
  std::size_t moved = 0;
  const std::vector<Vec<3>> r0 = lattice_sites<3>(cfg);
  for (std::size_t i = 0; i < one.n_owned; ++i) {
    EXPECT_EQ(one.r[i], two.r[i]) << i;
    moved += one.r[i] != r0[i];
  }
  EXPECT_GT(moved, one.n_owned / 4);
}
