// The initial lattice (particles/initial_state.cpp) is fitted to the box: whatever L / dr, the
// first and last columns are half a spacing from the walls (no gap at x = L), the liquid's
// volume is the tank's section times H, and a whole L / dr keeps the spacing dr bit for bit.
#include "particles/initial_state.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace sloshsph {
namespace {

template <int Dim> Config flat_tank(double length, double width) {
  Config cfg;
  cfg.dim = Dim;
  cfg.N = 12;
  cfg.fill.height = 0.03; // dr = 2.5 mm
  cfg.fill.meniscus = false;
  cfg.tank.length = length;
  cfg.tank.width = width;
  cfg.tank.height = 0.06;
  return cfg;
}

template <int Dim> void check_fitted(const Config& cfg) {
  const Particles<Dim> P = initial_state<Dim>(cfg, 0.0);
  const Lattice<Dim> lat = fill_lattice<Dim>(cfg);
  const Vec<Dim> box = tank_box<Dim>(cfg);
  constexpr int z = z_axis<Dim>;
  EXPECT_EQ(lat.spacing[z], cfg.dr()); // N layers of dr fill H exactly
  Vec<Dim> lo = Vec<Dim>::Constant(1e300), hi = Vec<Dim>::Constant(-1e300);
  double volume = 0;
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    lo = lo.cwiseMin(P.r[i]);
    hi = hi.cwiseMax(P.r[i]);
    volume += P.m[i] / P.rho[i];
  }
  for (int a = 0; a < Dim; ++a) {
    if (a == z) continue;
    // Spacing within 1 / (2 n) of dr (3% at these sizes), and half of it at both walls.
    EXPECT_NEAR(lat.spacing[a] / cfg.dr(), 1.0, 0.03) << "axis " << a;
    EXPECT_NEAR(lo[a], 0.5 * lat.spacing[a], 1e-12 * box[a]) << "axis " << a;
    EXPECT_NEAR(box[a] - hi[a], 0.5 * lat.spacing[a], 1e-12 * box[a]) << "axis " << a << ": gap at the far wall";
  }
  double section = cfg.tank.length * (Dim == 3 ? cfg.tank.width : 1.0);
  EXPECT_NEAR(volume, section * cfg.fill.height, 1e-12 * section * cfg.fill.height);
}

TEST(InitialState, LatticeFitsTheBox2D) {
  check_fitted<2>(flat_tank<2>(0.1012, 0.0)); // L / dr = 40.48: 40 columns of 2.53 mm
  check_fitted<2>(flat_tank<2>(0.1037, 0.0)); // 41.48: 41 columns (round, not floor)
  check_fitted<2>(flat_tank<2>(0.1, 0.0));    // whole
}

TEST(InitialState, LatticeFitsTheBox3D) {
  check_fitted<3>(flat_tank<3>(0.0316, 0.0283)); // 12.64 and 11.32 columns
  check_fitted<3>(flat_tank<3>(0.03, 0.03));
}

// The paper's set: L / dr = 73.3 at N = 22 and 166.7 at N = 50 (earlier a gap of 0.33 and 0.67 dr).
TEST(InitialState, PaperResolutionsLeaveNoGap) {
  for (int N : {22, 33, 50, 75}) {
    Config cfg = flat_tank<2>(0.10, 0.0);
    cfg.N = N;
    check_fitted<2>(cfg);
  }
}

// A whole L / dr is the earlier lattice exactly: positions k dr + dr / 2, masses rho dr^n.
TEST(InitialState, WholeRatioKeepsTheSpacingBitwise) {
  const Config cfg = flat_tank<2>(0.1, 0.0);
  const Particles<2> P = initial_state<2>(cfg, 0.0);
  const double dr = cfg.dr();
  for (std::size_t i = 0; i < P.n_owned; ++i) {
    const double kx = P.r[i][0] / dr - 0.5, kz = P.r[i][1] / dr - 0.5;
    EXPECT_EQ(P.r[i][0], (std::round(kx) + 0.5) * dr) << i;
    EXPECT_EQ(P.r[i][1], (std::round(kz) + 0.5) * dr) << i;
    EXPECT_EQ(P.m[i], P.rho[i] * std::pow(dr, 2)) << i;
  }
}

} // namespace
} // namespace sloshsph
