// Execute's step loop must not allocate: this binary links gesim_allocation_counter and counts
// every allocation made by any thread between the end of the first step and the end of the
// last, from inside after_step: Prepare, Initialise, the team's creation and the first step's
// warm-up lie outside that window.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "gesim/core/allocation_counter.h"
#include "gesim/exec/executor.h"
#include "gesim/exec/mechanism_workload.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/mechanisms/mechanisms.h"

namespace gesim::exec {
namespace {

// Allocations during steps 2..steps of one Execute.
long StepLoopAllocations(const std::string& backend, int explicit_threads, int steps,
                         const std::map<std::string, std::string>& parameters = {}) {
  const kinematics::System system =
      kinematics::System::Compile(mechanisms::MakeMechanism("stewart", parameters));
  MechanismWorkload workload(system);
  ExecutionOptions o;
  o.configuration.explicit_threads = explicit_threads;
  o.configuration.backend = backend;
  o.allow_oversubscription = true;
  o.steps = steps;
  o.progress_interval = 0.0;
  long progress_calls = 0;
  o.progress = [&](int, int) { ++progress_calls; };  // called in the window: must not allocate
  long first = 0, last = 0;
  o.after_step = [&](int step) {
    if (step == 1) first = gesim::testing::AllocationCount();
    if (step == steps) last = gesim::testing::AllocationCount();
  };
  const ExecutionResult r = Execute(workload, o);
  EXPECT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.steps, steps);
  EXPECT_EQ(progress_calls, steps);
  return last - first;
}

TEST(ExecutorAllocation, CounterSeesAllocations) {
  const long before = gesim::testing::AllocationCount();
  std::string* s = new std::string(100, 'x');
  EXPECT_GE(gesim::testing::AllocationCount() - before, 1);
  delete s;
}

TEST(ExecutorAllocation, OneThreadStepsDoNotAllocate) {
  EXPECT_EQ(StepLoopAllocations("dense-small", 1, 100), 0);
}

TEST(ExecutorAllocation, TwoThreadStepsDoNotAllocate) {
  EXPECT_EQ(StepLoopAllocations("dense-small", 2, 100), 0);
}

TEST(ExecutorAllocation, SparseStepsDoNotAllocate) {
  if (linalg::BackendRegistry::Instance().Find("sparse-klu") == nullptr) {
    GTEST_SKIP() << "sparse-klu is not built";
  }
  EXPECT_EQ(StepLoopAllocations("sparse-klu", 2, 100), 0);
}

// The auto backend chooses inside Initialise (analyses, calibration, the losers freed): the
// steps then run on the chosen solver alone. The leg-driven platform's group of 102 is
// calibrated; the pose-driven one's groups are small.
TEST(ExecutorAllocation, AutoStepsDoNotAllocate) {
  EXPECT_EQ(StepLoopAllocations("auto", 1, 100), 0);
  EXPECT_EQ(StepLoopAllocations("auto", 1, 100, {{"drive", "legs"}}), 0);
}

}  // namespace
}  // namespace gesim::exec
