#include "gesim/model/group_resolution.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gesim/core/error.h"

namespace gesim::model {
namespace {

Group MakeGroup(const std::string& name, int line, int size = 0, int sparsity = -1) {
  Group g;
  g.name = name;
  g.size = size;
  g.sparsity = sparsity;
  g.where.line = line;
  return g;
}

Connection Connect(const std::string& from, const std::string& to, int line) {
  Connection c;
  c.from = from;
  c.to = to;
  c.where.line = line;
  return c;
}

Model ScenarioModel(int num_sg = 3) {
  Model m;
  m.name = "paper";
  Scenario s;
  s.num_sg = num_sg;
  s.dim_t = 12;
  s.dim_sg = 15;
  s.sparsity = 70;
  s.where.line = 4;
  m.scenario = s;
  return m;
}

// A diamond written bottom-up: D after B and C, both after A; E alone.
Model Diamond(Model m = Model()) {
  m.groups = {MakeGroup("D", 10, 40), MakeGroup("B", 11), MakeGroup("C", 12, 0, 20),
              MakeGroup("A", 13), MakeGroup("E", 14, 7, 0)};
  m.connections = {Connect("B", "D", 20), Connect("C", "D", 21), Connect("A", "B", 22),
                   Connect("A", "C", 23)};
  return m;
}

std::vector<std::string> Names(const GroupResolution& r) {
  std::vector<std::string> names;
  for (const ResolvedGroup& g : r.groups) names.push_back(g.name);
  return names;
}

const ResolvedGroup& Named(const GroupResolution& r, const std::string& name) {
  for (const ResolvedGroup& g : r.groups) {
    if (g.name == name) return g;
  }
  ADD_FAILURE() << "no group " << name;
  return r.groups.front();
}

TEST(GroupResolution, DiamondLevelsAndPredecessors) {
  const GroupResolution r = ResolveGroups(Diamond());
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.problems.empty());
  // By level; within a level as Kahn's queue made them ready.
  EXPECT_EQ(Names(r), (std::vector<std::string>{"A", "E", "B", "C", "D"}));
  EXPECT_EQ(Named(r, "A").level, 0);
  EXPECT_EQ(Named(r, "E").level, 0);
  EXPECT_EQ(Named(r, "B").level, 1);
  EXPECT_EQ(Named(r, "C").level, 1);
  EXPECT_EQ(Named(r, "D").level, 2);
  EXPECT_TRUE(Named(r, "A").terminal);
  EXPECT_FALSE(Named(r, "D").terminal);
  EXPECT_EQ(Named(r, "D").predecessors, (std::vector<int>{2, 3}));  // B and C
  EXPECT_EQ(Named(r, "D").line, 10);
  for (size_t i = 0; i < r.groups.size(); ++i) {
    for (int p : r.groups[i].predecessors) EXPECT_LT(p, static_cast<int>(i));
    // source and position are inverse permutations.
    EXPECT_EQ(r.position[r.source[i]], static_cast<int>(i));
    EXPECT_EQ(r.definitions[r.source[i]].name, r.groups[i].name);
    EXPECT_FALSE(r.groups[i].implicit);
  }
  EXPECT_NO_THROW(CheckDag(r.groups));
  EXPECT_NO_THROW(CheckDag(ResolveGroups(Diamond(), GroupOrder::kWritten).groups));
}

TEST(GroupResolution, WrittenOrderTakesTheReadyGroupWrittenFirst) {
  const GroupResolution r = ResolveGroups(Diamond(), GroupOrder::kWritten);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(Names(r), (std::vector<std::string>{"A", "B", "C", "D", "E"}));
  EXPECT_EQ(r.groups[3].predecessors, (std::vector<int>{1, 2}));
  EXPECT_EQ(r.groups[3].level, 2);
}

TEST(GroupResolution, ScenarioSizesFollowTerminalAndDefaults) {
  const GroupResolution r = ResolveGroups(Diamond(ScenarioModel()));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(Named(r, "A").size, 12);      // terminal, size 0: dimT
  EXPECT_EQ(Named(r, "B").size, 15);      // size 0 after A: dimSG
  EXPECT_EQ(Named(r, "B").sparsity, 70);  // -1: the scenario's
  EXPECT_EQ(Named(r, "C").sparsity, 20);
  EXPECT_EQ(Named(r, "D").size, 40);
  EXPECT_EQ(Named(r, "E").sparsity, 0);
  // A mechanism's groups carry no matrix sizes of their own.
  EXPECT_EQ(Named(ResolveGroups(Diamond()), "A").size, 0);
}

TEST(GroupResolution, ScenarioDefaultDagIsTerminalThenStructuralGroups) {
  const GroupResolution r = ResolveGroups(ScenarioModel(3));
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(Names(r), (std::vector<std::string>{"T", "SG1", "SG2", "SG3"}));
  EXPECT_TRUE(r.groups[0].terminal);
  EXPECT_EQ(r.groups[0].level, 0);
  EXPECT_EQ(r.groups[0].size, 12);
  EXPECT_EQ(r.groups[0].sparsity, 70);
  for (int g = 1; g <= 3; ++g) {
    EXPECT_FALSE(r.groups[g].terminal);
    EXPECT_EQ(r.groups[g].level, 1);
    EXPECT_EQ(r.groups[g].size, 15);
    EXPECT_EQ(r.groups[g].predecessors, std::vector<int>{0});
    EXPECT_EQ(r.groups[g].line, 4);  // the scenario's
    EXPECT_TRUE(r.groups[g].implicit);
  }
  // The default DAG as the format writes it: sizes 0 and sparsity -1 keep following the
  // scenario, one connection per structural group.
  const GroupList list = EffectiveGroups(ScenarioModel(3));
  EXPECT_TRUE(list.implicit);
  ASSERT_EQ(list.connections.size(), 3u);
  EXPECT_EQ(list.connections[2].from, "T");
  EXPECT_EQ(list.connections[2].to, "SG3");
  EXPECT_EQ(list.groups[1].size, 0);
  EXPECT_EQ(list.groups[1].sparsity, -1);
  EXPECT_EQ(ResolveGroups(ScenarioModel(0)).groups.size(), 1u);
}

TEST(GroupResolution, MechanismWithoutGroupsIsOneGlobalGroup) {
  Model m;
  m.points = {{"O", {}, true, {}}, {"A", {}, false, {}}, {"B", {}, false, {}}};
  m.vectors = {{"u", {}, false, {}}};
  Constraint c;
  c.name = "bar";
  m.constraints = {c};
  Driver d;
  d.name = "phi";
  m.drivers = {d};
  const GroupResolution r = ResolveGroups(m);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.groups.size(), 1u);
  EXPECT_EQ(r.groups[0].name, "global");
  EXPECT_TRUE(r.groups[0].terminal);
  EXPECT_TRUE(r.groups[0].implicit);
  EXPECT_EQ(r.definitions[0].unknowns, (std::vector<std::string>{"A", "B", "u"}));
  EXPECT_EQ(r.definitions[0].equations, (std::vector<std::string>{"bar", "phi"}));
}

