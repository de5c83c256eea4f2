// The spring-mounted tank without liquid (F_z = 0, M_l = 0) against the analytic damped oscillator:
// linear viscous damping and Coulomb friction, over ten periods, with the RK4 of the coupled runs
// (TankRK4) and the stick rule.
#include "core/rk4_tableau.hpp"
#include "tank/spring_mass.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

using namespace sloshsph;

namespace {
constexpr double f0 = 6.51, A = 0.057, M = 2.0;
const double w0 = 2 * std::numbers::pi * f0;

SpringMassParams params(double zeta, double Fc) {
  SpringMassParams p;
  p.mass_tank = M;
  p.stiffness = M * w0 * w0;
  p.damping = 2 * zeta * M * w0;
  p.friction = Fc;
  p.amplitude = A;
  return p;
}

// Integrates ten periods with steps dt (F_z = 0) and returns max |z - z_exact| / A, sampling every step.
double max_error(const SpringMass& sm, double dt, const std::function<double(double)>& x_exact) {
  TankDof y;
  TankRK4 rk;
  double t = 0, worst = 0;
  const double T = 1 / f0;
  while (t < 10 * T) {
    const double w_before = y.w;
    rk.start(y);
    TankDof ys = y;
    for (int s = 0; s < 4; ++s) ys = rk.stage(s, dt, sm.state(false, ys, 0.0));
    y = ys;
    sm.stick(y, w_before, 0.0);
    t += dt;
    worst = std::max(worst, std::abs(y.z - A - x_exact(t)) / A);
  }
  return worst;
}
} // namespace

// x'' + 2 zeta w0 x' + w0^2 x = 0 from x = -A at rest:
// x = -A exp(-zeta w0 t) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t), wd = w0 sqrt(1 - zeta^2).
TEST(SpringMass, LinearDampingFollowsTheAnalyticOscillator) {
  for (double zeta : {0.0, 0.03, 0.2}) {
    const SpringMass sm(params(zeta, 0.0));
    const double wd = w0 * std::sqrt(1 - zeta * zeta), r = zeta / std::sqrt(1 - zeta * zeta);
    const double err = max_error(sm, 1 / f0 / 997.3, [&](double t) {
      return -A * std::exp(-zeta * w0 * t) * (std::cos(wd * t) + r * std::sin(wd * t));
    });
    std::printf("zeta = %.2f: max |z - z_exact| = %.2e A over 10 periods\n", zeta, err);
    EXPECT_LT(err, 1e-3);
  }
}

// Coulomb friction F_c: each half period is a harmonic arc about x = -sgn(w) F_c / k, so the
// amplitude falls by 2 F_c / k per half period; the tank stops at the first reversal where
// |x| <= F_c / k and stays there.
TEST(SpringMass, CoulombFrictionFollowsTheAnalyticOscillatorAndSticks) {
  const double k = M * w0 * w0;
  for (double ratio : {0.02, 0.07}) { // F_c / (k A): the second stops after 7 half periods
    const double Fc = ratio * k * A, d = Fc / k;
    const SpringMass sm(params(0.0, Fc));
    const double half = std::numbers::pi / w0;
    auto x_exact = [&](double t) {
      double x = -A; // position at the start of half period n
      for (int n = 0;; ++n) {
        if (std::abs(x) <= d) return x;  // static friction holds it
        const double c = x < 0 ? -d : d; // centre of the arc: friction opposes w
        if (t < (n + 1) * half) return c + (x - c) * std::cos(w0 * (t - n * half));
        x = 2 * c - x; // the reversal ending this half period
      }
    };
    const double err = max_error(sm, 1 / f0 / 997.3, x_exact);
    std::printf("F_c = %.2f k A: max |z - z_exact| = %.2e A over 10 periods\n", ratio, err);
    EXPECT_LT(err, 1e-3);
  }
}

// Held before the release; static friction keeps a tank whose spring force is below F_c at rest.
TEST(SpringMass, HeldAndStaticFriction) {
  const SpringMass free(params(0.0, 0.0));
  EXPECT_EQ(free.state(true, {0.0, 0.0}, 0.0).a, 0.0);
  EXPECT_NEAR(free.state(false, {0.0, 0.0}, 0.0).a, w0 * w0 * A, 1e-9 * w0 * w0 * A);
  const double k = M * w0 * w0;
  const SpringMass stuck(params(0.0, 1.01 * k * A));
  EXPECT_EQ(stuck.state(false, {0.0, 0.0}, 0.0).a, 0.0);
  MotionConfig c;
  c.amplitude = A;
  c.t_release = 0;
  c.friction = 0.5;
  EXPECT_NEAR(spring_mass_initial_acceleration(c, 9.81), w0 * w0 * A - 0.5 * 9.81, 1e-9);
  c.friction = 100;
  EXPECT_EQ(spring_mass_initial_acceleration(c, 9.81), 0.0);
  c.t_release = 0.01;
  c.friction = 0;
  EXPECT_EQ(spring_mass_initial_acceleration(c, 9.81), 0.0);
}

// spring_mass_params: k = M (2 pi f0)^2 with M = mass_ratio x M_l, or from mass or stiffness.
TEST(SpringMass, ParametersFromTheCase) {
  MotionConfig c;
  c.law = MotionLawKind::SpringMass;
  c.damping_ratio = 0.05;
  c.friction = 0.01;
  const SpringMassParams p = spring_mass_params(c, 2.7, 9.81);
  EXPECT_NEAR(p.mass_tank, 9 * 2.7, 1e-12);
  EXPECT_NEAR(p.stiffness, 27 * w0 * w0, 1e-9);
  EXPECT_NEAR(p.damping, 2 * 0.05 * 27 * w0, 1e-9);
  EXPECT_NEAR(p.friction, 0.01 * 27 * 9.81, 1e-12);
  c.mass = 2.0;
  EXPECT_THROW(spring_mass_params(c, 2.7, 9.81), std::runtime_error); // M below the liquid mass
  c.mass = 0;
  c.stiffness = 100 * w0 * w0;
  EXPECT_NEAR(spring_mass_params(c, 2.7, 9.81).mass_tank, 100 - 2.7, 1e-9);
}
