#include "gesim/distributed/level_cost_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gesim/distributed/level_assignment.h"

namespace gesim::distributed {

double Interconnect::MessageSeconds(double bytes) const {
  return latency_s + (bandwidth_bytes_per_s > 0.0 ? bytes / bandwidth_bytes_per_s : 0.0);
}

std::vector<LevelMessage> LevelMessages(const std::vector<exec::GroupNode>& groups,
                                        std::span<const int> owner) {
  if (owner.size() != groups.size()) {
    throw std::invalid_argument("LevelMessages: one owner per group expected");
  }
  // Successors' owners per group, from the predecessor lists.
  std::vector<std::vector<int>> to(groups.size());
  for (std::size_t s = 0; s < groups.size(); ++s) {
    for (const int p : groups[s].predecessors) {
      const auto pi = static_cast<std::size_t>(p);
      if (owner[s] != owner[pi]) to[pi].push_back(owner[s]);
    }
  }
  std::vector<LevelMessage> messages;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::sort(to[g].begin(), to[g].end());
    to[g].erase(std::unique(to[g].begin(), to[g].end()), to[g].end());
    for (const int r : to[g]) {
      messages.push_back({static_cast<int>(g), owner[g], r, groups[g].size});
    }
  }
  return messages;
}

LevelPrediction PredictLevels(const std::vector<exec::GroupNode>& groups,
                              std::span<const double> seconds, std::span<const int> owner,
                              int ranks, int explicit_threads, const Interconnect& interconnect) {
  if (seconds.size() != groups.size() || owner.size() != groups.size()) {
    throw std::invalid_argument("PredictLevels: one cost and one owner per group expected");
  }
  if (ranks < 1 || explicit_threads < 1) {
    throw std::invalid_argument("PredictLevels: ranks and threads must be >= 1");
  }
  for (const int r : owner) {
    if (r < 0 || r >= ranks) throw std::invalid_argument("PredictLevels: owner out of range");
  }
  int levels = 0;
  for (const auto& g : groups) levels = std::max(levels, g.level + 1);
  const std::vector<LevelMessage> messages = LevelMessages(groups, owner);

  LevelPrediction p;
  p.ranks = ranks;
  for (int level = 0; level < levels; ++level) {
    std::vector<double> all;
    std::vector<std::vector<double>> per_rank(static_cast<std::size_t>(ranks));
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].level != level) continue;
      all.push_back(seconds[g]);
      per_rank[static_cast<std::size_t>(owner[g])].push_back(seconds[g]);
    }
    p.local_step_s += Makespan(all, explicit_threads);
    double slowest = 0.0;
    for (const auto& costs : per_rank)
      slowest = std::max(slowest, Makespan(costs, explicit_threads));
    std::vector<double> busy(static_cast<std::size_t>(ranks), 0.0);
    for (const LevelMessage& m : messages) {
      if (groups[static_cast<std::size_t>(m.group)].level != level) continue;
      const double s = interconnect.MessageSeconds(8.0 * m.doubles);
      busy[static_cast<std::size_t>(m.from)] += s;
      busy[static_cast<std::size_t>(m.to)] += s;
    }
    const double talk = *std::max_element(busy.begin(), busy.end());
    p.distributed_step_s += slowest + talk;
    p.message_step_s += talk;
  }
  if (ranks > 1) {
    const double agreement = 2.0 * std::ceil(std::log2(ranks)) * interconnect.latency_s;
    p.distributed_step_s += agreement;
    p.message_step_s += agreement;
  }
  return p;
}

}  // namespace gesim::distributed
