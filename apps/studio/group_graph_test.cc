#include "group_graph.h"

#include <gtest/gtest.h>

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::studio {
namespace {

TEST(GroupGraph, StewartIsAPlatformWithSixLegs) {
  const model::Model m = mechanisms::MakeMechanism("stewart");
  const GroupGraph g = GroupGraphOf(m);
  ASSERT_EQ(g.nodes.size(), 7u);
  EXPECT_EQ(g.edges.size(), 6u);
  // Every group is square: as many scalar coordinates as scalar equations (the paper's
  // dimT = 12, dimSG = 15).
  for (const auto& n : g.nodes) EXPECT_EQ(n.coordinates, n.equation_count) << n.name;
  const int platform = g.Find("platform");
  ASSERT_GE(platform, 0);
  EXPECT_EQ(g.nodes[platform].coordinates, 12);
  EXPECT_EQ(g.nodes[g.Find("leg1")].coordinates, 15);
  EXPECT_EQ(GroupOfElement(m, "B1"), "leg1");
  EXPECT_EQ(GroupOfElement(m, "platform"), "platform");
  EXPECT_EQ(GroupOfElement(m, "no-such-element"), "");
}

TEST(GroupGraph, AScenarioWithoutGroupsIsTheDefaultDag) {
  synthetic::ScenarioParameters p;
  p.scenario.num_sg = 4;
  p.scenario.dim_t = 20;
  p.scenario.dim_sg = 30;
  const model::Model m = synthetic::MakeScenarioModel(p);
  const GroupGraph g = GroupGraphOf(m);
  ASSERT_EQ(g.nodes.size(), 5u);
  EXPECT_EQ(g.nodes[0].size, 20);
  EXPECT_EQ(g.nodes[4].name, "SG4");
  EXPECT_EQ(g.nodes[4].size, 30);
  EXPECT_EQ(g.edges.size(), 4u);
}

}  // namespace
}  // namespace gesim::studio

namespace gesim::studio {
namespace {

TEST(GroupGraph, AMechanismWithoutGroupsIsItsAutomaticDecomposition) {
  model::Model m = mechanisms::MakeMechanism("four-bar");
  m.groups.clear();
  m.connections.clear();
  const GroupGraph g = GroupGraphOf(m);
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[0].name, "B");
  EXPECT_EQ(g.nodes[1].name, "C");
  EXPECT_TRUE(g.nodes[0].implicit);
  EXPECT_EQ(g.nodes[1].coordinates, 2);
  EXPECT_EQ(g.nodes[1].equation_count, 2);
  EXPECT_EQ(g.edges, (std::vector<std::pair<int, int>>{{0, 1}}));
  // One that does not decompose (no driver yet: C and B undetermined) is one global group.
  m.drivers.clear();
  const GroupGraph global = GroupGraphOf(m);
  ASSERT_EQ(global.nodes.size(), 1u);
  EXPECT_EQ(global.nodes[0].name, "global");
  EXPECT_TRUE(global.nodes[0].implicit);
}

}  // namespace
}  // namespace gesim::studio

namespace gesim::studio {
namespace {

TEST(GroupGraph, NodesKeepTheFileOrderWithResolvedLevelsAndSizes) {
  // Written after its predecessor's successor: the drawn nodes keep the file's order, their
  // predecessors index those nodes, and a size 0 becomes dimT or dimSG by the resolved DAG.
  synthetic::ScenarioParameters p;
  p.scenario.dim_t = 20;
  p.scenario.dim_sg = 30;
  model::Model m = synthetic::MakeScenarioModel(p);
  m.groups.clear();
  m.connections.clear();
  for (const char* name : {"late", "first", "middle"}) {
    model::Group g;
    g.name = name;
    m.groups.push_back(g);
  }
  m.connections = {{"first", "middle", {}}, {"middle", "late", {}}, {"first", "middle", {}}};
  const GroupGraph g = GroupGraphOf(m);
  ASSERT_EQ(g.nodes.size(), 3u);
  EXPECT_EQ(g.nodes[0].name, "late");
  EXPECT_EQ(g.nodes[0].level, 2);
  EXPECT_EQ(g.nodes[0].predecessors, std::vector<int>{2});
  EXPECT_EQ(g.nodes[0].size, 30);
  EXPECT_TRUE(g.nodes[1].terminal);
  EXPECT_EQ(g.nodes[1].size, 20);
  EXPECT_FALSE(g.nodes[1].implicit);
  EXPECT_EQ(g.edges, (std::vector<std::pair<int, int>>{{1, 2}, {2, 0}}));  // the repeat once
}

}  // namespace
}  // namespace gesim::studio
