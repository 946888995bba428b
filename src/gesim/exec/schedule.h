// Which explicit thread solves which group, level by level: the static schedule the executor
// follows every time step. Computed once before the run (it allocates), then read only.
//
// Rules: the groups of one DAG level are shared over the team; a group whose backend runs on a
// GPU is pinned to explicit thread d = its device (the k-th GPU group in DAG order gets device
// k mod G, so threads 0..G-1 each drive one GPU); the CPU groups of a level go to threads
// G..E-1 (to every thread when G = E), largest first onto the least-loaded thread, a group's
// load being size^3 (a dense factorisation's work). Equal groups are thus dealt round robin.
// The schedule depends only on its arguments, so every run of a configuration solves each group
// on the same thread.
#ifndef GESIM_EXEC_SCHEDULE_H_
#define GESIM_EXEC_SCHEDULE_H_

#include <span>
#include <vector>

#include "gesim/exec/workload.h"

namespace gesim::exec {

// The executor checks a workload's groups with model::CheckDag (model/group_resolution.h).
using model::CheckDag;

class Schedule {
 public:
  int levels() const { return levels_; }
  int explicit_threads() const { return threads_; }
  int gpus() const { return gpus_; }
  // The groups explicit thread `thread` solves on `level`, in the order it solves them.
  std::span<const int> GroupsOf(int level, int thread) const {
    const std::size_t slot = static_cast<std::size_t>(level) * threads_ + thread;
    return {order_.data() + begin_[slot], order_.data() + begin_[slot + 1]};
  }
  // The GPU of each group (-1: the group runs on the CPU).
  const std::vector<int>& devices() const { return device_; }
  // The explicit thread of each group.
  const std::vector<int>& threads() const { return thread_; }

 private:
  friend Schedule MakeSchedule(const std::vector<GroupNode>&, const std::vector<bool>&, int, int);
  int levels_ = 0;
  int threads_ = 1;
  int gpus_ = 0;
  std::vector<int> order_;  // group indices, by (level, thread)
  std::vector<int> begin_;  // levels * threads + 1 offsets into order_
  std::vector<int> device_;
  std::vector<int> thread_;
};

// The schedule of `groups` (checked with CheckDag) over `explicit_threads` threads of which the
// first `gpus` drive one GPU each; on_gpu[g] says whether group g's backend runs on a GPU.
// Throws ArgumentError for explicit_threads < 1, gpus outside 0..explicit_threads, or a GPU group
// when gpus = 0 (naming the group and its backend's device).
Schedule MakeSchedule(const std::vector<GroupNode>& groups, const std::vector<bool>& on_gpu,
                      int explicit_threads, int gpus);

}  // namespace gesim::exec

#endif  // GESIM_EXEC_SCHEDULE_H_
