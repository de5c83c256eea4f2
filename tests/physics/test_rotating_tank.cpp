// A tank that turns about a pivot ([motion_pitch], issue 55; tank/frame.hpp): the Euler and
// centrifugal forces, Coriolis, gravity turning in tank axes, and the moment of the loads.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

using namespace sloshsph;

// The energy scale of a tank that turns: dE = rho0 g V 2A with 2A the largest peak-to-peak height
// of a corner of the tank's box over the run. pitch_2d tilts the 1 m x 1.3 m box from 0 to 2
// degrees and back about the middle of its bottom; the top corner on the far side of the pivot
// falls most, 0.5 sin 2 deg + 1.3 (1 - cos 2 deg).
TEST(RotatingTank, TheEnergyScaleIsTheStrokeOfTheTanksCorners) {
  const Config cfg = test_support::test_case("cases/test/pitch_2d.toml");
  const Simulation<2> sim(cfg);
  const double theta = 2.0 * std::numbers::pi / 180.0;
  const double stroke = 0.5 * std::sin(theta) + 1.3 * (1 - std::cos(theta));
  const double V = 1.0 * 0.5; // the liquid, per m of width
  EXPECT_NEAR(sim.budget().dE(), cfg.fluid.rho0 * cfg.scheme.gravity * V * stroke, 1e-6 * sim.budget().dE());
}

// cases/test/pitch_2d.toml: a pitch oscillation of one cycle, then held. The frame's budget closes
// as the heave's; the loads from the ghost pairs are the liquid's momentum balance, and its moment
// the angular-momentum balance up to the ALE momentum term's moment; and with the
// tank at rest again in its initial pose, the work of the loads on the moving tank equals the work
// of the frame's forces on the liquid, -integral (F . V + M_O . Omega) dt = W_NI + W_grav_turn (the
// momentum and angular-momentum balances of the liquid, integrated).
TEST(RotatingTank, PitchOscillationClosesItsBudgetAndTheLoadsDoTheFramesWork) {
  const Config cfg = test_support::test_case("cases/test/pitch_2d.toml");
  Simulation<2> sim(cfg);
  double worst_closure = 0, worst_gap = 0, max_F = 0, max_moment = 0, worst_moment_gap = 0;
  BudgetRow last;
  sim.run([&](const Observation<2>& o) {
    const BudgetRow& b = o.budget;
    worst_moment_gap = std::max(worst_moment_gap, std::abs(b.M_y - b.M_y_momentum));
    worst_closure = std::max(worst_closure, std::abs(b.closure_rel));
    worst_gap = std::max({worst_gap, std::abs(b.F_x - b.F_x_momentum), std::abs(b.F_z - b.F_z_momentum)});
    max_F = std::max({max_F, std::abs(b.F_x), std::abs(b.F_z)});
    max_moment = std::max(max_moment, std::abs(b.M_y));
    last = b;
  });
  const double frame_work = last.W_non_inertial + last.W_gravity_turn;
  std::printf(
      "closure %.2e dE; |F - F_momentum| <= %.2e of %.4g N; max |M_y| %.4g N, |M_y - M_y_momentum| <= %.2e of it; "
      "W_ext %.6g J, W_NI + W_grav_turn %.6g J (%.6g + %.6g), E_D %.6g J\n",
      worst_closure, worst_gap / max_F, max_F, max_moment, worst_moment_gap / max_moment, last.W_ext, frame_work,
      last.W_non_inertial, last.W_gravity_turn, last.E_D_total);
  EXPECT_LT(worst_closure, 1e-6);     // measured 3.0e-7 dE (1.1e-8 of the earlier dE with H for 2A)
  EXPECT_LT(worst_gap, 1e-5 * max_F); // measured 3e-7
  EXPECT_GT(max_moment, 1.0);         // the tank did turn the liquid
  // Measured 3.9e-6; 3.0e-7 with scheme.shifting = false (the pair kernels' rounding): the rest is
  // the moment of the ALE momentum term.
  EXPECT_LT(worst_moment_gap, 1e-4 * max_moment);
  EXPECT_GT(last.W_ext, 0.0);
  EXPECT_NEAR(last.W_ext, frame_work, 1e-3 * last.W_ext); // measured 2.6e-5
  // Neither part alone: gravity turning in tank axes and the frame's acceleration both work.
  EXPECT_GT(last.W_gravity_turn, 0.1 * last.W_ext);
  EXPECT_GT(last.W_non_inertial, 0.1 * last.W_ext);
}

