// Static Laplace-Young meniscus against a vertical wall (src/tank/meniscus, docs/scheme.md, section 7.3).
#include "tank/meniscus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sloshsph {
namespace {

// The implicit profile of docs/scheme.md, section 7.3, written out independently of the library.
double implicit_x(double z, double l, double h0) {
  return l * (std::acosh(2 * l / z) - std::acosh(2 * l / h0)) - std::sqrt(4 * l * l - z * z) +
         std::sqrt(4 * l * l - h0 * h0);
}

const Meniscus kWater{0.072, 1000.0, 9.81, 45.0};

TEST(Meniscus, WaterAt45Degrees) {
  const double l = kWater.capillary_length(), h0 = kWater.wall_rise();
  EXPECT_NEAR(l, 2.71e-3, 0.005e-3);
  EXPECT_NEAR(h0, 2.07e-3, 0.005e-3);
  EXPECT_NEAR(l, 2.7e-3, 0.05e-3); // docs/scheme.md's rounded values
  EXPECT_NEAR(h0, 2.1e-3, 0.05e-3);
  EXPECT_DOUBLE_EQ(kWater.rise(0.0), h0);
  std::printf(
      "water, 45 deg: l_c = %.6g mm, h0 = %.6g mm, z(1 mm) = %.6g mm, z(5 mm) = %.6g mm, "
      "z(10 mm) = %.6g mm\n",
      l * 1e3, h0 * 1e3, kWater.rise(1e-3) * 1e3, kWater.rise(5e-3) * 1e3, kWater.rise(10e-3) * 1e3);
}

TEST(Meniscus, SatisfiesTheImplicitEquation) {
  for (double theta : {0.0, 10.0, 45.0, 80.0, 89.9}) {
    const Meniscus m{0.072, 1000.0, 9.81, theta};
    const double l = m.capillary_length(), h0 = m.wall_rise();
    int solved = 0;
    for (double x = 1e-9; x < 40 * l; x *= 1.07) {
      const double z = m.rise(x);
      if (z == 0) continue; // beyond the resolved height (z < 1e-12 l_c)
      ASSERT_GT(z, 0.0);
      ASSERT_LE(z, h0);
      EXPECT_NEAR(implicit_x(z, l, h0), x, 1e-10 * l) << "theta = " << theta << ", x = " << x;
      ++solved;
    }
    EXPECT_GT(solved, 100) << theta;
  }
}

TEST(Meniscus, MonotoneAndDecaysToZero) {
  for (double theta : {0.0, 45.0, 75.0}) {
    const Meniscus m{0.072, 1000.0, 9.81, theta};
    const double l = m.capillary_length();
    double prev = m.rise(0.0);
    for (double x = 0; x < 40 * l; x += 0.01 * l) {
      const double z = m.rise(x);
      ASSERT_LE(z, prev) << "theta = " << theta << ", x = " << x;
      prev = z;
    }
    EXPECT_LT(m.rise(10 * l), 1e-3 * m.wall_rise()); // decays like exp(-x / l_c)
    EXPECT_EQ(m.rise(40 * l), 0.0);                  // below 1e-12 l_c
    EXPECT_EQ(m.rise(1.0), 0.0);
  }
}

TEST(Meniscus, NinetyDegreesIsFlat) {
  const Meniscus m{0.072, 1000.0, 9.81, 90.0};
  EXPECT_EQ(m.wall_rise(), 0.0);
  for (double x : {0.0, 1e-4, 1e-3, 1e-2}) EXPECT_EQ(m.rise(x), 0.0);
}

TEST(Meniscus, NonWettingIsTheMirrorDepression) {
  const Meniscus wet{0.03, 900.0, 9.81, 60.0}, dry{0.03, 900.0, 9.81, 120.0};
  EXPECT_DOUBLE_EQ(dry.wall_rise(), -wet.wall_rise());
  for (double x : {0.0, 1e-4, 1e-3, 5e-3}) EXPECT_DOUBLE_EQ(dry.rise(x), -wet.rise(x));
}

TEST(Meniscus, RejectsInvalidParameters) {
  EXPECT_THROW((Meniscus{0.072, 1000.0, 9.81, 200.0}.wall_rise()), std::invalid_argument);
  EXPECT_THROW((Meniscus{0.072, 0.0, 9.81, 45.0}.capillary_length()), std::invalid_argument);
  EXPECT_THROW((Meniscus{-1.0, 1000.0, 9.81, 45.0}.rise(1e-3)), std::invalid_argument);
  EXPECT_EQ((Meniscus{0.0, 1000.0, 9.81, 45.0}.rise(1e-3)), 0.0); // no surface tension: flat
}

} // namespace
} // namespace sloshsph
