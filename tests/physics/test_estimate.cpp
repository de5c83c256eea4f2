// sloshsph info's capped diffusion bound (run/estimate.cpp) sums F_ij V_j over a regular lattice.
// With the LES and the density diffusion off there are no caps to reach, and on the liquid at rest
// the stiffness of the rates pass is that sum times K nu for every particle with a full kernel
// (wall ghosts complete it), so the estimate must give the run's first dt_d. What is left is the
// hydrostatic density (rho/rho0 - 1 < 2e-4 here) in V_j and mu/rho_i: measured 5e-5.
#include "boundary/walls.hpp"
#include "particles/initial_state.hpp"
#include "run/estimate.hpp"
#include "run/fill_count.hpp"
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sloshsph;

namespace {
template <int Dim> void check_lattice_sum(const std::string& case_file) {
  const Config cfg = test_support::test_case(case_file, {"scheme.les=false", "scheme.density_diffusion=false"});
  const RunEstimate e = estimate_run<Dim>(cfg, 1);
  Simulation<Dim> sim(cfg);
  double dt_d = 0;
  sim.run(
      [&](const Observation<Dim>& o) {
        if (o.step == 0) dt_d = o.step_size.dt_d;
      },
      1);
  ASSERT_GT(dt_d, 0);
  EXPECT_NEAR(e.dt_capped / dt_d, 1.0, 2e-4) << "estimate " << e.dt_capped << " s, run " << dt_d << " s";
  EXPECT_GE(e.steps_max, e.steps_min);
}
} // namespace

TEST(Estimate, DiffusionBoundOfTheLatticeIsTheRunsFirstOne2D) {
  check_lattice_sum<2>("cases/test/hydrostatic_2d.toml");
}
TEST(Estimate, DiffusionBoundOfTheLatticeIsTheRunsFirstOne3D) {
  check_lattice_sum<3>("cases/test/hydrostatic_3d.toml");
}

// With the caps on, the bound is smaller than the sound bound in the paper's case (so `info` gives
// a range) and scales as 1 / cfl_diffusion.
TEST(Estimate, CappedDiffusionBoundOfThePapersCase) {
  const Config a = test_support::test_case("cases/paper/oil_2d_N22.toml", {"scheme.cfl_diffusion=0.5"});
  const Config b = test_support::test_case("cases/paper/oil_2d_N22.toml", {"scheme.cfl_diffusion=1.0"});
  const RunEstimate ea = estimate_run<2>(a, 1), eb = estimate_run<2>(b, 1);
  EXPECT_LT(ea.dt_capped, ea.dt0);
  EXPECT_NEAR(eb.dt_capped / ea.dt_capped, 2.0, 1e-12);
  EXPECT_GT(ea.steps_max, 3 * ea.steps_min); // the measured run took 3.6 times the sound bound's steps
  EXPECT_NE(describe(ea, a).find("capped diffusion bound"), std::string::npos);
}

// Off (eq. 10 alone): no diffusion bound, one number of steps.
TEST(Estimate, DiffusionBoundOff) {
  const Config c = test_support::test_case("cases/paper/oil_2d_N22.toml", {"scheme.cfl_diffusion=0"});
  const RunEstimate e = estimate_run<2>(c, 1);
  EXPECT_EQ(e.dt_capped, INFINITY);
  EXPECT_EQ(e.steps_max, e.steps_min);
  EXPECT_EQ(describe(e, c).find("capped diffusion bound"), std::string::npos);
  EXPECT_NE(describe(e, c).find("diffusion bound is off"), std::string::npos);
}

