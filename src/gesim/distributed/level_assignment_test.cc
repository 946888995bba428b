#include "gesim/distributed/level_assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace gesim::distributed {
namespace {

exec::GroupNode Node(int level, int size, std::vector<int> predecessors = {}) {
  exec::GroupNode g;
  g.name = "g";
  g.level = level;
  g.size = size;
  g.terminal = predecessors.empty();
  g.predecessors = std::move(predecessors);
  return g;
}

TEST(PredictedGroupWork, IsTheClosedFormFlopCount) {
  const std::vector<Routine> solve = {Routine::kFactorisation, Routine::kSolve};
  // n = 30, dense: an LU 2/3 n^3 = 18000, a solve 2 n^2 = 1800, the step's assembly of A and B
  // 2 n^2 = 1800.
  EXPECT_DOUBLE_EQ(PredictedGroupWork(30, 0, solve, 1), 18000.0 + 1800.0 + 1800.0);
  // Two internal iterations cost twice one; 50 % zeros halve the assembly only.
  EXPECT_DOUBLE_EQ(PredictedGroupWork(30, 50, solve, 2), 2.0 * (18000.0 + 1800.0 + 900.0));
  const std::vector<Routine> dense = {Routine::kMultiply, Routine::kAdd};
  EXPECT_DOUBLE_EQ(PredictedGroupWork(10, 0, dense, 1), 2000.0 + 200.0 + 200.0);
  // The cubic term rules: doubling n multiplies the work by almost 8.
  const double ratio =
      PredictedGroupWork(2000, 0, solve, 1) / PredictedGroupWork(1000, 0, solve, 1);
  EXPECT_GT(ratio, 7.9);
  EXPECT_LT(ratio, 8.0);
}

TEST(AssignBalanced, LargestFirstOntoTheLeastLoaded) {
  // 5, 4, 3, 3, 2, 1 onto 2 bins: 5 -> 0, 4 -> 1, 3 -> 1 (4 < 5), 3 -> 0 (5 < 7), 2 -> 1
  // (7 < 8), 1 -> 0 (8 < 9); the first 3 is item 0, the second item 5.
  const std::vector<double> costs = {3, 5, 1, 4, 2, 3};
  const std::vector<int> bin = AssignBalanced(costs, 2);
  EXPECT_EQ(bin, (std::vector<int>{1, 0, 0, 1, 1, 0}));
  EXPECT_DOUBLE_EQ(Makespan(costs, 2), 9.0);
  // The total is 18: two bins of 9 are the best possible, and greedy found them.
  EXPECT_DOUBLE_EQ(Makespan(costs, 1), 18.0);
  EXPECT_DOUBLE_EQ(Makespan(costs, 6), 5.0);
  EXPECT_DOUBLE_EQ(Makespan({}, 3), 0.0);
  EXPECT_THROW(AssignBalanced(costs, 0), std::invalid_argument);
}

TEST(AssignBalanced, EqualItemsGoRoundRobin) {
  const std::vector<double> costs(7, 1.0);
  EXPECT_EQ(AssignBalanced(costs, 3), (std::vector<int>{0, 1, 2, 0, 1, 2, 0}));
}

// A terminal group and 10 subgroups of mixed sizes, as a synthetic scenario's DAG.
std::vector<exec::GroupNode> Dag() {
  std::vector<exec::GroupNode> groups = {Node(0, 400)};
  const int sizes[] = {100, 300, 200, 200, 50, 300, 100, 250, 150, 100};
  for (int s : sizes) groups.push_back(Node(1, s, {0}));
  return groups;
}

std::vector<double> Work(const std::vector<exec::GroupNode>& groups) {
  std::vector<double> work;
  for (const auto& g : groups) {
    work.push_back(PredictedGroupWork(g.size, 0, std::vector<Routine>{Routine::kFactorisation}, 1));
  }
  return work;
}

TEST(AssignGroupsToRanks, EveryGroupOnceOnARankAndTheSameEveryTime) {
  const auto groups = Dag();
  const auto work = Work(groups);
  for (int ranks : {1, 2, 3, 4, 16}) {
    const std::vector<int> owner = AssignGroupsToRanks(groups, work, ranks);
    ASSERT_EQ(owner.size(), groups.size());
    for (int r : owner) {
      EXPECT_GE(r, 0);
      EXPECT_LT(r, ranks);
    }
    EXPECT_EQ(AssignGroupsToRanks(groups, work, ranks), owner);  // deterministic
  }
  // One rank owns everything; the level of one group goes to rank 0.
  EXPECT_EQ(AssignGroupsToRanks(groups, work, 1), std::vector<int>(groups.size(), 0));
  EXPECT_EQ(AssignGroupsToRanks(groups, work, 3)[0], 0);
  EXPECT_THROW(AssignGroupsToRanks(groups, work, 0), std::invalid_argument);
  EXPECT_THROW(AssignGroupsToRanks(groups, std::vector<double>(3), 2), std::invalid_argument);
}

TEST(AssignGroupsToRanks, BalancesEachLevelByWorkWithinTheLargestGroup) {
  const auto groups = Dag();
  const auto work = Work(groups);
  const int ranks = 3;
  const std::vector<int> owner = AssignGroupsToRanks(groups, work, ranks);
  std::vector<double> load(ranks, 0.0);
  double largest = 0.0, total = 0.0;
  for (std::size_t g = 1; g < groups.size(); ++g) {
    load[owner[g]] += work[g];
    largest = std::max(largest, work[g]);
    total += work[g];
  }
  // Largest-first greedy: no rank exceeds the mean by more than one group's work (Graham's
  // bound), and every rank gets some of the ten groups.
  for (double l : load) {
    EXPECT_GT(l, 0.0);
    EXPECT_LE(l, total / ranks + largest);
  }
  // The two 300s (the largest after the terminal group) go to different ranks.
  EXPECT_NE(owner[2], owner[6]);
}

}  // namespace
}  // namespace gesim::distributed
