#include "gesim/output/run_statistics.h"

#include <algorithm>
#include <cmath>

namespace gesim::output {

RunStatistics::RunStatistics(const kinematics::System& system, int max_failures_kept)
    : max_iterations_(system.groups().size(), 0),
      max_failures_kept_(static_cast<std::size_t>(std::max(0, max_failures_kept))) {
  failures_.reserve(max_failures_kept_);  // so that Observe never allocates
}

void RunStatistics::Observe(const kinematics::Simulation& simulation,
                            const kinematics::StepStatus& status) {
  ++observed_;
  const auto& stats = simulation.group_stats();
  const std::size_t groups = std::min(stats.size(), max_iterations_.size());
  for (std::size_t g = 0; g < groups; ++g) {
    max_iterations_[g] = std::max(max_iterations_[g], stats[g].last_iterations);
  }
  if (status.ok()) {
    const double residual = simulation.ConstraintResidual();
    // A NaN must not hide behind max(): it is the largest residual there is.
    if (!(residual <= max_residual_)) max_residual_ = std::isnan(residual) ? INFINITY : residual;
  } else {
    ++failure_count_;
    if (failures_.size() < max_failures_kept_) failures_.push_back(status);
  }
}

}  // namespace gesim::output
