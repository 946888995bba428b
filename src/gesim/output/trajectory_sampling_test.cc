#include "gesim/output/trajectory_sampling.h"

#include <gtest/gtest.h>

#include <vector>

#include "gesim/core/error.h"

namespace gesim::output {
namespace {

// KeptRows against a count of the steps Keeps accepts, over many step counts and strides.
TEST(TrajectorySamplingTest, KeptRowsCountsWhatKeepsAccepts) {
  for (int steps = 0; steps <= 40; ++steps) {
    for (int every = 1; every <= 45; ++every) {
      const TrajectorySampling s(steps, every);
      int kept = 0;
      for (int step = 0; step <= steps; ++step) kept += s.Keeps(step) ? 1 : 0;
      EXPECT_EQ(s.KeptRows(), kept) << steps << " steps, every " << every;
    }
  }
}

TEST(TrajectorySamplingTest, KeepsTheStartTheMultiplesAndTheLastStep) {
  const TrajectorySampling s(10, 4);
  std::vector<int> kept;
  for (int step = 0; step <= 10; ++step) {
    if (s.Keeps(step)) kept.push_back(step);
  }
  EXPECT_EQ(kept, (std::vector<int>{0, 4, 8, 10}));
  EXPECT_EQ(TrajectorySampling(1000000, 1).KeptRows(), 1000001);
  EXPECT_EQ(TrajectorySampling(1000000, 1000).KeptRows(), 1001);
  EXPECT_EQ(TrajectorySampling(0, 7).KeptRows(), 1);  // only the assembly at t = 0
}

TEST(TrajectorySamplingTest, RefusesAStrideBelowOne) {
  EXPECT_THROW(TrajectorySampling(10, 0), Error);
  EXPECT_THROW(TrajectorySampling(-1, 1), Error);
}

}  // namespace
}  // namespace gesim::output
