// Dummy wall particles (walls.model = "dummy", boundary/dummy_walls.hpp; Adami, Hu & Adams 2012):
// the wall layer on the box, the hydrostatic tank at rest (the checks of test_hydrostatic.cpp:
// bottom pressure within 1% of rho0 g H, kinetic energy below 1e-5 rho0 g H^2 L and not growing,
// volume error below 0.1%), bitwise independence of the thread count and the skin, and the slab
// on the lid (what the walls hold by suction).
#include "boundary/dummy_walls.hpp"
#include "support/checks.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

using namespace sloshsph;

namespace {

const std::string kDummy = "walls.model=\"dummy\"";

template <int Dim> void check_still_liquid(const Config& cfg) {
  ASSERT_EQ(cfg.wall_model, WallModelKind::Dummy);
  test_support::expect_still_liquid<Dim>(cfg, 0.0);
}

using test_support::expect_bitwise_equal;
using test_support::run_with;

} // namespace

// The 2D box L x D = 0.10 x 0.06 m at dr = 0.0025 m (N = 12), l = 4 dr: 40 x 24 lattice cells;
// 4 layers (at 0.5, 1.5, 2.5, 3.5 dr) under the bottom, over the lid and beside each side wall,
// and at each corner the 13 points (i + 1/2, j + 1/2) dr, i, j in 0..3, closer than 4 dr to it.
TEST(DummyWalls, Layer2D) {
  const Config cfg = test_support::test_case("cases/test/hydrostatic_2d.toml", {kDummy});
  const DummyWalls<2> walls(cfg, *make_tank_geometry<2>(cfg));
  const auto& x = walls.positions();
  EXPECT_EQ(x.size(), 40u * 4 * 2 + 24u * 4 * 2 + 4 * 13);
  const double dr = cfg.dr();
  EXPECT_DOUBLE_EQ(walls.cell_volume(), dr * dr);
  double z_min = 0, x_min = 0;
  for (const auto& p : x) {
    z_min = std::min(z_min, p[1]);
    x_min = std::min(x_min, p[0]);
    const bool outside = p[0] < 0 || p[0] > cfg.tank.length || p[1] < 0 || p[1] > cfg.tank.height;
    EXPECT_TRUE(outside) << p.transpose();
  }
  EXPECT_NEAR(z_min, -3.5 * dr, 1e-12);
  EXPECT_NEAR(x_min, -3.5 * dr, 1e-12);
}

// The wall range holds only dummy particles within reach of the fluid: at rest, with the liquid
// in the lower half, the lid's layers are out of reach.
TEST(DummyWalls, WallRangeWithinReach2D) {
  const Config cfg = test_support::test_case("cases/test/hydrostatic_2d.toml", {kDummy, "end_time=0.001"});
  Simulation<2> sim(cfg);
  sim.run(nullptr, 1);
  const auto& P = sim.particles();
  ASSERT_GT(P.n_wall(), 0u);
  const double reach = cfg.l() * (1 + cfg.scheme.neighbour_skin) + 1e-12;
  for (std::size_t g = P.wall_begin(); g < P.size(); ++g) {
    EXPECT_EQ(P.kind[g], WallImage);
    EXPECT_LT(P.r[g][1], cfg.fill.height + reach);
    EXPECT_EQ(P.u_inviscid[g], Vec<2>::Zero());
    EXPECT_EQ(P.V[g], cfg.dr() * cfg.dr());
  }
  // Within l (interacting_ghosts) is fewer than within l + skin (the wall range).
  EXPECT_GT(sim.interacting_ghosts(), 0u);
  EXPECT_LE(sim.interacting_ghosts(), P.n_wall());
}

TEST(DummyWalls, Hydrostatic2D) {
  check_still_liquid<2>(test_support::test_case("cases/test/hydrostatic_2d.toml", {kDummy}));
}

// l = 3 dr as in Hydrostatic.Tank3D (at 2.7 dr the lattice's L_zz = 0.984 biases p by 1.6%).
TEST(DummyWalls, Hydrostatic3D) {
  check_still_liquid<3>(
      test_support::test_case("cases/test/hydrostatic_3d.toml", {kDummy, "scheme.kernel_radius=3.0"}));
}

