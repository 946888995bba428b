#include "gesim/exec/schedule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::exec {
namespace {

GroupNode Node(const std::string& name, int size, std::vector<int> predecessors,
               const std::vector<GroupNode>& before) {
  GroupNode g;
  g.name = name;
  g.size = size;
  g.terminal = predecessors.empty();
  for (int p : predecessors) g.level = std::max(g.level, before[p].level + 1);
  g.predecessors = std::move(predecessors);
  return g;
}

// The Stewart platform's shape: a terminal group of 12 unknowns, six legs of 15 after it.
std::vector<GroupNode> Star(int legs, int leg_size = 15) {
  std::vector<GroupNode> g;
  g.push_back(Node("platform", 12, {}, g));
  for (int i = 1; i <= legs; ++i) g.push_back(Node("leg" + std::to_string(i), leg_size, {0}, g));
  return g;
}

std::vector<int> Groups(const Schedule& s, int level, int thread) {
  const auto span = s.GroupsOf(level, thread);
  return {span.begin(), span.end()};
}

// Every group exactly once, on its own level, on the thread threads() names.
void ExpectComplete(const Schedule& s, const std::vector<GroupNode>& groups) {
  std::vector<int> seen(groups.size(), 0);
  for (int level = 0; level < s.levels(); ++level) {
    for (int t = 0; t < s.explicit_threads(); ++t) {
      for (int g : s.GroupsOf(level, t)) {
        ++seen[g];
        EXPECT_EQ(groups[g].level, level) << groups[g].name;
        EXPECT_EQ(s.threads()[g], t) << groups[g].name;
      }
    }
  }
  for (std::size_t g = 0; g < groups.size(); ++g) EXPECT_EQ(seen[g], 1) << groups[g].name;
}

TEST(Schedule, StarOnTwoThreadsDealsTheLegsRoundRobin) {
  const auto groups = Star(6);
  const Schedule s = MakeSchedule(groups, std::vector<bool>(7, false), 2, 0);
  ExpectComplete(s, groups);
  ASSERT_EQ(s.levels(), 2);
  EXPECT_EQ(Groups(s, 0, 0), std::vector<int>{0});  // the terminal: one thread
  EXPECT_TRUE(Groups(s, 0, 1).empty());
  EXPECT_EQ(Groups(s, 1, 0), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(Groups(s, 1, 1), (std::vector<int>{2, 4, 6}));
  for (int d : s.devices()) EXPECT_EQ(d, -1);
}

TEST(Schedule, OneThreadSolvesEverythingInDagOrder) {
  const auto groups = Star(6);
  const Schedule s = MakeSchedule(groups, std::vector<bool>(7, false), 1, 0);
  ExpectComplete(s, groups);
  EXPECT_EQ(Groups(s, 1, 0), (std::vector<int>{1, 2, 3, 4, 5, 6}));
}

TEST(Schedule, ChainHasOneGroupPerLevel) {
  std::vector<GroupNode> g;
  for (int i = 0; i < 5; ++i) {
    g.push_back(Node("loop" + std::to_string(i), 4,
                     i == 0 ? std::vector<int>{} : std::vector<int>{i - 1}, g));
  }
  const Schedule s = MakeSchedule(g, std::vector<bool>(5, false), 3, 0);
  ExpectComplete(s, g);
  ASSERT_EQ(s.levels(), 5);
  for (int level = 0; level < 5; ++level) EXPECT_EQ(Groups(s, level, 0), std::vector<int>{level});
}

TEST(Schedule, UnequalGroupsAreBalancedByWork) {
  // One big group (work 8000) and four small ones (1000 each) on two threads: the big one
  // alone on one thread, the four small ones on the other (a round robin would put the big
  // one with two small ones).
  std::vector<GroupNode> g;
  g.push_back(Node("T", 5, {}, g));
  g.push_back(Node("a", 10, {0}, g));
  g.push_back(Node("big", 20, {0}, g));
  g.push_back(Node("b", 10, {0}, g));
  g.push_back(Node("c", 10, {0}, g));
  g.push_back(Node("d", 10, {0}, g));
  const Schedule s = MakeSchedule(g, std::vector<bool>(6, false), 2, 0);
  ExpectComplete(s, g);
  EXPECT_EQ(Groups(s, 1, 0), std::vector<int>{2});
  EXPECT_EQ(Groups(s, 1, 1), (std::vector<int>{1, 3, 4, 5}));
}

TEST(Schedule, GpuGroupsArePinnedToTheFirstThreadsAndCpuGroupsGoElsewhere) {
  // Legs 1, 3, 5 on a GPU backend, the platform and legs 2, 4, 6 on the CPU; E = 4, G = 2.
  const auto groups = Star(6);
  std::vector<bool> on_gpu = {false, true, false, true, false, true, false};
  const Schedule s = MakeSchedule(groups, on_gpu, 4, 2);
  ExpectComplete(s, groups);
  EXPECT_EQ(s.devices(), (std::vector<int>{-1, 0, -1, 1, -1, 0, -1}));
  // Device id = thread index.
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (on_gpu[g]) {
      EXPECT_EQ(s.threads()[g], s.devices()[g]) << g;
    } else {
      EXPECT_GE(s.threads()[g], 2) << g;  // never on a GPU thread
    }
  }
  EXPECT_EQ(Groups(s, 0, 2), std::vector<int>{0});  // the terminal on the first CPU thread
  EXPECT_EQ(Groups(s, 1, 0), (std::vector<int>{1, 5}));
  EXPECT_EQ(Groups(s, 1, 1), std::vector<int>{3});
  EXPECT_EQ(Groups(s, 1, 2), (std::vector<int>{2, 6}));
  EXPECT_EQ(Groups(s, 1, 3), std::vector<int>{4});
}

TEST(Schedule, WhenTheGpusTakeEveryThreadCpuGroupsShareThem) {
  const auto groups = Star(3);
  const std::vector<bool> on_gpu = {false, true, true, false};
  const Schedule s = MakeSchedule(groups, on_gpu, 2, 2);
  ExpectComplete(s, groups);
  EXPECT_EQ(s.devices(), (std::vector<int>{-1, 0, 1, -1}));
}

TEST(Schedule, GpuGroupsWithoutGpusAndGpusWithoutThreadsAreRefused) {
  const auto groups = Star(2);
  EXPECT_THROW(MakeSchedule(groups, {false, true, false}, 2, 0), ArgumentError);
  EXPECT_THROW(MakeSchedule(groups, {false, false, false}, 1, 2), ArgumentError);
  EXPECT_THROW(MakeSchedule(groups, {false, false, false}, 0, 0), ArgumentError);
  EXPECT_THROW(MakeSchedule(groups, {false, false}, 2, 0), ArgumentError);
}

std::string DagRefusal(const std::vector<GroupNode>& groups) {
  try {
    CheckDag(groups);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(Schedule, CheckDagRefusesCyclesMissingGroupsAndWrongLevels) {
  EXPECT_EQ(DagRefusal(Star(3)), "");
  {
    auto g = Star(3);
    g[1].predecessors = {2};  // leg1 after leg2, which is after it: a cycle
    g[1].line = 17;
    const std::string why = DagRefusal(g);
    EXPECT_NE(why.find("leg1"), std::string::npos) << why;
    EXPECT_NE(why.find("cycle"), std::string::npos) << why;
  }
  {
    auto g = Star(3);
    g[2].predecessors = {9};
    EXPECT_NE(DagRefusal(g).find("missing"), std::string::npos);
  }
  {
    auto g = Star(3);
    g[2].predecessors = {-1};
    EXPECT_NE(DagRefusal(g), "");
  }
  {
    auto g = Star(3);
    g[3].level = 2;
    EXPECT_NE(DagRefusal(g).find("level"), std::string::npos);
  }
  {
    auto g = Star(3);
    g[0].terminal = false;
    EXPECT_NE(DagRefusal(g).find("terminal"), std::string::npos);
  }
  {
    auto g = Star(3);
    g[3].name = "leg1";
    EXPECT_NE(DagRefusal(g).find("two groups"), std::string::npos);
  }
  {
    auto g = Star(3);
    g[3].predecessors = {0, 0};
    EXPECT_NE(DagRefusal(g).find("twice"), std::string::npos);
  }
  // The model line is carried.
  auto g = Star(3);
  g[1].predecessors = {2};
  g[1].line = 17;
  try {
    CheckDag(g);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_EQ(e.line(), 17);
    EXPECT_EQ(e.element(), "leg1");
  }
}

TEST(Schedule, DiamondLevels) {
  // T -> a, b -> c (c after both): three levels, a and b shared over two threads.
  std::vector<GroupNode> g;
  g.push_back(Node("T", 3, {}, g));
  g.push_back(Node("a", 3, {0}, g));
  g.push_back(Node("b", 3, {0}, g));
  g.push_back(Node("c", 3, {1, 2}, g));
  const Schedule s = MakeSchedule(g, std::vector<bool>(4, false), 2, 0);
  ExpectComplete(s, g);
  ASSERT_EQ(s.levels(), 3);
  EXPECT_EQ(Groups(s, 1, 0), std::vector<int>{1});
  EXPECT_EQ(Groups(s, 1, 1), std::vector<int>{2});
  EXPECT_EQ(Groups(s, 2, 0), std::vector<int>{3});
}

}  // namespace
}  // namespace gesim::exec
