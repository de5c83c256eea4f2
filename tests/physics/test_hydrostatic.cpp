// Hydrostatic and uniformly accelerated tanks (docs/scheme.md, section 8): after the acoustic
// transient the bottom pressure is rho0 (g + a) H within 1%, the kinetic energy stays below
// 1e-5 rho0 g H^2 L (per unit width in 2D, times W in 3D) and does not grow, and the volume
// error stays below 0.1%.
#include "support/checks.hpp"

#include "kernel/wendland.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace sloshsph;

using test_support::expect_still_liquid;

TEST(Hydrostatic, Tank2D) { expect_still_liquid<2>(test_support::test_case("cases/test/hydrostatic_2d.toml"), 0.0); }

// In 3D at the paper's l = 2.7 dr the lattice sum L_zz = sum_j z_ji dW/dz V_j is 0.984, not 1, so
// the plain SPH pressure gradient is 1.6% weak and the static bottom pressure 1.6% high (see the
// next test). The 1% check is therefore made with l = 3 dr, where L_zz = 1.0006.
TEST(Hydrostatic, Tank3D) {
  expect_still_liquid<3>(test_support::test_case("cases/test/hydrostatic_3d.toml", {"scheme.kernel_radius=3.0"}), 0.0);
}

// At l = 2.7 dr the bias of the bottom pressure is the one the lattice predicts, 1/L_zz - 1.
TEST(Hydrostatic, Tank3DPaperKernelBias) {
  const Config cfg = test_support::test_case("cases/test/hydrostatic_3d.toml", {"end_time=0.1"});
  const WendlandC2<3> W(cfg.l());
  double L_zz = 0; // regular lattice, V = dr^3
  const int k = 4;
  for (int a = -k; a <= k; ++a)
    for (int b = -k; b <= k; ++b)
      for (int c = -k; c <= k; ++c) {
        const Vec<3> r(a * cfg.dr(), b * cfg.dr(), c * cfg.dr());
        const double d = r.norm();
        if (d > 0) L_zz += r[2] * W.grad(r, d)[2] * std::pow(cfg.dr(), 3);
      }
  const double predicted = 1.0 / L_zz - 1.0;
  EXPECT_NEAR(predicted, 0.016, 0.001);
  Simulation<3> sim(cfg);
  const double g = cfg.scheme.gravity, p_static = cfg.fluid.rho0 * g * cfg.fill.height;
  double sum = 0;
  int n = 0;
  sim.run([&](const Observation<3>& o) {
    if (o.t > 0.05) {
      sum += test_support::bottom_pressure<3>(sim, g);
      ++n;
    }
  });
  const double bias = sum / n / p_static - 1.0;
  std::printf("3D, l = 2.7 dr: bottom pressure bias %.3f%%, lattice prediction %.3f%%\n", 100 * bias, 100 * predicted);
  EXPECT_NEAR(bias, predicted, 0.003);
}

// A tank whose length is not a whole number of dr (the paper's is not: L / dr = 73.3 at N = 22,
// 166.7 at N = 50). The lattice fitted to the box stays at rest; the earlier floor(L / dr)
// columns left a gap at x = L whose column collapsed within milliseconds (issue 51).
TEST(Hydrostatic, Tank2DNonWholeLength) {
  expect_still_liquid<2>(test_support::test_case("cases/test/hydrostatic_2d.toml", {"tank.length=0.1012"}), 0.0);
}

TEST(Hydrostatic, Tank3DNonWholeSection) {
  expect_still_liquid<3>(
      test_support::test_case("cases/test/hydrostatic_3d.toml",
                              {"scheme.kernel_radius=3.0", "tank.length=0.0316", "tank.width=0.0283"}),
      0.0);
}

TEST(Hydrostatic, AcceleratedTank2D) {
  const Config cfg = test_support::test_case("cases/test/accelerated_2d.toml");
  ASSERT_EQ(cfg.motion.law, MotionLawKind::Constant);
  expect_still_liquid<2>(cfg, cfg.motion.acceleration);
}

// The pressure profile of the accelerated tank follows rho0 (g + a) (H - z) at every depth more
// than one kernel radius below the surface (in the truncated kernel of the surface layer the
// pressure settles higher: a known SPH surface error, measured in docs/verification.md).
TEST(Hydrostatic, AcceleratedProfile2D) {
  const Config cfg = test_support::test_case("cases/test/accelerated_2d.toml", {"end_time=0.15"});
  Simulation<2> sim(cfg);
  sim.run(nullptr);
  const double k = cfg.fluid.rho0 * (cfg.scheme.gravity + cfg.motion.acceleration);
  const double p_scale = k * cfg.fill.height;
  const auto& P = sim.particles();
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    if (P.r[i][0] < cfg.l() || P.r[i][0] > cfg.tank.length - cfg.l()) continue;
    if (P.r[i][1] > cfg.fill.height - cfg.l()) continue;
    EXPECT_NEAR(P.p[i], k * (cfg.fill.height - P.r[i][1]), 0.03 * p_scale) << "z = " << P.r[i][1];
  }
}
