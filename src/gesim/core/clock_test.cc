#include "gesim/core/clock.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace gesim {
namespace {

TEST(Clock, SecondsIsTheIntervalInSecondsWithItsSign) {
  const SteadyClock::time_point t0{};
  EXPECT_DOUBLE_EQ(Seconds(t0, t0 + std::chrono::milliseconds(1500)), 1.5);
  EXPECT_DOUBLE_EQ(Seconds(t0 + std::chrono::microseconds(250), t0), -250e-6);
  EXPECT_EQ(Seconds(t0, t0), 0.0);
}

TEST(Clock, SecondsSinceCountsTheTimeThatPassed) {
  const SteadyClock::time_point start = SteadyClock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double elapsed = SecondsSince(start);
  EXPECT_GE(elapsed, 0.020);
  EXPECT_LT(elapsed, 10.0);  // generous: a loaded machine may deschedule the test
}

}  // namespace
}  // namespace gesim
