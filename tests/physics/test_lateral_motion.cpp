// A tank that translates sideways ([motion_x], issue 55): the frame's body force -A of (5), its
// power P_NI, the horizontal loads and the external work. Lateral sloshing from a sway
// (cases/test/sway_2d.toml): the free decay's period against omega_1^2 = g k tanh(k H), the
// budget's closure, the load from the ghost pairs against the liquid's momentum balance, and the
// work of the loads against the work of the frame's force.
#include "support/checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

using namespace sloshsph;

namespace {
// The liquid's horizontal momentum in the frame, sum m u_x.
double momentum_x(const Particles<2>& P) {
  double p = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) p += P.m[i] * P.u[i][0];
  return p;
}

} // namespace

TEST(LateralMotion, SwayExcitesTheFirstModeAtItsPeriodAndTheFrameBudgetCloses) {
  const Config cfg = test_support::test_case("cases/test/sway_2d.toml");
  const double k = std::numbers::pi / cfg.tank.length, g = cfg.scheme.gravity;
  const double T1 = 2 * std::numbers::pi / std::sqrt(g * k * std::tanh(k * cfg.fill.height));
  const AxisLawConfig& sway = cfg.motion.lateral[0];
  const double t_free = sway.t_start + sway.cycles / sway.frequency; // the tank is held from here
  Simulation<2> sim(cfg);
  std::vector<double> t, px; // the liquid's horizontal momentum in the frame, sum m u_x
  double worst_closure = 0, worst_gap = 0, max_Fx = 0;
  BudgetRow last;
  sim.run([&](const Observation<2>& o) {
    t.push_back(o.t);
    px.push_back(momentum_x(o.particles));
    worst_closure = std::max(worst_closure, std::abs(o.budget.closure_rel));
    worst_gap = std::max(worst_gap, std::abs(o.budget.F_x - o.budget.F_x_momentum));
    max_Fx = std::max(max_Fx, std::abs(o.budget.F_x));
    last = o.budget;
  });
  const double T = test_support::free_period(t, px, t_free); // of the free decay
  ASSERT_TRUE(std::isfinite(T));
  std::printf(
      "free period %.5f s against %.5f s (%+.3f%%); closure %.2e dE; |F_x - F_x_momentum| <= %.2e of "
      "max |F_x| = %.4g N; W_ext_dyn %.6g J, W_NI %.6g J\n",
      T, T1, 100 * (T / T1 - 1), worst_closure, worst_gap / max_Fx, max_Fx, last.W_ext_dyn, last.W_non_inertial);
  EXPECT_LT(std::abs(T / T1 - 1), 0.01); // measured +0.31% (an earlier build: +0.35%; at N = 20: +0.96%)
  // The frame's power closes the budget as the heave's does (measured 2e-9 dE).
  EXPECT_LT(worst_closure, 1e-6);
  // The mirror ghosts exchange momentum pair by pair: the load they carry is the liquid's
  // momentum balance -M a_x - sum m du_x/dt (measured 1e-6 of the peak).
  EXPECT_LT(worst_gap, 1e-4 * max_Fx);
  // With the tank at rest at the end, the work of the dynamic load, -integral (F_x + M a_x) v_x dt,
  // is the work of the frame's force, -integral a_x sum m u_x dt (they differ by [v_x sum m u_x],
  // zero at both ends). Measured -9e-5 relative: the RK4 quadrature of the two differs.
  EXPECT_GT(last.W_non_inertial, 0.0);
  EXPECT_NEAR(last.W_ext_dyn, last.W_non_inertial, 1e-3 * last.W_non_inertial);
}

TEST(LateralMotion, AZeroSwayLeavesTheHeaveBitwiseAsItWas) {
  // A translating tank whose sway is zero: every number of the paper's low-resolution case as
  // without the sway (the lateral terms add exact zeros). That the heave itself is what it was
  // before the frame's force became a vector was checked against the previous build by hand
  // (docs/motion_laws.md, "Lateral translation").
  const std::vector<std::string> base = {"end_time=0.12", "output.snapshot_interval=0"};
  std::vector<std::string> with = base;
  with.insert(with.end(), {"motion_x.law=\"harmonic\"", "motion_x.amplitude=0", "motion_x.cycles=0"});
  std::vector<BudgetRow> rows[2];
  std::vector<double> dt[2];
  for (int run = 0; run < 2; ++run) {
    const Config cfg = test_support::test_case("cases/test/paper_2d_lowres.toml", run == 0 ? base : with);
    ASSERT_EQ(cfg.motion.translates(), run == 1);
    Simulation<2> sim(cfg);
    sim.run([&](const Observation<2>& o) {
      rows[run].push_back(o.budget);
      dt[run].push_back(o.step_size.dt);
    });
  }
  ASSERT_EQ(rows[0].size(), rows[1].size());
  ASSERT_GT(rows[0].size(), 200u);
  for (std::size_t n = 0; n < rows[0].size(); ++n) {
    const BudgetRow &a = rows[0][n], &b = rows[1][n];
    ASSERT_EQ(dt[0][n], dt[1][n]) << "step " << n;
    ASSERT_EQ(a.E_total, b.E_total) << "step " << n;
    ASSERT_EQ(a.E_D_total, b.E_D_total) << "step " << n;
    ASSERT_EQ(a.W_non_inertial, b.W_non_inertial) << "step " << n;
    ASSERT_EQ(a.W_ext_dyn, b.W_ext_dyn) << "step " << n;
    ASSERT_EQ(a.F_z, b.F_z) << "step " << n;
    ASSERT_EQ(a.closure, b.closure) << "step " << n;
  }
}

TEST(LateralMotion, ImagesInAHalfFullDiscSloshAtTheCanalsPeriod) {
  // Moving images at a curved wall in motion (cases/test/sway_disc_2d.toml): a half-full disc of
  // radius R swayed at its first mode for three periods, then held. The free period against the
  // half-full circular canal's first antisymmetric mode of linear potential theory, omega^2 R / g
  // = 1.35573 (tools/canal_modes.py, finite elements; 1.3557 as usually quoted).
  const Config cfg = test_support::test_case("cases/test/sway_disc_2d.toml");
  ASSERT_EQ(cfg.wall_model, WallModelKind::Image);
  const double R = cfg.tank.length / 2, g = cfg.scheme.gravity;
  const double T1 = 2 * std::numbers::pi / std::sqrt(1.35573 * g / R);
  const AxisLawConfig& sway = cfg.motion.lateral[0];
  const double t_free = sway.t_start + sway.cycles / sway.frequency;
  Simulation<2> sim(cfg);
  std::vector<double> t, px; // sum m u_x
  double worst_closure = 0;
  sim.run([&](const Observation<2>& o) {
    t.push_back(o.t);
    px.push_back(momentum_x(o.particles));
    worst_closure = std::max(worst_closure, std::abs(o.budget.closure_rel));
  });
  const double T = test_support::free_period(t, px, t_free);
  ASSERT_TRUE(std::isfinite(T));
  std::printf("free period %.5f s against %.5f s (%+.3f%%); closure %.2e dE\n", T, T1, 100 * (T / T1 - 1),
              worst_closure);
  // Measured -0.04% (dummy walls, --set walls.model='"dummy"': -4.4%).
  EXPECT_LT(std::abs(T / T1 - 1), 0.01);
  EXPECT_LT(worst_closure, 1e-6); // measured 2e-8
}
