// A non-finite value stops the run with the particle and the field named; the state at failure
// stays inspectable.
#include "support/run_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace sloshsph;

TEST(Robustness, NonFiniteVelocityIsNamed) {
  const Config cfg = test_support::test_case("cases/test/hydrostatic_2d.toml", {"end_time=0.01"});
  Simulation<2> sim(cfg);
  const Vec<2> target = sim.particles().r[123];
  const Id target_id = sim.particles().id[123];
  try {
    sim.set_initial_velocity([&](const Vec<2>& r) {
      return (r - target).norm() < 1e-12 ? Vec<2>(std::numeric_limits<double>::quiet_NaN(), 0.0) : Vec<2>::Zero();
    });
    sim.run(nullptr);
    FAIL() << "the run did not stop";
  } catch (const NonFiniteError& e) {
    EXPECT_EQ(e.id, target_id);
    EXPECT_EQ(e.field, "velocity");
    EXPECT_NE(std::string(e.what()).find(std::to_string(target_id)), std::string::npos) << e.what();
  }
  EXPECT_EQ(sim.steps(), 0);
  EXPECT_FALSE(sim.particles().u[123].allFinite()); // the offending state is kept for inspection
}
