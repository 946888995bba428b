#include "gesim/tuning/step_overhead.h"

#include <gtest/gtest.h>

#include <memory>

#include "gesim/exec/executor.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::tuning {
namespace {

// Seconds per step of the model's real workload under `c`: the groups' work included.
double RealStepSeconds(const RunnableModel& model, const exec::Configuration& c, int steps) {
  const std::unique_ptr<exec::Workload> workload = model.MakeWorkload();
  exec::ExecutionOptions options;
  options.configuration = c;
  options.steps = steps;
  const exec::ExecutionResult result = exec::Execute(*workload, options);
  EXPECT_TRUE(result.ok) << result.failure;
  EXPECT_EQ(result.steps, steps);
  return result.wall_seconds / steps;
}

TEST(StepOverhead, IsTheStepWithoutTheGroupsWork) {
  // Groups of 100 take a fraction of a millisecond each per step (dense LU, multiply, add); the
  // barriers, BeginStep/EndStep and timers left when their work is taken out take microseconds.
  // Measuring the real work instead (SolveGroup not replaced) would fail this by far.
  const RunnableModel big = RunnableModel::Compile(TinyScenario(2, 100, 100, 3), "big.yaml");
  const exec::Configuration c;
  const double real = RealStepSeconds(big, c, 10);
  const double overhead = MeasureStepOverhead(big, c, 50, 3);
  EXPECT_GT(overhead, 0.0);  // the step loop itself is timed, not skipped
  EXPECT_LT(overhead, real / 10.0) << "overhead " << overhead << " s, real step " << real << " s";
}

}  // namespace
}  // namespace gesim::tuning
