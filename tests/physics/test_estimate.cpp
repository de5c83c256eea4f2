// sloshsph info's capped diffusion bound (run/estimate.cpp) sums F_ij V_j over a regular lattice.
// With the LES and the density diffusion off there are no caps to reach, and on the liquid at rest
// the stiffness of the rates pass is that sum times K nu for every particle with a full kernel
// (wall ghosts complete it), so the estimate must give the run's first dt_d. What is left is the
// hydrostatic density (rho/rho0 - 1 < 2e-4 here) in V_j and mu/rho_i: measured 5e-5.
#include "run/estimate.hpp"
#include "support/run_case.hpp"

#include <gtest/gtest.h>

using namespace sloshsph;

namespace {
template <int Dim> void check_lattice_sum(const std::string& case_file) {
  const Config cfg = test_support::test_case(case_file, {"scheme.les=false", "scheme.density_diffusion=false"});
  const RunEstimate e = estimate_run<Dim>(cfg, 1);
  Simulation<Dim> sim(cfg);
  double dt_d = 0;
  sim.run([&](const Observation<Dim>& o) { if (o.step == 0) dt_d = o.step_size.dt_d; }, 1);
  ASSERT_GT(dt_d, 0);
  EXPECT_NEAR(e.dt_capped / dt_d, 1.0, 2e-4) << "estimate " << e.dt_capped << " s, run " << dt_d << " s";
  EXPECT_GE(e.steps_max, e.steps_min);
}
} // namespace

TEST(Estimate, DiffusionBoundOfTheLatticeIsTheRunsFirstOne2D) { check_lattice_sum<2>("cases/test/hydrostatic_2d.toml"); }
TEST(Estimate, DiffusionBoundOfTheLatticeIsTheRunsFirstOne3D) { check_lattice_sum<3>("cases/test/hydrostatic_3d.toml"); }

// With the caps on, the bound is smaller than the sound bound in the paper's case (so `info` gives
// a range) and scales as 1 / cfl_diffusion.
TEST(Estimate, CappedDiffusionBoundOfThePapersCase) {
  const Config a = test_support::test_case("cases/paper/oil_2d_N22.toml", {"scheme.cfl_diffusion=0.5"});
  const Config b = test_support::test_case("cases/paper/oil_2d_N22.toml", {"scheme.cfl_diffusion=1.0"});
  const RunEstimate ea = estimate_run<2>(a, 1), eb = estimate_run<2>(b, 1);
  EXPECT_LT(ea.dt_capped, ea.dt0);
  EXPECT_NEAR(eb.dt_capped / ea.dt_capped, 2.0, 1e-12);
  EXPECT_GT(ea.steps_max, 3 * ea.steps_min);  // the measured run took 3.6 times the sound bound's steps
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
