// What a run's summary reports beyond the simulation's own counters, gathered step by step
// without allocating: the most Newton iterations any step took per group, the largest
// constraint residual, and the failed steps.
#ifndef GESIM_OUTPUT_RUN_STATISTICS_H_
#define GESIM_OUTPUT_RUN_STATISTICS_H_

#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"

namespace gesim::output {

class RunStatistics {
 public:
  // Keeps the first `max_failures_kept` failures in full and counts the rest.
  explicit RunStatistics(const kinematics::System& system, int max_failures_kept = 1000);

  // After Initialise() and after every Step(). The constraint residual is measured on the
  // steps that succeeded (a failed step's residual is in its failure record).
  void Observe(const kinematics::Simulation& simulation, const kinematics::StepStatus& status);

  int observed() const { return observed_; }  // Initialise counts as one
  int max_iterations(int group) const { return max_iterations_[group]; }
  double max_constraint_residual() const { return max_residual_; }
  const std::vector<kinematics::StepStatus>& failures() const { return failures_; }
  long failure_count() const { return failure_count_; }

 private:
  std::vector<int> max_iterations_;
  std::vector<kinematics::StepStatus> failures_;
  std::size_t max_failures_kept_;
  long failure_count_ = 0;
  double max_residual_ = 0.0;
  int observed_ = 0;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_RUN_STATISTICS_H_
