#pragma once
// Checks that several physics tests share: a tank at rest (test_hydrostatic, test_dummy_walls) and
// bitwise equality of runs on different thread counts (test_threads, test_dummy_walls).
#include "run_case.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <vector>

namespace sloshsph::test_support {

// The bottom pressure of a run's state (Pa), given |g_eff|: run_case.hpp's bottom_pressure, or
// another tank's own (a cylinder's lowest point).
template <int Dim> using BottomPressure = std::function<double(const Simulation<Dim>&, double)>;

// A tank at rest under the tank acceleration a (constant): after the acoustic transient the
// bottom pressure is rho0 (g + a) H within 1%, the kinetic energy stays below 1e-5 rho0 g H^2 L
// (per unit width in 2D, times W in 3D) and does not grow, and the volume error stays below 0.1%.
template <int Dim>
void expect_still_liquid(const Config& cfg, double a, const BottomPressure<Dim>& bottom = bottom_pressure<Dim>) {
  struct Record {
    double t, E_K, volume_error, p_bottom;
  };
  Simulation<Dim> sim(cfg);
  std::vector<Record> rec;
  const double g_eff = cfg.scheme.gravity + sim.tank().a;
  sim.run([&](const Observation<Dim>& o) {
    rec.push_back({o.t, o.budget.E_K, o.budget.volume_error, bottom(sim, g_eff)});
  });
  ASSERT_GT(rec.size(), 100u);
  const double rho0 = cfg.fluid.rho0, g = cfg.scheme.gravity, H = cfg.fill.height;
  const double width = Dim == 3 ? cfg.tank.width : 1.0;
  const double E_K_max = 1e-5 * rho0 * g * H * H * cfg.tank.length * width;
  const double p_expected = rho0 * (g + a) * H;
  const double t_end = rec.back().t;
  // The density diffusion of δ-LES scales with ||D|| and barely damps acoustic waves, so the
  // bottom pressure keeps ringing at the acoustic period 4 H / c0 around its static value: the
  // static value is the mean over each acoustic period of the second half of the run.
  const double period = 4 * H / cfg.scheme.c0;
  double ek_first = 0, ek_second = 0, ek_mid = 0, ek_late = 0, ek_max = 0, window_sum = 0, window_start = 0.5 * t_end,
         ring = 0, vol = 0, worst_mean = 0;
  int window_n = 0, windows = 0;
  for (const auto& r : rec) {
    EXPECT_LT(r.E_K, E_K_max) << "t = " << r.t;
    EXPECT_LT(std::abs(r.volume_error), 1e-3) << "t = " << r.t;
    vol = std::max(vol, std::abs(r.volume_error));
    ek_max = std::max(ek_max, r.E_K);
    if (r.t > 0.5 * t_end) {
      window_sum += r.p_bottom;
      ++window_n;
      ring = std::max(ring, std::abs(r.p_bottom - p_expected) / p_expected);
      if (r.t >= window_start + period) {
        EXPECT_NEAR(window_sum / window_n, p_expected, 0.01 * p_expected) << "period ending at t = " << r.t;
        worst_mean = std::max(worst_mean, std::abs(window_sum / window_n - p_expected) / p_expected);
        window_sum = 0;
        window_n = 0;
        window_start = r.t;
        ++windows;
      }
    }
    (r.t <= 0.5 * t_end ? ek_first : ek_second) = std::max(r.t <= 0.5 * t_end ? ek_first : ek_second, r.E_K);
    if (r.t > 0.25 * t_end && r.t <= 0.5 * t_end) ek_mid = std::max(ek_mid, r.E_K);
    if (r.t > 0.75 * t_end) ek_late = std::max(ek_late, r.E_K);
  }
  EXPECT_GT(windows, 5);
  std::printf(
      "bottom pressure: largest deviation of a period's mean in the second half %.2f%%, largest "
      "instantaneous one %.2f%%; E_K largest %.3g (limit %.3g), largest in the 2nd half %.3g, in the "
      "2nd quarter %.3g, in the last %.3g; |volume error| %.2g\n",
      100 * worst_mean, 100 * ring, ek_max, E_K_max, ek_second, ek_mid, ek_late, vol);
  // Does not grow: the largest E_K of the second half is not above that of the first, nor that of
  // the last quarter above that of the second quarter.
  EXPECT_LE(ek_second, ek_first) << "kinetic energy grows";
  EXPECT_LE(ek_late, ek_mid) << "kinetic energy grows";
}

// The particles after `steps` steps of cfg on `threads` OpenMP threads.
template <int Dim> Particles<Dim> run_with(const Config& cfg, int threads, long steps) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  Simulation<Dim> sim(cfg);
  sim.run(nullptr, steps);
  omp_set_num_threads(before);
  return sim.particles();
}

template <int Dim> void expect_bitwise_equal(const Particles<Dim>& a, const Particles<Dim>& b) {
  ASSERT_EQ(a.n_owned, b.n_owned);
  for (std::size_t i = 0; i < a.n_owned; ++i) {
    ASSERT_EQ(std::memcmp(a.r[i].data(), b.r[i].data(), sizeof(double) * Dim), 0) << "r of particle " << i;
    ASSERT_EQ(std::memcmp(a.u[i].data(), b.u[i].data(), sizeof(double) * Dim), 0) << "u of particle " << i;
    ASSERT_EQ(std::memcmp(&a.rho[i], &b.rho[i], sizeof(double)), 0) << "rho of particle " << i;
  }
}

// The same bits after `steps` steps with the neighbour list rebuilt at every stage (skin 0) and
// reused over a skin of 0.3 l, which rebuilds less than half as often; the reused run is returned.
template <int Dim> std::unique_ptr<Simulation<Dim>> expect_skin_independent(Config cfg, long steps) {
  cfg.scheme.neighbour_skin = 0.0;
  Simulation<Dim> fresh(cfg);
  fresh.run(nullptr, steps);
  cfg.scheme.neighbour_skin = 0.3;
  auto reused = std::make_unique<Simulation<Dim>>(cfg);
  reused->run(nullptr, steps);
  EXPECT_LT(reused->scheme().neighbour_builds(), 0.5 * fresh.scheme().neighbour_builds());
  expect_bitwise_equal(fresh.particles(), reused->particles());
  return reused;
}

// The period of a signal p(t) that oscillates about zero, after t_free: the mean spacing of its
// zero crossings (linear interpolation), two per period; NaN with fewer than four crossings.
inline double free_period(const std::vector<double>& t, const std::vector<double>& p, double t_free) {
  std::vector<double> crossings;
  for (std::size_t n = 1; n < t.size(); ++n)
    if (t[n - 1] > t_free && (p[n - 1] < 0) != (p[n] < 0))
      crossings.push_back(t[n - 1] - p[n - 1] * (t[n] - t[n - 1]) / (p[n] - p[n - 1]));
  if (crossings.size() < 4) return NAN;
  return 2 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

} // namespace sloshsph::test_support