TEST(GroupResolution, CycleNamesItsGroupsFromTheFirstWritten) {
  Model m;
  m.groups = {MakeGroup("T", 5), MakeGroup("A", 6), MakeGroup("B", 7), MakeGroup("C", 8)};
  m.connections = {Connect("T", "A", 10), Connect("B", "C", 11), Connect("C", "A", 12),
                   Connect("A", "B", 13)};
  const GroupResolution r = ResolveGroups(m);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1u);
  const GroupProblem& p = r.problems[0];
  EXPECT_EQ(p.kind, GroupProblem::Kind::kCycle);
  EXPECT_EQ(p.cycle, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(p.group, 1);
  EXPECT_EQ(p.connection, 3);  // the last connection written on the cycle
  EXPECT_EQ(p.diagnostic.line, 13);
  EXPECT_EQ(p.diagnostic.element, "A");
  EXPECT_EQ(p.diagnostic.message, "the connections form a cycle: A -> B -> C -> A");
  // Every group is still there, the ones on the cycle after the one that could be ordered.
  EXPECT_EQ(Names(r), (std::vector<std::string>{"T", "A", "B", "C"}));
  EXPECT_THROW(CheckDag(r.groups), ModelError);  // A after C, which comes later
}

TEST(GroupResolution, SelfLoopIsACycleOfOne) {
  Model m;
  m.groups = {MakeGroup("T", 5), MakeGroup("A", 6)};
  m.connections = {Connect("A", "A", 9)};
  const GroupResolution r = ResolveGroups(m);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].cycle, std::vector<int>{1});
  EXPECT_EQ(r.problems[0].diagnostic.message, "the connections form a cycle: A -> A");
  EXPECT_EQ(r.problems[0].diagnostic.line, 9);
}

