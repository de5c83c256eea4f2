// The state equation (3) and its elastic energy (12) per unit mass (src/physics/terms.hpp), with
// and without the cut scheme.min_pressure: e_C' = p / rho^2 everywhere, e_C(rho0) = 0, e_C and p
// continuous at the cut; -inf is the paper's linear (3) and its closed form of (12).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "physics/terms.hpp"

namespace sloshsph {
namespace {
constexpr double rho0 = 900.0, c0 = 40.0, inf = std::numeric_limits<double>::infinity();

TEST(StateEquation, UncutIsThePapersLinearLaw) {
  for (double rho : {850.0, 899.0, 900.0, 905.0, 950.0}) {
    EXPECT_DOUBLE_EQ(terms::pressure(rho, rho0, c0, -inf), c0 * c0 * (rho - rho0));
    EXPECT_DOUBLE_EQ(terms::elastic_energy(rho, rho0, c0, -inf), c0 * c0 * (std::log(rho / rho0) + rho0 / rho - 1.0));
  }
}

TEST(StateEquation, ElasticEnergyIsTheIntegralOfTheCutPressure) {
  for (double p_min : {-inf, -500.0, -100.0, 0.0}) {
    SCOPED_TRACE(::testing::Message() << "p_min = " << p_min);
    EXPECT_EQ(terms::elastic_energy(rho0, rho0, c0, p_min), 0.0);
    const double rho_c = rho0 + p_min / (c0 * c0);
    if (std::isfinite(p_min)) {
      EXPECT_DOUBLE_EQ(terms::pressure(rho_c - 1.0, rho0, c0, p_min), p_min);
      EXPECT_NEAR(terms::pressure(rho_c + 1e-9, rho0, c0, p_min), p_min, 1e-5);
      // continuous at the cut: the two branches agree there
      EXPECT_NEAR(terms::elastic_energy(rho_c * (1 - 1e-12), rho0, c0, p_min),
                  terms::elastic_energy(rho_c * (1 + 1e-12), rho0, c0, p_min), 1e-9);
    }
    // d e_C / d rho = p / rho^2 (central difference with h = 0.01 kg/m^3, away from the kink at
    // rho_c; the closed form of (12) cancels to ~1e-13 J/kg, so a smaller h only adds round-off)
    for (double rho : {880.0, 895.0, 899.5, 900.5, 920.0}) {
      if (std::abs(rho - rho_c) < 0.1) continue;
      const double h = 1e-2;
      const double de =
          (terms::elastic_energy(rho + h, rho0, c0, p_min) - terms::elastic_energy(rho - h, rho0, c0, p_min)) / (2 * h);
      const double p = terms::pressure(rho, rho0, c0, p_min);
      EXPECT_NEAR(de, p / (rho * rho), 1e-6 * (std::abs(p) / (rho * rho) + 1e-6)) << "rho = " << rho;
    }
  }
}
} // namespace
} // namespace sloshsph
