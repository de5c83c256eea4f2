// A slab of oil against the lid of a tank at rest must fall (docs/notes/wall_suction.md). With
// suction (the default) a few particles are held there; with the ghosts' pressure kept >= 0
// (scheme.wall_suction = false) or the state equation cut at p = 0 (scheme.min_pressure = 0,
// "Cutting the tension") all of it leaves the lid, and with the cut the budget still closes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/run_case.hpp"

using namespace sloshsph;

namespace {
struct Slab {
  int left_on_lid = 0; // particles still within 5 mm of the lid (z = 0.06 m); the slab started 1 cm thick against it
  double worst_closure = 0;    // largest |closure_rel| over the run
  double W_wall = 0, dE_P = 0; // J/m at the end: pressure work of the walls (at rest), change of E_P
};

Slab fall(const std::string& set) {
  const Config cfg = test_support::test_case("cases/test/lid_slab_2d.toml", {set});
  Simulation<2> sim(cfg);
  Slab s;
  const double E_P0 = sim.budget_row().E_P;
  sim.run(
      [&](const Observation<2>& o) { s.worst_closure = std::max(s.worst_closure, std::abs(o.budget.closure_rel)); });
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i)
    if (sim.particles().r[i][z_axis<2>] > 0.055) ++s.left_on_lid;
  const BudgetRow b = sim.budget_row();
  s.W_wall = b.W_wall_pressure;
  s.dE_P = b.E_P - E_P0;
  std::printf("%s: %d on the lid, closure %.2e dE, W_wall_pressure %.2e J/m, dE_P %.2e J/m\n", set.c_str(),
              s.left_on_lid, s.worst_closure, s.W_wall, s.dE_P);
  return s;
}
} // namespace

TEST(WallSuction, WithoutSuctionTheSlabLetsGoOfTheLid) {
  EXPECT_EQ(fall("scheme.wall_suction=false").left_on_lid, 0);
  EXPECT_GT(fall("scheme.wall_suction=true").left_on_lid, 0);
}

// The cut acts on the fluid and its images alike, so the mirrored pairs still do (almost) no
// work and E_C (12) of the cut state equation keeps the budget exact.
TEST(WallSuction, CutStateEquationLetsGoAndKeepsTheBudget) {
  const Slab s = fall("scheme.min_pressure=0");
  EXPECT_EQ(s.left_on_lid, 0);
  EXPECT_LT(s.worst_closure, 1e-5);
  EXPECT_LT(std::abs(s.W_wall), 1e-5 * std::abs(s.dE_P));
}
