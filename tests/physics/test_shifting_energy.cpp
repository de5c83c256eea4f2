// The shifting's share of the dissipation on a gentle free-surface flow (issue 51): the viscous
// standing wave of cases/validation/standing_wave.toml at N = 20 over 2.25 periods. With the
// paper's free-surface rule the shifting dissipates less than 30% of the resolved viscous energy
// (measured 24%); the earlier rule (scheme.fs_keep_inward, the control) gives 46%.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace sloshsph;

namespace {
double shifting_over_viscous(bool keep_inward) {
  const Config cfg = test_support::test_case(
      "cases/validation/standing_wave.toml",
      {"resolution.N=20", std::string("scheme.fs_keep_inward=") + (keep_inward ? "true" : "false")});
  Simulation<2> sim(cfg);
  double shift = 0, viscous = 0;
  sim.run([&](const Observation<2>& o) {
    shift = o.budget.E_D_shifting;
    viscous = o.budget.E_D_viscous;
  });
  EXPECT_GT(viscous, 0.0);
  std::printf("fs_keep_inward = %d: E_D_shift / E_D_V = %.3f\n", int(keep_inward), shift / viscous);
  return std::abs(shift) / viscous;
}
} // namespace

TEST(ShiftingEnergy, StandingWaveShiftingBoundedByViscous) {
  EXPECT_LT(shifting_over_viscous(false), 0.3);
  EXPECT_GT(shifting_over_viscous(true), 0.3) << "control: the earlier rule should exceed the bound";
}
