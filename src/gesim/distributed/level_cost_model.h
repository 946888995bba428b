// When distributed levels pay (docs/scaling.md, "Distributed levels"): one time step's predicted
// time on one rank against K ranks, from each group's measured seconds per step, the ranks'
// ownership (level_assignment.h) and the interconnect's latency and bandwidth (interconnect.h).
//
//   local       = sum over levels of Makespan(level's groups, E)
//   distributed = sum over levels of [ max over ranks r of Makespan(r's groups of the level, E)
//                                      + max over ranks r of messages(r, level) ]
//                 + 2 ceil(log2 K) latency                       (the step's agreement on failure)
//   messages(r, level) = sum over the solution vectors r sends or receives after the level of
//                        (latency + 8 n / bandwidth)
//
// A group's solution vector (n doubles) goes once to every other rank that owns one of its
// successors. The model assumes each rank has its own E x I cores; ranks sharing one machine's
// cores run slower than it says.
#ifndef GESIM_DISTRIBUTED_LEVEL_COST_MODEL_H_
#define GESIM_DISTRIBUTED_LEVEL_COST_MODEL_H_

#include <span>
#include <vector>

#include "gesim/exec/workload.h"

namespace gesim::distributed {

// Point-to-point costs between two ranks: a message of b bytes takes latency + b / bandwidth.
struct Interconnect {
  double latency_s = 0.0;
  double bandwidth_bytes_per_s = 0.0;  // > 0
  double MessageSeconds(double bytes) const;
};

// One solution vector sent after a group's level: from the owner of `group` to rank `to`.
struct LevelMessage {
  int group = 0;
  int from = 0;
  int to = 0;
  int doubles = 0;  // the group's size
};

// Every message of one time step, in group order then ascending destination: each group's
// solution to each distinct other rank owning one of its successors.
std::vector<LevelMessage> LevelMessages(const std::vector<exec::GroupNode>& groups,
                                        std::span<const int> owner);

struct LevelPrediction {
  int ranks = 1;
  double local_step_s = 0.0;        // on one rank
  double distributed_step_s = 0.0;  // on `ranks` ranks, messages included
  double message_step_s = 0.0;      // the messages' part of distributed_step_s
  double gain() const { return distributed_step_s > 0.0 ? local_step_s / distributed_step_s : 0.0; }
};

// The prediction above for `groups` with seconds per step `seconds[g]` on one explicit thread
// of I implicit ones, owned as `owner` over `ranks` ranks of `explicit_threads` threads each.
// Throws std::invalid_argument for vectors of the wrong length, ranks or threads below 1, or an
// owner outside 0..ranks-1.
LevelPrediction PredictLevels(const std::vector<exec::GroupNode>& groups,
                              std::span<const double> seconds, std::span<const int> owner,
                              int ranks, int explicit_threads, const Interconnect& interconnect);

// Distributed levels pay when the predicted gain exceeds this: below it the messages and the
// noise of the measurement eat what the split saves.
inline constexpr double kMinimumGain = 1.1;

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_LEVEL_COST_MODEL_H_