TEST(GroupResolution, NamesAndConnectionsProblems) {
  Model m;
  m.groups = {MakeGroup("T", 5), MakeGroup("", 6), MakeGroup("T", 7), MakeGroup("A", 8)};
  m.connections = {Connect("T", "Z", 10), Connect("T", "A", 11), Connect("T", "A", 12)};
  const GroupResolution r = ResolveGroups(m);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 4u);
  EXPECT_EQ(r.problems[0].kind, GroupProblem::Kind::kNoName);
  EXPECT_EQ(r.problems[0].group, 1);
  EXPECT_EQ(r.problems[1].kind, GroupProblem::Kind::kDuplicateName);
  EXPECT_EQ(r.problems[1].group, 2);
  EXPECT_EQ(r.problems[1].first, 0);
  EXPECT_EQ(r.problems[1].diagnostic.message, "duplicate group name (first defined at line 5)");
  EXPECT_EQ(r.problems[2].kind, GroupProblem::Kind::kUnknownGroup);
  EXPECT_EQ(r.problems[2].name, "Z");
  EXPECT_EQ(r.problems[2].diagnostic.message, "the connection's 'to' names an unknown group 'Z'");
  EXPECT_EQ(r.problems[3].kind, GroupProblem::Kind::kRepeatedConnection);
  EXPECT_EQ(r.problems[3].diagnostic.severity, Diagnostic::Severity::kWarning);
  // A repeated connection is one edge, and alone it is no error.
  ASSERT_EQ(r.edges.size(), 1u);
  EXPECT_EQ(r.edges[0].connection, 1);
  Model repeated;
  repeated.groups = {MakeGroup("T", 5), MakeGroup("A", 8)};
  repeated.connections = {Connect("T", "A", 11), Connect("T", "A", 12)};
  const GroupResolution ok = ResolveGroups(repeated);
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.groups[1].predecessors, std::vector<int>{0});
  EXPECT_EQ(ok.diagnostics().size(), 1u);
}

TEST(GroupResolution, ConnectionsWithoutGroupsAreAProblemOnlyOfTheModelsOwn) {
  Model m = ScenarioModel(2);
  m.connections = {Connect("T", "SG1", 9)};
  const GroupResolution r = ResolveGroups(m);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].kind, GroupProblem::Kind::kConnectionsWithoutGroups);
  EXPECT_EQ(r.problems[0].diagnostic.line, 9);
  // A given list (an automatic decomposition) replaces the groups and their connections.
  GroupList list;
  list.groups = {MakeGroup("B", 0), MakeGroup("C", 0)};
  list.connections = {Connect("B", "C", 0)};
  list.implicit = true;
  const GroupResolution given = ResolveGroupList(m, list);
  EXPECT_TRUE(given.ok());
  EXPECT_EQ(Names(given), (std::vector<std::string>{"B", "C"}));
  EXPECT_TRUE(given.groups[1].implicit);
  EXPECT_EQ(given.groups[1].level, 1);
}

}  // namespace
}  // namespace gesim::model
