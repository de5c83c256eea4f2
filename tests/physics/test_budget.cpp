// Energy budget and tank loads (paper eqs. 11-19, docs/scheme.md, section 6) on short runs.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace sloshsph;

namespace {
double vertical_momentum(const Particles<2>& P) {
  double s = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) s += P.m[i] * P.u[i][1];
  return s;
}
} // namespace

// The paper's 2D case through the release and the first stroke (to t = T): the two ways of
// computing F_z agree within 1% of M g, integral P_NI dt equals W_ext^dyn up to the boundary term
// [M v_tank w_cm], and the closure residual stays below 0.5% of dE.
TEST(Budget, Paper2DFirstPeriod) {
  const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml", {"end_periods=1.0"});
  Simulation<2> sim(cfg);
  const double M = sim.budget().mass(), g = cfg.scheme.gravity, dE = sim.budget().dE();
  double worst_fz = 0, worst_ni = 0, worst_closure = 0, boundary0 = 0;
  bool first = true;
  sim.run([&](const Observation<2>& o) {
    const BudgetRow& b = o.budget;
    worst_fz = std::max(worst_fz, std::abs(b.F_z - b.F_z_momentum) / (M * g));
    const double boundary = o.tank.v * vertical_momentum(o.particles); // M v_tank w_cm
    if (first) boundary0 = boundary;
    first = false;
    // W_ext^dyn = integral P_NI dt + [M v_tank w_cm]
    worst_ni = std::max(worst_ni, std::abs(b.W_ext_dyn - b.W_non_inertial - (boundary - boundary0)) / dE);
    worst_closure = std::max(worst_closure, std::abs(b.closure_rel));
  });
  std::printf("F_z gap %.2e M g, P_NI identity %.2e dE, closure %.2e dE\n", worst_fz, worst_ni, worst_closure);
  EXPECT_LT(worst_fz, 0.01);
  EXPECT_LT(worst_ni, 1e-3);
  EXPECT_LT(worst_closure, 5e-3);
}

// The paper's 2D case at N = 12 through its first three periods, past the first impacts, with
// no-slip (the oil default) and free-slip walls: the closure residual stays below 0.5% of dE.
// Measured at the default scheme.cfl_diffusion = 0.5: 6.5e-6 dE (no-slip) and 2.4e-5 dE (free-slip);
// with eq. (10) alone 4.6e-4 and 2.6e-5 dE. Under the earlier free-surface rule (fs_keep_inward)
// the no-slip residual was 4.1e-3 dE at 0.5 and 9.2e-2 dE at 2.0 (docs/verification.md).
class BudgetThreePeriods : public ::testing::TestWithParam<const char*> {};
TEST_P(BudgetThreePeriods, ClosureBelowHalfAPercentOfDE) {
  const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml",
                                             {"end_periods=3.0", std::string("walls.type=") + GetParam()});
  Simulation<2> sim(cfg);
  double worst = 0;
  sim.run([&](const Observation<2>& o) { worst = std::max(worst, std::abs(o.budget.closure_rel)); });
  std::printf("%s: largest closure residual %.2e dE over 3 T, %ld steps\n", GetParam(), worst, sim.steps());
  EXPECT_NEAR(sim.time(), 3.0 / cfg.motion.frequency, 1e-12);
  EXPECT_LT(worst, 5e-3);
}
INSTANTIATE_TEST_SUITE_P(Walls, BudgetThreePeriods, ::testing::Values("no_slip", "free_slip"));

// A still tank under a constant upward acceleration: F_z = -M (g + a) within 0.5% after the
// transient, and W_ext^dyn stays near zero (below 1e-4 of M (g + a) H).
TEST(Budget, ConstantAcceleration2D) {
  const Config cfg = test_support::test_case("cases/test/accelerated_2d.toml", {"end_time=0.15"});
  Simulation<2> sim(cfg);
  const double M = sim.budget().mass(), ga = cfg.scheme.gravity + cfg.motion.acceleration;
  double worst_fz = 0, worst_w = 0;
  sim.run([&](const Observation<2>& o) {
    if (o.t > 0.02) worst_fz = std::max(worst_fz, std::abs(o.budget.F_z + M * ga) / (M * ga));
    worst_w = std::max(worst_w, std::abs(o.budget.W_ext_dyn) / (M * ga * cfg.fill.height));
  });
  std::printf("F_z error %.2e, |W_ext^dyn| %.2e M (g + a) H\n", worst_fz, worst_w);
  EXPECT_LT(worst_fz, 5e-3);
  EXPECT_LT(worst_w, 1e-4);
}
