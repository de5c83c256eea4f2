// The paper's 2D case at low resolution through the first impacts (to t = 3 T): no NaN, volume
// error below 5%, and at t = T the bottom pressure within 10% of rho0 (g + a_tank) H, i.e. no
// tensile-instability detachment (scheme.md section 8).
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sloshsph;

TEST(Paper2D, ThroughFirstImpacts) {
  const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml");
  const double T = 1.0 / cfg.motion.frequency;
  Simulation<2> sim(cfg);
  double p_at_T = NAN, expected_at_T = NAN, worst_volume = 0;
  bool seen_T = false;
  sim.run([&](const Observation<2>& o) {
    worst_volume = std::max(worst_volume, std::abs(o.budget.volume_error));
    if (!seen_T && o.t >= T) {
      seen_T = true;
      const double g_eff = cfg.scheme.gravity + o.tank.a;
      p_at_T = test_support::bottom_pressure<2>(sim, g_eff);
      expected_at_T = cfg.fluid.rho0 * g_eff * cfg.fill.height;
    }
  });
  EXPECT_NEAR(sim.time(), 3 * T, 1e-9);
  EXPECT_LT(worst_volume, 0.05);
  ASSERT_TRUE(seen_T);
  EXPECT_LT(expected_at_T, -7.0 * cfg.fluid.rho0 * cfg.scheme.gravity * cfg.fill.height);  // ~ -8.3 rho0 g H
  EXPECT_NEAR(p_at_T, expected_at_T, 0.1 * std::abs(expected_at_T));
}