// The counts of `info` and of the memory pre-flight come from the lattice formula
// (run/fill_count.cpp), not from building the particles (issue 56: minutes and gigabytes at
// N = 3000); where the wall bands are not sampled they are those of the built state, exactly:
// meniscus or flat, a block, periodic axes, 2D and 3D, a narrow tank and a full one.
namespace {
template <int Dim> void check_counts(const std::string& case_file, const std::vector<std::string>& overrides) {
  const Config cfg = test_support::test_case(case_file, overrides);
  const double reach = cfg.l() * (1 + cfg.scheme.neighbour_skin);
  Particles<Dim> P = initial_state<Dim>(cfg, 0.0);
  make_wall_model<Dim>(cfg)->make_ghosts(P, reach);
  const FillCount c = count_fill<Dim>(cfg, reach);
  EXPECT_EQ(c.fluid, double(P.n_owned)) << case_file << " " << ::testing::PrintToString(overrides);
  if (packing_iterations(cfg) > 0) { // images counted at the sites before the packing moved them
    EXPECT_FALSE(c.exact) << case_file;
    EXPECT_NE(c.about, nullptr) << case_file;
    EXPECT_NEAR(c.ghosts / double(P.n_ghost()), 1.0, 0.05) << case_file;
    return;
  }
  EXPECT_TRUE(c.exact) << case_file;
  EXPECT_EQ(c.ghosts, double(P.n_ghost())) << case_file << " " << ::testing::PrintToString(overrides);
  EXPECT_EQ(c.about, nullptr) << case_file;
  // Sampling the bands (a huge N) gives nearly the same.
  const FillCount s = count_fill<Dim>(cfg, reach, 3);
  EXPECT_NEAR(s.fluid / double(P.n_owned), 1.0, 0.05) << case_file;
  EXPECT_NEAR(s.ghosts / double(P.n_ghost()), 1.0, 0.05) << case_file;
}
} // namespace

TEST(Estimate, CountsFromTheLatticeAreThoseOfTheBuiltState) {
  check_counts<2>("cases/test/paper_2d_lowres.toml", {});
  check_counts<2>("cases/test/paper_2d_lowres.toml", {"resolution.N=31", "fill.contact_angle=20"});
  check_counts<2>("cases/test/paper_2d_lowres.toml", {"fill.meniscus=false", "fill.height=0.059"});
  check_counts<2>("cases/test/lid_slab_2d.toml", {});
  check_counts<2>("cases/validation/dam_break.toml", {});
  check_counts<2>("cases/validation/taylor_green.toml", {});
  check_counts<2>("cases/paper/oil_2d_N50.toml", {});
  check_counts<3>("cases/test/hydrostatic_3d.toml", {});
  check_counts<3>("cases/paper/oil_3d_N22.toml", {"resolution.N=10"});
  check_counts<3>("cases/paper/water_3d_N22.toml", {"resolution.N=13", "tank.width=0.02"});
  // Tanks that are not boxes, and dummy walls in a box: counted point by point (issue 55), the
  // wall range that of DummyWalls::make_ghosts.
  check_counts<2>("cases/test/cylinder_2d.toml", {});
  check_counts<2>("cases/test/baffle_2d.toml", {});
  check_counts<2>("cases/examples/wing_tank_2d.toml", {});
  check_counts<2>("cases/test/paper_2d_lowres.toml", {"walls.model=\"dummy\""});
  check_counts<3>("cases/test/cylinder_3d.toml", {});
  check_counts<3>("cases/test/mesh_tank_3d.toml", {});
  // Moving images: the fill without the dummy walls' clearance, the images of ImageWalls.
  check_counts<2>("cases/test/cylinder_2d.toml", {"walls.model=\"image\"", "fill.packing=0"});
  check_counts<3>("cases/test/cylinder_3d.toml", {"walls.model=\"image\"", "fill.packing=0"});
  // Packed (the default there): the fluid exactly, the images within 5%.
  check_counts<2>("cases/test/cylinder_2d.toml", {"walls.model=\"image\""});
  check_counts<3>("cases/test/cylinder_3d.toml", {"walls.model=\"image\""});
  check_counts<2>("cases/test/paper_2d_lowres.toml", {"walls.model=\"image\""});
}

