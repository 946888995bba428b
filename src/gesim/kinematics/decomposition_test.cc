#include "gesim/kinematics/decomposition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/kinematics/test_models.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_check.h"

namespace gesim::kinematics {
namespace {

using testing::MakePoint;

Incidence FromRows(int cols, const std::vector<std::vector<int>>& rows) {
  Incidence a;
  a.rows = static_cast<int>(rows.size());
  a.cols = cols;
  a.row_starts.push_back(0);
  for (const auto& r : rows) {
    a.col_indices.insert(a.col_indices.end(), r.begin(), r.end());
    a.row_starts.push_back(static_cast<int>(a.col_indices.size()));
  }
  return a;
}

// Every block uses only its own columns and those of earlier blocks; blocks are square and
// partition rows and columns.
void ExpectBlockTriangular(const Incidence& a, const BlockTriangularForm& f) {
  ASSERT_TRUE(f.perfect());
  std::vector<int> row_block(a.rows, -1), col_block(a.cols, -1);
  for (size_t b = 0; b < f.block_rows.size(); ++b) {
    EXPECT_EQ(f.block_rows[b].size(), f.block_cols[b].size());
    for (int r : f.block_rows[b]) {
      EXPECT_EQ(row_block[r], -1);
      row_block[r] = static_cast<int>(b);
    }
    for (int c : f.block_cols[b]) {
      EXPECT_EQ(col_block[c], -1);
      col_block[c] = static_cast<int>(b);
    }
  }
  for (int r = 0; r < a.rows; ++r) {
    ASSERT_GE(row_block[r], 0);
    for (int k = a.row_starts[r]; k < a.row_starts[r + 1]; ++k) {
      EXPECT_LE(col_block[a.col_indices[k]], row_block[r]) << "row " << r;
    }
  }
}

TEST(BlockTriangularize, LowerTriangularChainIsOneBlockPerRow) {
  // Rows given in reverse order and columns permuted: the form still finds the chain.
  const Incidence a = FromRows(4, {{2, 3, 0}, {0, 1}, {1, 2}, {0}});
  const BlockTriangularForm f = BlockTriangularize(a, {-1, -1, -1, -1}, {-1, -1, -1, -1});
  ExpectBlockTriangular(a, f);
  ASSERT_EQ(f.block_rows.size(), 4u);
  EXPECT_EQ(f.block_cols[0], (std::vector<int>{0}));
  EXPECT_EQ(f.block_rows[0], (std::vector<int>{3}));
  EXPECT_EQ(f.block_cols[3], (std::vector<int>{3}));
  EXPECT_EQ(f.block_level, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(f.block_predecessors[3], (std::vector<int>{0, 2}));
}

TEST(BlockTriangularize, CycleIsOneBlock) {
  // Columns 0, 1 coupled by rows 0, 1; column 2 depends on them.
  const Incidence a = FromRows(3, {{0, 1}, {0, 1}, {1, 2}});
  const BlockTriangularForm f = BlockTriangularize(a, {-1, -1, -1}, {-1, -1, -1});
  ExpectBlockTriangular(a, f);
  ASSERT_EQ(f.block_rows.size(), 2u);
  EXPECT_EQ(f.block_cols[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(f.block_cols[1], (std::vector<int>{2}));
}

TEST(BlockTriangularize, ElementLinksMergeBlocksAndTheCyclesTheMergeCreates) {
  // Finest form: {c0}, {c1} (uses c0), {c2} (uses c1). Columns 0 and 2 are one element: the
  // merge of {c0} and {c2} closes the cycle c0+c2 -> c1 -> c0, so all three become one block.
  const Incidence a = FromRows(3, {{0}, {0, 1}, {1, 2}});
  const BlockTriangularForm fine = BlockTriangularize(a, {-1, -1, -1}, {-1, -1, -1});
  ASSERT_EQ(fine.block_rows.size(), 3u);
  const BlockTriangularForm merged = BlockTriangularize(a, {-1, -1, -1}, {7, -1, 7});
  ExpectBlockTriangular(a, merged);
  ASSERT_EQ(merged.block_rows.size(), 1u);
  // Rows of one element: rows 1 and 2 together, row 0 alone before them.
  const BlockTriangularForm rows = BlockTriangularize(a, {-1, 3, 3}, {-1, -1, -1});
  ExpectBlockTriangular(a, rows);
  ASSERT_EQ(rows.block_rows.size(), 2u);
  EXPECT_EQ(rows.block_cols[1], (std::vector<int>{1, 2}));
}

TEST(BlockTriangularize, SingularStructureKeepsTheMatchingAndNamesTheParts) {
  // Rows 0 and 1 both use only column 0; column 2 is in no row.
  const Incidence a = FromRows(3, {{0}, {0}, {1}});
  const BlockTriangularForm f = BlockTriangularize(a, {-1, -1, -1}, {-1, -1, -1});
  EXPECT_FALSE(f.perfect());
  EXPECT_EQ(f.structural_rank, 2);
  EXPECT_TRUE(f.block_rows.empty());
  EXPECT_EQ(f.underdetermined_cols, (std::vector<int>{2}));
  EXPECT_TRUE(f.underdetermined_rows.empty());
  EXPECT_EQ(f.overdetermined_rows, (std::vector<int>{0, 1}));
  EXPECT_EQ(f.overdetermined_cols, (std::vector<int>{0}));
  EXPECT_EQ(std::count(f.row_match.begin(), f.row_match.end(), -1), 1);
  EXPECT_EQ(std::count(f.col_match.begin(), f.col_match.end(), -1), 1);
}

TEST(BlockTriangularize, AnOverDeterminedPartIsOneBlockWithMoreRowsThanColumns) {
  // Rows 0, 1, 2 all use columns 0 and 1 (one redundant equation); row 3 uses column 2 and
  // column 1, so it comes after that block.
  const Incidence a = FromRows(3, {{0, 1}, {0, 1}, {0, 1}, {1, 2}});
  const BlockTriangularForm f = BlockTriangularize(a, {-1, -1, -1, -1}, {-1, -1, -1});
  EXPECT_FALSE(f.perfect());
  ASSERT_TRUE(f.solvable());
  EXPECT_TRUE(f.underdetermined_cols.empty());
  EXPECT_EQ(f.overdetermined_rows, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(f.block_rows.size(), 2u);
  EXPECT_EQ(f.block_rows[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(f.block_cols[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(f.block_cols[1], (std::vector<int>{2}));
  EXPECT_EQ(f.block_predecessors[1], (std::vector<int>{0}));
  // An equation on no unknown at all over-determines nothing it could solve: not solvable.
  const Incidence empty_row = FromRows(1, {{0}, {}});
  EXPECT_FALSE(BlockTriangularize(empty_row, {-1, -1}, {-1}).solvable());
}

TEST(BlockTriangularize, NeedsAugmentingPathsBeyondTheCheapAssignment) {
  // Row 0 takes column 0 cheaply; row 1 can only use column 0, so row 0 must move to column 1.
  const Incidence a = FromRows(2, {{0, 1}, {0}});
  const BlockTriangularForm f = BlockTriangularize(a, {-1, -1}, {-1, -1});
  ExpectBlockTriangular(a, f);
  EXPECT_EQ(f.row_match, (std::vector<int>{1, 0}));
}

TEST(BlockTriangularize, LongChainDoesNotOverflowTheStack) {
  // Row i < n-1 uses columns i and i+1 and takes column i cheaply; the last row uses column 0
  // only, so its augmenting path runs through every row (n deep), and the dependency chain
  // that results (last row, then row 0, row 1, ...) makes the component search n deep too.
  const int n = 100000;
  std::vector<std::vector<int>> rows(n);
  for (int i = 0; i + 1 < n; ++i) rows[i] = {i, i + 1};
  rows[n - 1] = {0};
  const Incidence a = FromRows(n, rows);
  const BlockTriangularForm f =
      BlockTriangularize(a, std::vector<int>(n, -1), std::vector<int>(n, -1));
  ASSERT_TRUE(f.perfect());
  EXPECT_EQ(f.row_match[n - 1], 0);
  EXPECT_EQ(f.row_match[0], 1);
  ASSERT_EQ(f.block_rows.size(), static_cast<size_t>(n));
  EXPECT_EQ(f.block_rows[0], (std::vector<int>{n - 1}));
  EXPECT_EQ(f.block_rows[1], (std::vector<int>{0}));
  EXPECT_EQ(f.block_level.back(), n - 1);
}

TEST(GroupName, JoinsUpToFourUnknowns) {
  EXPECT_EQ(GroupName({"B"}), "B");
  EXPECT_EQ(GroupName({"C", "D"}), "C+D");
  EXPECT_EQ(GroupName({"P", "u", "v", "w", "B1", "B2"}), "P+u+v+w+2more");
}

// ---- models

// Each automatic group lies inside one hand-written group: returns that group's name per
// automatic group.
std::vector<std::string> HandGroupOf(const model::Model& hand, const Decomposition& d) {
  std::map<std::string, std::string> owner;
  for (const auto& g : hand.groups) {
    for (const auto& u : g.unknowns) owner["u:" + u] = g.name;
    for (const auto& e : g.equations) owner["e:" + e] = g.name;
  }
  std::vector<std::string> out;
  for (const auto& g : d.groups) {
    std::set<std::string> owners;
    for (const auto& u : g.unknowns) owners.insert(owner["u:" + u]);
    for (const auto& e : g.equations) owners.insert(owner["e:" + e]);
    EXPECT_EQ(owners.size(), 1u) << "automatic group " << g.name << " spans hand groups";
    out.push_back(owners.empty() ? "" : *owners.begin());
  }
  return out;
}

model::Model WithoutGroups(model::Model m) {
  m.groups.clear();
  m.connections.clear();
  return m;
}

const model::Group* Find(const Decomposition& d, const std::string& name) {
  for (const auto& g : d.groups) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

std::set<std::pair<std::string, std::string>> Edges(const Decomposition& d) {
  std::set<std::pair<std::string, std::string>> out;
  for (const auto& c : d.connections) out.insert({c.from, c.to});
  return out;
}

// max |a - b| <= tol * max(max |a|, 1e-300).
void ExpectSame(std::span<const double> a, std::span<const double> b, double tol, const char* what,
                int step) {
  ASSERT_EQ(a.size(), b.size());
  double scale = 0.0, diff = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::abs(a[i]));
    diff = std::max(diff, std::abs(a[i] - b[i]));
  }
  EXPECT_LE(diff, tol * std::max(scale, 1e-300)) << what << " at step " << step;
}

// The automatic groups give the hand-written groups' trajectory (positions, velocities,
// accelerations) to 1e-14 relative.
void ExpectSameTrajectory(const model::Model& hand, int steps) {
  const System a = System::Compile(hand);
  const System b = System::Compile(WithoutGroups(hand));
  ASSERT_EQ(a.coordinates().size(), b.coordinates().size());
  Simulation sa(a), sb(b);
  ASSERT_TRUE(sa.Initialise().ok());
  ASSERT_TRUE(sb.Initialise().ok());
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) {
      const StepStatus x = sa.Step(), y = sb.Step();
      ASSERT_TRUE(x.ok()) << x.Describe(a);
      ASSERT_TRUE(y.ok()) << y.Describe(b);
    }
    ExpectSame(sa.positions(), sb.positions(), 1e-14, "positions", k);
    ExpectSame(sa.velocities(), sb.velocities(), 1e-14, "velocities", k);
    ExpectSame(sa.accelerations(), sb.accelerations(), 1e-14, "accelerations", k);
  }
}

TEST(Decompose, FourBarIsCrankThenDyad) {
  const model::Model hand = mechanisms::MakeMechanism("four-bar");
  const Decomposition d = Decompose(WithoutGroups(hand));
  ASSERT_EQ(d.groups.size(), 2u);
  EXPECT_EQ(HandGroupOf(hand, d), (std::vector<std::string>{"crank", "dyad"}));
  EXPECT_EQ(d.groups[0].name, "B");
  EXPECT_EQ(d.groups[1].name, "C");
  EXPECT_EQ(Edges(d), (std::set<std::pair<std::string, std::string>>{{"B", "C"}}));
  EXPECT_EQ(d.levels, (std::vector<int>{0, 1}));
  ExpectSameTrajectory(hand, 50);
}

TEST(Decompose, SliderCrankPlanarAndSpatialAreCrankThenRod) {
  for (const char* spatial : {"false", "true"}) {
    SCOPED_TRACE(spatial);
    const model::Model hand = mechanisms::MakeMechanism("slider-crank", {{"spatial", spatial}});
    const Decomposition d = Decompose(WithoutGroups(hand));
    ASSERT_EQ(d.groups.size(), 2u);
    EXPECT_EQ(HandGroupOf(hand, d), (std::vector<std::string>{"crank", "rod"}));
    // The same members as the hand-written groups, not only inside them.
    EXPECT_EQ(
        std::set<std::string>(d.groups[1].equations.begin(), d.groups[1].equations.end()),
        std::set<std::string>(hand.groups[1].equations.begin(), hand.groups[1].equations.end()));
    ExpectSameTrajectory(hand, 50);
  }
}

TEST(Decompose, NFourBarIsCrankThenAChainOfLoops) {
  const int n = 12;
  const model::Model hand = mechanisms::MakeMechanism("n-four-bar", {{"n", std::to_string(n)}});
  const Decomposition d = Decompose(WithoutGroups(hand));
  ASSERT_EQ(d.groups.size(), static_cast<size_t>(n + 1));
  std::vector<std::string> expected = {"crank"};
  for (int i = 1; i <= n; ++i) expected.push_back("loop" + std::to_string(i));
  EXPECT_EQ(HandGroupOf(hand, d), expected);
  std::set<std::pair<std::string, std::string>> chain;
  for (int i = 1; i <= n; ++i) chain.insert({"B" + std::to_string(i - 1), "B" + std::to_string(i)});
  EXPECT_EQ(Edges(d), chain);
  for (int i = 0; i <= n; ++i) EXPECT_EQ(d.levels[i], i);
  ExpectSameTrajectory(hand, 30);
}

TEST(Decompose, StewartPoseDrivenIsThePlatformThenIndependentLegs) {
  const model::Model hand = mechanisms::MakeMechanism("stewart");
  const Decomposition d = Decompose(WithoutGroups(hand));
  // A refinement: the platform splits into its position P (surge, sway, heave alone) and its
  // frame (u and v from the attitude and their unit and orthogonality conditions; then w from
  // its own); each leg splits into its platform anchor B (fixed by the platform alone through
  // B_on_platform) and the rest of the leg (D, c, n, m), solved from B.
  const std::vector<std::string> hand_of = HandGroupOf(hand, d);
  std::map<std::string, int> count;
  for (const auto& h : hand_of) ++count[h];
  EXPECT_EQ(count["platform"], 3);
  for (int i = 1; i <= 6; ++i) EXPECT_EQ(count["leg" + std::to_string(i)], 2) << i;
  ASSERT_NE(Find(d, "P"), nullptr);
  ASSERT_NE(Find(d, "u+v"), nullptr);
  ASSERT_NE(Find(d, "w"), nullptr);
  for (int i = 1; i <= 6; ++i) {
    const std::string s = std::to_string(i);
    ASSERT_NE(Find(d, "B" + s), nullptr);
    ASSERT_NE(Find(d, "D" + s + "+c" + s + "+n" + s + "+m" + s), nullptr);
  }
  // Legs independent of each other: no connection between two legs' groups.
  for (const auto& [from, to] : Edges(d)) {
    const std::string hf = hand_of[Find(d, from) - d.groups.data()];
    const std::string ht = hand_of[Find(d, to) - d.groups.data()];
    EXPECT_TRUE(hf == ht || hf == "platform") << from << " -> " << to;
  }
  ExpectSameTrajectory(hand, 20);
}

TEST(Decompose, StewartLegDrivenFindsTheCoupledCore) {
  const model::Model hand = mechanisms::MakeMechanism("stewart", {{"drive", "legs"}});
  const Decomposition d = Decompose(WithoutGroups(hand));
  // The forward kinematics: the platform's P, u, v and the six anchors B are one coupled group
  // (27 coordinates: the anchors lie in the platform's u-v plane, so w is not in it). Then, on
  // level 1 and independent of each other, w (from u and v) and the rest of each leg (D, c, n,
  // m) from its anchor.
  ASSERT_EQ(d.groups.size(), 8u);
  std::set<std::string> core(d.groups[0].unknowns.begin(), d.groups[0].unknowns.end());
  EXPECT_EQ(core, (std::set<std::string>{"P", "u", "v", "B1", "B2", "B3", "B4", "B5", "B6"}));
  std::set<std::string> core_equations(d.groups[0].equations.begin(), d.groups[0].equations.end());
  EXPECT_EQ(core_equations.size(), 3u + 6u + 6u);  // u, v frame; anchors; leg drives
  for (int i = 1; i <= 6; ++i) {
    EXPECT_EQ(core_equations.count("leg" + std::to_string(i) + "_drive"), 1u) << i;
  }
  EXPECT_EQ(d.levels, (std::vector<int>{0, 1, 1, 1, 1, 1, 1, 1}));
  ASSERT_NE(Find(d, "w"), nullptr);
  EXPECT_EQ(HandGroupOf(hand, d), std::vector<std::string>(8, "platform+legs"));
  ExpectSameTrajectory(hand, 10);
}

TEST(Decompose, TruckIsTheChassisThenIndependentAxles) {
  const model::Model hand = mechanisms::MakeMechanism("truck", {{"axles", "3"}});
  const Decomposition d = Decompose(WithoutGroups(hand));
  // A refinement: the chassis splits as the Stewart platform does (P; u+v; w); each axle into
  // its five chassis-fixed points (each fixed by the chassis frame alone), then the left wheel
  // centre L (its road height, its trailing arm and the Panhard rod), then the right one R (its
  // road height, its arm and the beam to L).
  const std::vector<std::string> hand_of = HandGroupOf(hand, d);
  std::map<std::string, int> count;
  for (const auto& h : hand_of) ++count[h];
  EXPECT_EQ(count["chassis"], 3);
  for (int i = 1; i <= 3; ++i) {
    const std::string s = std::to_string(i);
    EXPECT_EQ(count["axle" + s], 7) << i;
    const model::Group* left = Find(d, "L" + s);
    const model::Group* right = Find(d, "R" + s);
    ASSERT_NE(left, nullptr);
    ASSERT_NE(right, nullptr);
    EXPECT_EQ(left->equations.size(), 3u);
    EXPECT_EQ(std::count(right->equations.begin(), right->equations.end(), "axle" + s + "_beam"),
              1);
  }
  for (const auto& [from, to] : Edges(d)) {
    const std::string hf = hand_of[Find(d, from) - d.groups.data()];
    const std::string ht = hand_of[Find(d, to) - d.groups.data()];
    EXPECT_TRUE(hf == ht || hf == "chassis") << from << " -> " << to;
  }
  ExpectSameTrajectory(hand, 20);
}

TEST(Decompose, SystemUsesTheDecompositionForGroupsAuto) {
  model::Model m = WithoutGroups(mechanisms::MakeMechanism("four-bar"));
  m.auto_groups = true;
  const System s = System::Compile(m);
  ASSERT_EQ(s.groups().size(), 2u);
  EXPECT_EQ(s.groups()[0].name, "B");
  EXPECT_EQ(s.levels(), (std::vector<std::vector<int>>{{0}, {1}}));
}

TEST(Decompose, WithGroupsGivesACoherentModelWithTheSameGroups) {
  const model::Model hand = mechanisms::MakeMechanism("truck", {{"axles", "2"}});
  const model::Model bare = WithoutGroups(hand);
  const Decomposition d = Decompose(bare);
  const model::Model explicit_groups = WithGroups(bare, d);
  EXPECT_TRUE(model::CheckStructure(explicit_groups).empty());
  const System a = System::Compile(bare), b = System::Compile(explicit_groups);
  ASSERT_EQ(a.groups().size(), b.groups().size());
  for (size_t g = 0; g < a.groups().size(); ++g) {
    EXPECT_EQ(a.groups()[g].name, b.groups()[g].name);
    EXPECT_EQ(a.groups()[g].unknowns, b.groups()[g].unknowns);
    EXPECT_EQ(a.groups()[g].level, b.groups()[g].level);
  }
}

TEST(Decompose, StructurallySingularModelNamesTheUnknownsAndEquations) {
  // C.x is driven twice (Cx, Cx2) and B has only BC: square as a whole (4 coordinates, 4
  // equations), but no transversal exists.
  model::Model m;
  m.dimension = 2;
  m.points.push_back(MakePoint("A", {0.0, 0.0}, true, 3));
  m.points.push_back(MakePoint("B", {1.0, 0.0}, false, 4));
  m.points.push_back(MakePoint("C", {2.0, 0.0}, false, 5));
  m.constraints.push_back(testing::Distance("AC", "A", "C", 2.0, 7));
  m.constraints.push_back(testing::Distance("BC", "B", "C", 1.0, 8));
  m.drivers.push_back(testing::CoordinateDriver("Cx", "C", 0, testing::Linear(2.0, 0.0), 10));
  m.drivers.push_back(testing::CoordinateDriver("Cx2", "C", 0, testing::Linear(2.0, 0.0), 11));
  try {
    Decompose(m, "singular.gesim");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "singular.gesim");
    EXPECT_NE(what.find("structurally singular"), std::string::npos) << what;
    // B's two coordinates have only BC; Cx and Cx2 both determine C.x alone.
    EXPECT_NE(what.find("no equation can determine"), std::string::npos) << what;
    EXPECT_NE(what.find("B (line 4)"), std::string::npos) << what;
    EXPECT_NE(what.find("BC (line 8)"), std::string::npos) << what;
    EXPECT_NE(what.find("Cx2 (line 11)"), std::string::npos) << what;
    EXPECT_NE(what.find("over-determine"), std::string::npos) << what;
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.element(), "B");
  }
  EXPECT_THROW(System::Compile(m), ModelError);
}

}  // namespace
}  // namespace gesim::kinematics
