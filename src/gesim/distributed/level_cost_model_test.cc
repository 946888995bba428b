#include "gesim/distributed/level_cost_model.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

namespace gesim::distributed {
namespace {

exec::GroupNode Node(int level, int size, std::vector<int> predecessors = {}) {
  exec::GroupNode g;
  g.name = "g";
  g.level = level;
  g.size = size;
  g.predecessors = std::move(predecessors);
  return g;
}

// T (level 0, n = 1000) feeding four subgroups (level 1, n = 500).
std::vector<exec::GroupNode> Star() {
  std::vector<exec::GroupNode> groups = {Node(0, 1000)};
  for (int k = 0; k < 4; ++k) groups.push_back(Node(1, 500, {0}));
  return groups;
}

TEST(LevelMessages, EachSolutionOnceToEachOtherOwnerOfASuccessor) {
  const auto groups = Star();
  // Owners 0 | 0 1 1 2: T goes to ranks 1 and 2 once each (rank 1 owns two successors).
  const std::vector<int> owner = {0, 0, 1, 1, 2};
  const std::vector<LevelMessage> m = LevelMessages(groups, owner);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].group, 0);
  EXPECT_EQ(m[0].from, 0);
  EXPECT_EQ(m[0].to, 1);
  EXPECT_EQ(m[0].doubles, 1000);
  EXPECT_EQ(m[1].to, 2);
  // Everything on one rank: nothing to send.
  EXPECT_TRUE(LevelMessages(groups, std::vector<int>(5, 0)).empty());
}

TEST(PredictLevels, TheClosedFormOfTheStar) {
  const auto groups = Star();
  const std::vector<double> seconds = {0.010, 0.004, 0.004, 0.004, 0.004};
  const std::vector<int> owner = {0, 0, 1, 0, 1};
  const Interconnect net{1e-5, 1e9};  // 10 us, 1 GB/s
  const LevelPrediction p = PredictLevels(groups, seconds, owner, 2, 1, net);
  // Local, one thread: 10 ms + 16 ms.
  EXPECT_DOUBLE_EQ(p.local_step_s, 0.026);
  // Two ranks: T alone (10 ms), then 8 ms each; T's 8000 bytes to rank 1 after level 0 (10 us +
  // 8 us, counted on both ranks, the max is one of them); the step's all-reduce 2 x 1 x 10 us.
  const double message = 1e-5 + 8000.0 / 1e9;
  EXPECT_NEAR(p.message_step_s, message + 2e-5, 1e-15);
  EXPECT_NEAR(p.distributed_step_s, 0.010 + 0.008 + message + 2e-5, 1e-15);
  EXPECT_NEAR(p.gain(), 0.026 / (0.018 + message + 2e-5), 1e-12);
  EXPECT_GT(p.gain(), 1.4);
}

TEST(PredictLevels, ThreadsInsideARankShareItsLevel) {
  const auto groups = Star();
  const std::vector<double> seconds = {0.010, 0.004, 0.004, 0.004, 0.004};
  // One rank of two threads: the four subgroups take two rounds (8 ms), nothing is sent.
  const LevelPrediction p =
      PredictLevels(groups, seconds, std::vector<int>(5, 0), 1, 2, Interconnect{1.0, 1.0});
  EXPECT_DOUBLE_EQ(p.local_step_s, 0.018);
  EXPECT_DOUBLE_EQ(p.distributed_step_s, 0.018);
  EXPECT_DOUBLE_EQ(p.message_step_s, 0.0);
  EXPECT_DOUBLE_EQ(p.gain(), 1.0);
}

TEST(PredictLevels, ASlowInterconnectKillsTheGain) {
  const auto groups = Star();
  // Tiny groups (2 us each) against a 50 us latency: the split cannot pay.
  const std::vector<double> seconds(5, 2e-6);
  const std::vector<int> owner = {0, 0, 1, 2, 3};
  const LevelPrediction p = PredictLevels(groups, seconds, owner, 4, 1, Interconnect{5e-5, 1e9});
  EXPECT_LT(p.gain(), 1.0 / kMinimumGain);
  EXPECT_GT(p.message_step_s, p.distributed_step_s - p.message_step_s);
}

TEST(PredictLevels, RefusesMismatchedInputs) {
  const auto groups = Star();
  const std::vector<double> seconds(5, 1.0);
  EXPECT_THROW(PredictLevels(groups, std::vector<double>(4, 1.0), std::vector<int>(5, 0), 1, 1, {}),
               std::invalid_argument);
  EXPECT_THROW(PredictLevels(groups, seconds, std::vector<int>(5, 2), 2, 1, {}),
               std::invalid_argument);
  EXPECT_THROW(PredictLevels(groups, seconds, std::vector<int>(5, 0), 1, 0, {}),
               std::invalid_argument);
}

TEST(Interconnect, AMessageIsLatencyPlusBytesOverBandwidth) {
  const Interconnect net{2e-6, 5e9};
  EXPECT_DOUBLE_EQ(net.MessageSeconds(0.0), 2e-6);
  EXPECT_DOUBLE_EQ(net.MessageSeconds(1e6), 2e-6 + 2e-4);
  const Interconnect same_node{0.0, std::numeric_limits<double>::infinity()};
  EXPECT_DOUBLE_EQ(same_node.MessageSeconds(1e9), 0.0);
}

}  // namespace
}  // namespace gesim::distributed