// `info` says that dummy walls swell under a lateral or turning motion (the wing bay pitches), and
// says nothing of it for the heave of the paper's case with the same walls, nor without the
// shifting that the swelling needs (the wing bay's own case).
TEST(Estimate, DummyWallsUnderLateralOrTurningMotionAreFlagged) {
  const std::string flag = "dummy walls under a lateral or turning motion";
  const Config wing = test_support::test_case("cases/examples/wing_tank_2d.toml", {"scheme.shifting=true"});
  EXPECT_NE(describe(estimate_run<2>(wing, 1), wing).find(flag), std::string::npos);
  const Config unshifted = test_support::test_case("cases/examples/wing_tank_2d.toml");
  EXPECT_EQ(describe(estimate_run<2>(unshifted, 1), unshifted).find(flag), std::string::npos);
  const Config heave = test_support::test_case("cases/paper/oil_2d_N22.toml", {"walls.model=\"dummy\""});
  EXPECT_EQ(describe(estimate_run<2>(heave, 1), heave).find(flag), std::string::npos);
  const Config mirror = test_support::test_case("cases/test/pitch_2d.toml");
  EXPECT_EQ(describe(estimate_run<2>(mirror, 1), mirror).find(flag), std::string::npos);
  // Moving images are flagged at a curved wall, not in a box (where they are the mirror ghosts).
  const std::string first = "note: moving images at a curved wall:";
  const Config disc = test_support::test_case("cases/test/cylinder_2d.toml", {"walls.model=\"image\""});
  EXPECT_NE(describe(estimate_run<2>(disc, 1), disc).find(first), std::string::npos);
  const Config box = test_support::test_case("cases/test/pitch_2d.toml", {"walls.model=\"image\""});
  EXPECT_EQ(describe(estimate_run<2>(box, 1), box).find(first), std::string::npos);
}

// `info` at a resolution far beyond any machine: counts, dt and steps from the case alone,
// finite and non-zero (it printed 0 ghosts, dt 0 and 0 steps).
TEST(Estimate, AHugeResolutionIsEstimatedNotBuilt) {
  for (const char* n : {"resolution.N=200000", "resolution.N=2000000000"}) {
    const Config c2 = test_support::test_case("cases/test/paper_2d_lowres.toml", {n});
    const Config c3 = test_support::test_case("cases/paper/oil_3d_N22.toml", {n});
    for (const RunEstimate& e : {estimate_run<2>(c2, 1), estimate_run<3>(c3, 1)}) {
      EXPECT_GT(e.n_fluid, 1e10) << n;
      EXPECT_GT(e.n_ghost, 0) << n;
      EXPECT_GT(e.dt0, 0) << n;
      EXPECT_GT(e.steps_min, 1e5) << n;
      EXPECT_TRUE(std::isfinite(e.memory_bytes) && e.memory_bytes > 1e12) << n;
    }
  }
}

// info --wall (issue 53): the model of docs/performance.md gives the table's efficiencies, and the
// fewest ranks for a wall time are the first rank count whose modelled wall time fits it.
TEST(Estimate, CommunicationModelOfThePerformanceTable) {
  const double R = 160000, n75 = 2.8e6;
  auto efficiency = [&](double n, double P) { return n / P / R / step_seconds_on_ranks(n, P, 3, R); };
  EXPECT_NEAR(efficiency(n75, 240), 0.95, 0.005);
  EXPECT_NEAR(efficiency(n75, 1024), 0.65, 0.005);
  EXPECT_NEAR(efficiency(430e6, 16000), 0.56, 0.005);
  EXPECT_EQ(step_seconds_on_ranks(n75, 1, 3, R), n75 / R); // one process: no communication
  const double steps = 350000, wall = 12 * 3600.0;
  const double P = ranks_for_wall(n75, steps, wall, 3, R);
  ASSERT_GT(P, 1);
  EXPECT_LE(steps * step_seconds_on_ranks(n75, P, 3, R), wall);
  EXPECT_GT(steps * step_seconds_on_ranks(n75, std::floor(P / 1.05), 3, R), wall);
  double best = 0, at = 0;
  EXPECT_EQ(ranks_for_wall(n75, steps, 600.0, 3, R, &best, &at), 0); // ten minutes: out of reach
  EXPECT_GT(best, 600.0);
  EXPECT_GT(at, 100);
}

TEST(Estimate, WallTimesOfTheCommandLine) {
  EXPECT_EQ(parse_wall("36h"), 36 * 3600.0);
  EXPECT_EQ(parse_wall("2d"), 2 * 86400.0);
  EXPECT_EQ(parse_wall("90min"), 5400.0);
  EXPECT_EQ(parse_wall("600s"), 600.0);
  EXPECT_EQ(parse_wall("1.5"), 5400.0);
  for (const char* bad : {"", "h", "-2h", "3x", "0", "inf"})
    EXPECT_THROW(parse_wall(bad), std::invalid_argument) << bad;
}
