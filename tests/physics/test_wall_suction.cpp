// A slab of oil against the lid of a tank at rest must fall (docs/notes/wall_suction.md). With
// the ghosts' pressure kept >= 0 (scheme.wall_suction = false) all of it leaves the lid; with
// suction (the default) a few particles are held there, the artifact the option removes.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

using namespace sloshsph;

namespace {
int left_on_lid(bool suction) {
  const Config cfg = test_support::test_case("cases/test/lid_slab_2d.toml",
                                             {std::string("scheme.wall_suction=") + (suction ? "true" : "false")});
  Simulation<2> sim(cfg);
  sim.run(nullptr);
  int n = 0;  // still within 5 mm of the lid (z = 0.06 m); the slab started 1 cm thick against it
  for (std::size_t i = 0; i < sim.particles().n_owned; ++i)
    if (sim.particles().r[i][z_axis<2>] > 0.055) ++n;
  return n;
}
} // namespace

TEST(WallSuction, WithoutSuctionTheSlabLetsGoOfTheLid) {
  EXPECT_EQ(left_on_lid(false), 0);
  EXPECT_GT(left_on_lid(true), 0);
}