// The same tank tilted slowly by 4 degrees (half a cycle of 2 (1 - cos) degrees over 10 s, three of
// its periods) and held: the free surface stays level in the inertial frame, so in the tank it
// slopes by tan(theta), the liquid deeper at +x (a positive pitch turns x towards -z). Only the
// turning gravity g_t makes it so. The slope: a least-squares line through the highest particle of
// each column dr wide, averaged over the last 4 s (about one period of the residual sloshing).
TEST(RotatingTank, AHeldTiltLevelsTheSurface) {
  const Config cfg = test_support::test_case(
      "cases/test/pitch_2d.toml",
      {"end_time=20", "motion_pitch.amplitude=2", "motion_pitch.frequency=0.05", "motion_pitch.cycles=0.5"});
  const double expected = std::tan(4.0 * std::numbers::pi / 180), dr = cfg.dr();
  const int columns = static_cast<int>(std::round(cfg.tank.length / dr));
  Simulation<2> sim(cfg);
  double sum = 0, next = 16.0, worst_closure = 0;
  int n = 0;
  sim.run([&](const Observation<2>& o) {
    worst_closure = std::max(worst_closure, std::abs(o.budget.closure_rel));
    if (o.t < next) return;
    next += 0.1;
    std::vector<double> top(columns, -INFINITY), x_of(columns, 0.0);
    for (std::size_t i = 0; i < o.particles.n_owned; ++i) {
      const auto& r = o.particles.r[i];
      const int c = std::clamp(static_cast<int>(r[0] / dr), 0, columns - 1);
      if (r[1] > top[c]) {
        top[c] = r[1];
        x_of[c] = r[0];
      }
    }
    double sx = 0, sz = 0, sxx = 0, sxz = 0;
    for (int c = 0; c < columns; ++c) {
      sx += x_of[c];
      sz += top[c];
      sxx += x_of[c] * x_of[c];
      sxz += x_of[c] * top[c];
    }
    sum += (columns * sxz - sx * sz) / (columns * sxx - sx * sx);
    ++n;
  });
  ASSERT_GE(n, 35);
  const double slope = sum / n; // deeper towards +x, the end that went down
  std::printf("surface slope %.5f against tan(4 deg) = %.5f (%+.2f%%); closure %.2e dE\n", slope, expected,
              100 * (slope / expected - 1), worst_closure);
  EXPECT_NEAR(slope, expected, 0.02 * expected); // measured -0.66% (N = 16); from snapshots +0.8% at N = 32
  EXPECT_LT(worst_closure, 1e-6);
}

// The same check in 3D with all three angles at once (roll, pitch and yaw of different
// frequencies, Q = R_z R_y R_x) and a sway: the budget closes and the loads' work is the frame's.
TEST(RotatingTank, RollPitchYawAndSwayIn3D) {
  const Config cfg = test_support::test_case(
      "cases/test/pitch_2d.toml",
      {"dim=3", "tank.width=0.8", "motion.pivot=[0.5, 0.4, 0.1]", "resolution.N=8", "end_time=4.5",
       "motion_roll.law=\"harmonic\"", "motion_roll.amplitude=1.5", "motion_roll.frequency=0.5",
       "motion_yaw.law=\"harmonic\"", "motion_yaw.amplitude=3", "motion_yaw.frequency=0.25", "motion_yaw.cycles=1",
       "motion_x.law=\"harmonic\"", "motion_x.amplitude=0.01", "motion_x.frequency=0.5", "motion_x.cycles=2"});
  ASSERT_TRUE(cfg.motion.rotates());
  Simulation<3> sim(cfg);
  double worst_closure = 0, worst_gap = 0, max_F = 0;
  BudgetRow last;
  sim.run([&](const Observation<3>& o) {
    const BudgetRow& b = o.budget;
    worst_closure = std::max(worst_closure, std::abs(b.closure_rel));
    worst_gap = std::max({worst_gap, std::abs(b.F_x - b.F_x_momentum), std::abs(b.F_y - b.F_y_momentum),
                          std::abs(b.F_z - b.F_z_momentum)});
    max_F = std::max({max_F, std::abs(b.F_x), std::abs(b.F_y), std::abs(b.F_z)});
    last = b;
  });
  const double frame_work = last.W_non_inertial + last.W_gravity_turn;
  std::printf(
      "3D: closure %.2e dE; |F - F_momentum| <= %.2e of %.4g N; M = (%.3g, %.3g, %.3g) N m; W_ext %.6g J, "
      "W_NI + W_grav_turn %.6g J\n",
      worst_closure, worst_gap / max_F, max_F, last.M_x, last.M_y, last.M_z, last.W_ext, frame_work);
  EXPECT_LT(worst_closure, 1e-6);
  EXPECT_LT(worst_gap, 1e-5 * max_F);
  EXPECT_GT(last.W_ext, 0.0);
  EXPECT_NEAR(last.W_ext, frame_work, 1e-3 * last.W_ext);
}
