// The progress line's ETA: the rate of simulated time over the recent window of wall time.
#include "run/progress.hpp"

#include <gtest/gtest.h>

using sloshsph::RecentRate;

// 10 s of wall time at 1 simulated s per s, then 90 s at 0.1 (the step shrank): at 100 s the rate
// over the last 30 s is 0.1, where the rate since the start (19 s in 100 s) is 0.19.
TEST(Progress, EtaUsesTheRecentRate) {
  RecentRate r(30.0);
  EXPECT_EQ(r.rate(0.0, 0.0), 0.0); // unknown before two samples
  double wall = 0, t = 0;
  for (int k = 0; k <= 1000; ++k) {
    wall = 0.1 * k;
    t = wall <= 10 ? wall : 10 + 0.1 * (wall - 10);
    r.add(wall, t);
  }
  EXPECT_NEAR(r.rate(wall, t), 0.1, 1e-9);
  // Early in a run the window holds all of it.
  RecentRate young(30.0);
  young.add(0.0, 0.0);
  young.add(2.0, 1.0);
  EXPECT_NEAR(young.rate(4.0, 2.0), 0.5, 1e-12);
}
