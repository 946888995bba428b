#include "gesim/output/trajectory_sampling.h"

#include <string>

#include "gesim/core/error.h"

namespace gesim::output {

TrajectorySampling::TrajectorySampling(int steps, int every) : steps_(steps), every_(every) {
  if (every < 1)
    throw Error("TrajectorySampling: every must be >= 1, not " + std::to_string(every));
  if (steps < 0) throw Error("TrajectorySampling: negative step count");
}

int TrajectorySampling::KeptRows() const {
  return 1 + steps_ / every_ + (steps_ % every_ != 0 ? 1 : 0);
}

}  // namespace gesim::output
