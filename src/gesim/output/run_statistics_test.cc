#include "gesim/output/run_statistics.h"

#include <gtest/gtest.h>

#include "gesim/output/run_summary.h"
#include "gesim/output/testing_models.h"

namespace gesim::output {
namespace {

TEST(RunStatisticsTest, CleanRunHasTinyResidualAndNoFailures) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle());
  kinematics::Simulation sim(system);
  RunStatistics stats(system);
  stats.Observe(sim, sim.Initialise());
  for (int k = 0; k < sim.step_count(); ++k) stats.Observe(sim, sim.Step());
  EXPECT_EQ(stats.observed(), 11);
  EXPECT_EQ(stats.failure_count(), 0);
  EXPECT_LE(stats.max_constraint_residual(), 1e-10);
  // The assembly from the rough guess needs iterations; the predictor makes later steps cheap.
  EXPECT_GE(stats.max_iterations(0), 2);

  const RunSummary s = SummarizeRun(system, sim, stats, "circle.yaml");
  EXPECT_EQ(s.steps, 10);
  EXPECT_EQ(s.steps_completed, 10);
  EXPECT_EQ(s.coordinates, 2);
  EXPECT_EQ(s.outputs, (std::vector<std::string>{"radius", "height"}));
  ASSERT_EQ(s.groups.size(), 1u);
  EXPECT_EQ(s.groups[0].unknowns, 2);
  EXPECT_EQ(s.groups[0].iterations_max, stats.max_iterations(0));
  EXPECT_DOUBLE_EQ(s.groups[0].iterations_mean,
                   static_cast<double>(s.groups[0].iterations_total) / 11.0);
  EXPECT_TRUE(s.failures.empty());
}

TEST(RunStatisticsTest, FailuresAreCountedAndTheFirstOnesKept) {
  // x = 0.95 + t: the circle ends at x = 1, so every step from t = 0.06 on fails.
  const auto system = kinematics::System::Compile(testing::SlidingCircle(0.95, 1.0, 0.2, 0.01));
  kinematics::Simulation sim(system);
  RunStatistics stats(system, /*max_failures_kept=*/3);
  stats.Observe(sim, sim.Initialise());
  int failed = 0, first_failed = -1;
  for (int k = 1; k <= sim.step_count(); ++k) {
    const auto status = sim.Step();
    if (!status.ok()) {
      ++failed;
      if (first_failed < 0) first_failed = k;
    }
    stats.Observe(sim, status);
  }
  ASSERT_GT(failed, 3);
  EXPECT_GE(first_failed, 5);  // x = 0.95 + 0.05 = 1 is the last point on the circle
  EXPECT_LE(first_failed, 6);
  EXPECT_EQ(stats.failure_count(), failed);
  ASSERT_EQ(stats.failures().size(), 3u);
  EXPECT_EQ(stats.failures()[0].step, first_failed);

  const RunSummary s = SummarizeRun(system, sim, stats, "circle.yaml");
  EXPECT_EQ(s.failures_total, failed);
  ASSERT_EQ(s.failures.size(), 3u);
  EXPECT_EQ(s.failures[0].group, system.groups()[0].name);
  EXPECT_EQ(s.failures[0].step, first_failed);
  EXPECT_NEAR(s.failures[0].time, first_failed * 0.01, 1e-12);
  EXPECT_NE(s.failures[0].kind, "none");
  EXPECT_NE(s.failures[0].message.find("step " + std::to_string(first_failed)), std::string::npos);
  EXPECT_LE(s.max_constraint_residual, 1e-10);  // only the steps that converged count
}

}  // namespace
}  // namespace gesim::output
