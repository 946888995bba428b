#include "gesim/exec/schedule.h"

#include <algorithm>
#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::exec {

Schedule MakeSchedule(const std::vector<GroupNode>& groups, const std::vector<bool>& on_gpu,
                      int explicit_threads, int gpus) {
  CheckDag(groups);
  if (explicit_threads < 1) throw ArgumentError("the schedule needs at least one explicit thread");
  if (gpus < 0 || gpus > explicit_threads) {
    throw ArgumentError("gpus = " + std::to_string(gpus) + " needs E >= gpus (E = " +
                        std::to_string(explicit_threads) + "): each GPU is driven by one thread");
  }
  const int n = static_cast<int>(groups.size());
  if (static_cast<int>(on_gpu.size()) != n) {
    throw ArgumentError("the schedule needs one device flag per group");
  }
  Schedule s;
  s.threads_ = explicit_threads;
  s.gpus_ = gpus;
  s.device_.assign(n, -1);
  s.thread_.assign(n, 0);
  for (const GroupNode& g : groups) s.levels_ = std::max(s.levels_, g.level + 1);

  int next_device = 0;
  for (int g = 0; g < n; ++g) {
    if (!on_gpu[g]) continue;
    if (gpus == 0) {
      throw ArgumentError("group '" + groups[g].name +
                          "' has a GPU backend but the configuration has gpus = 0; set gpus >= 1 "
                          "or choose a CPU backend for it");
    }
    s.device_[g] = next_device;
    s.thread_[g] = next_device;  // device id = thread index
    next_device = (next_device + 1) % gpus;
  }

  // The CPU threads: G..E-1, or every thread when the GPUs take them all.
  const int first_cpu = gpus < explicit_threads ? gpus : 0;
  std::vector<double> load(explicit_threads);
  std::vector<int> level_groups;
  for (int level = 0; level < s.levels_; ++level) {
    std::fill(load.begin(), load.end(), 0.0);
    level_groups.clear();
    for (int g = 0; g < n; ++g) {
      if (groups[g].level != level) continue;
      const double size = std::max(1, groups[g].size);
      if (on_gpu[g]) {
        load[s.thread_[g]] += size * size * size;
      } else {
        level_groups.push_back(g);
      }
    }
    // Largest first (stable: DAG order among equals), each onto the least-loaded thread.
    std::stable_sort(level_groups.begin(), level_groups.end(),
                     [&](int a, int b) { return groups[a].size > groups[b].size; });
    for (int g : level_groups) {
      int best = first_cpu;
      for (int t = first_cpu + 1; t < explicit_threads; ++t) {
        if (load[t] < load[best]) best = t;
      }
      const double size = std::max(1, groups[g].size);
      load[best] += size * size * size;
      s.thread_[g] = best;
    }
  }

  // Flatten by (level, thread), each thread's groups in DAG order.
  s.begin_.assign(static_cast<std::size_t>(s.levels_) * explicit_threads + 1, 0);
  for (int g = 0; g < n; ++g) {
    ++s.begin_[static_cast<std::size_t>(groups[g].level) * explicit_threads + s.thread_[g] + 1];
  }
  for (std::size_t k = 1; k < s.begin_.size(); ++k) s.begin_[k] += s.begin_[k - 1];
  s.order_.assign(n, -1);
  std::vector<int> fill(s.begin_.begin(), s.begin_.end() - 1);
  for (int g = 0; g < n; ++g) {
    s.order_[fill[static_cast<std::size_t>(groups[g].level) * explicit_threads + s.thread_[g]]++] =
        g;
  }
  return s;
}

}  // namespace gesim::exec
