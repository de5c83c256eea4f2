// The paper's 2D case at low resolution through the first impacts (to t = 3 T): no NaN, volume
// error below 5%, and at t = T the bottom pressure within 10% of rho0 (g + a_tank) H, i.e. no
// tensile-instability detachment (docs/scheme.md, section 8).
//
// The analytic release law switches the tank acceleration from 0 to +10 g at t_r, which sets the
// weakly compressible column ringing at its acoustic period 4 H / c0 (3 ms) with an amplitude of
// the order of rho0 dA H; the δ-LES diffusion barely damps it. "The bottom pressure at t = T" is
// therefore its mean over the acoustic period centred on T, compared with the mean of
// rho0 (g + a_tank) H over the same window.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace sloshsph;

TEST(Paper2D, ThroughFirstImpacts) {
  const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml");
  const double T = 1.0 / cfg.motion.frequency;
  Simulation<2> sim(cfg);
  const double period = 4 * cfg.fill.height / cfg.scheme.c0;
  double p_sum = 0, expected_sum = 0, worst_volume = 0;
  int samples = 0;
  sim.run([&](const Observation<2>& o) {
    worst_volume = std::max(worst_volume, std::abs(o.budget.volume_error));
    if (std::abs(o.t - T) <= 0.5 * period) {
      const double g_eff = cfg.scheme.gravity + o.tank.a;
      p_sum += test_support::bottom_pressure<2>(sim, g_eff);
      expected_sum += cfg.fluid.rho0 * g_eff * cfg.fill.height;
      ++samples;
    }
  });
  const bool seen_T = samples > 5;
  const double p_at_T = p_sum / samples, expected_at_T = expected_sum / samples;
  std::printf("bottom pressure at T: %.1f Pa, expected %.1f Pa (%d samples)\n", p_at_T, expected_at_T, samples);
  EXPECT_NEAR(sim.time(), 3 * T, 1e-9);
  EXPECT_LT(worst_volume, 0.05);
  ASSERT_TRUE(seen_T);
  EXPECT_LT(expected_at_T, -7.0 * cfg.fluid.rho0 * cfg.scheme.gravity * cfg.fill.height); // ~ -8.3 rho0 g H
  EXPECT_NEAR(p_at_T, expected_at_T, 0.1 * std::abs(expected_at_T));
}
