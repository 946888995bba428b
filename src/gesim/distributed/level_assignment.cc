#include "gesim/distributed/level_assignment.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace gesim::distributed {

double PredictedGroupWork(int size, int sparsity, std::span<const Routine> routines,
                          int internal_iterations) {
  const double n = size;
  const double nonzeros = std::max(n, n * n * (100 - sparsity) / 100.0);
  double per_pass = 0.0;
  for (const Routine r : routines) {
    switch (r) {
      case Routine::kAssembly:
        per_pass += 2.0 * nonzeros;
        break;
      case Routine::kFactorisation:
        per_pass += 2.0 / 3.0 * n * n * n;
        break;
      case Routine::kSolve:
        per_pass += 2.0 * n * n;
        break;
      case Routine::kMultiply:
        per_pass += 2.0 * n * n * n;
        break;
      case Routine::kAdd:
        per_pass += 2.0 * n * n;
        break;
    }
  }
  // Every internal iteration assembles A, B and b before its routines (SyntheticRun::RunGroup).
  return std::max(1, internal_iterations) * (per_pass + 2.0 * nonzeros);
}

std::vector<int> AssignBalanced(std::span<const double> costs, int bins) {
  if (bins < 1) throw std::invalid_argument("AssignBalanced: bins must be >= 1");
  std::vector<int> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return costs[a] > costs[b]; });
  std::vector<double> load(static_cast<std::size_t>(bins), 0.0);
  std::vector<int> bin(costs.size(), 0);
  for (const int item : order) {
    // min_element returns the first of equal loads: the lower bin.
    const auto least = std::min_element(load.begin(), load.end());
    bin[static_cast<std::size_t>(item)] = static_cast<int>(least - load.begin());
    *least += costs[static_cast<std::size_t>(item)];
  }
  return bin;
}

double Makespan(std::span<const double> costs, int bins) {
  const std::vector<int> bin = AssignBalanced(costs, bins);
  std::vector<double> load(static_cast<std::size_t>(bins), 0.0);
  for (std::size_t i = 0; i < costs.size(); ++i) load[static_cast<std::size_t>(bin[i])] += costs[i];
  return costs.empty() ? 0.0 : *std::max_element(load.begin(), load.end());
}

std::vector<int> AssignGroupsToRanks(const std::vector<exec::GroupNode>& groups,
                                     std::span<const double> work, int ranks) {
  if (ranks < 1) throw std::invalid_argument("AssignGroupsToRanks: ranks must be >= 1");
  if (work.size() != groups.size()) {
    throw std::invalid_argument("AssignGroupsToRanks: one work value per group expected");
  }
  std::vector<int> owner(groups.size(), 0);
  int levels = 0;
  for (const auto& g : groups) levels = std::max(levels, g.level + 1);
  for (int level = 0; level < levels; ++level) {
    std::vector<int> members;
    std::vector<double> costs;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].level != level) continue;
      members.push_back(static_cast<int>(g));
      costs.push_back(work[g]);
    }
    const std::vector<int> bin = AssignBalanced(costs, ranks);
    for (std::size_t i = 0; i < members.size(); ++i) {
      owner[static_cast<std::size_t>(members[i])] = bin[i];
    }
  }
  return owner;
}

}  // namespace gesim::distributed