TEST(DummyWalls, ThreadsBitwiseIdentical2D) {
  const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml", {kDummy, "end_time=0.2"});
  expect_bitwise_equal(run_with<2>(cfg, 1, 300), run_with<2>(cfg, 2, 300));
}

// The skin decides only which dummy particles are in the wall range and when the searches are
// redone; the sums run over the neighbours within l in index order either way.
TEST(DummyWalls, SkinBitwiseIndependent2D) {
  test_support::expect_skin_independent<2>(
      test_support::test_case("cases/test/paper_2d_lowres.toml", {kDummy, "end_time=0.2"}), 300);
}

TEST(DummyWalls, PeriodicRefused) {
  EXPECT_ANY_THROW(
      test_support::test_case("cases/test/hydrostatic_2d.toml", {kDummy, "walls.periodic=[\"x\"]", "tank.length=0.1"}));
}

// The slab of oil on the lid of a tank at rest (cases/test/lid_slab_2d.toml, test_wall_suction.cpp):
// how much of it the dummy walls hold against gravity. With wall suction (the default) Adami's
// extrapolation holds more than the mirror ghosts (24 of 200 particles left above 0.055 m at
// 0.08 s, mirror ghosts 12: docs/notes/wall_models.md); with scheme.wall_suction = false it lets go.
TEST(DummyWalls, LidSlab2D) {
  for (const bool suction : {true, false}) {
    const std::string set = suction ? "scheme.wall_suction=true" : "scheme.wall_suction=false";
    const Config cfg = test_support::test_case("cases/test/lid_slab_2d.toml", {kDummy, set});
    Simulation<2> sim(cfg);
    double worst = 0;
    sim.run([&](const Observation<2>& o) { worst = std::max(worst, std::abs(o.budget.closure_rel)); });
    int on_lid = 0;
    double z_mean = 0;
    const auto& P = sim.particles();
    for (std::size_t i = 0; i < P.n_owned; ++i) {
      if (P.r[i][z_axis<2>] > 0.055) ++on_lid;
      z_mean += P.r[i][z_axis<2>] / static_cast<double>(P.n_owned);
    }
    std::printf("dummy walls, %s: %d of %zu on the lid, mean height %.4f m, closure %.2e, W_wall_pressure %.2e J/m\n",
                set.c_str(), on_lid, P.n_owned, z_mean, worst, sim.budget_row().W_wall_pressure);
    EXPECT_LT(worst, 1e-4);
    if (!suction) {
      EXPECT_EQ(on_lid, 0);
    }
  }
}

// Simulation::lambda_interior, the time series' warning of a swollen particle cloud
// (docs/notes/tank_shapes.md): the median lambda of the particles not flagged free surface, to
// the histogram's 1/128, read here from the particles of every observed stage; about 1 in the
// paper's tank up to its first impacts (the sway of the notes falls to 0.87).
TEST(DummyWalls, InteriorLambdaIsTheMedianOfTheUnflagged2D) {
  const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml", {kDummy, "end_time=0.2"});
  Simulation<2> sim(cfg);
  double worst = 0, lowest = 2;
  int seen = 0;
  sim.run(
      [&](const Observation<2>& o) {
        std::vector<double> lam;
        for (std::size_t i = 0; i < o.particles.n_owned; ++i)
          if (!o.particles.free_surface[i]) lam.push_back(o.particles.lambda[i]);
        ASSERT_FALSE(lam.empty());
        std::nth_element(lam.begin(), lam.begin() + lam.size() / 2, lam.end());
        const double li = sim.lambda_interior();
        worst = std::max(worst, std::abs(li - lam[lam.size() / 2]));
        lowest = std::min(lowest, li);
        ++seen;
      },
      300);
  std::printf("%d stages: largest |lambda_interior - median| %.2e, lowest lambda_interior %.4f\n", seen, worst, lowest);
  EXPECT_GT(seen, 100);
  EXPECT_LT(worst, 1.0 / 128);
  EXPECT_GT(lowest, 0.98);
}
