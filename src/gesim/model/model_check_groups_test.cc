// The structural check of a mechanism's groups and DAG (model_check_groups.cc), on edits of
// the clean fixtures whose lines the expected diagnostics name.
#include <gtest/gtest.h>

#include <string>

#include "gesim/model/model_check.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Check;
using fixture::Dump;
using fixture::Edit;
using fixture::Has;
using fixture::kFourBar;
using fixture::kFrame;

TEST(ModelCheckTest, UnknownEquationInAGroup) {
  auto d = Check(Edit(kFourBar, "equations: [crank, phi]", "equations: [crank, phy]"));
  EXPECT_TRUE(Has(d, 23, "input", "'phy', which is neither a constraint nor a driver"));
}

TEST(ModelCheckTest, UnknownUnknownInAGroup) {
  auto d = Check(Edit(kFourBar, "unknowns: [B]", "unknowns: [B, E]"));
  EXPECT_TRUE(Has(d, 23, "input", "'E', which is neither a point nor a vector"));
}

TEST(ModelCheckTest, ConnectionToAnUnknownGroup) {
  auto d = Check(Edit(kFourBar, "{from: input, to: dyad}", "{from: input, to: dead}"));
  EXPECT_TRUE(Has(d, 26, "dead", "unknown group 'dead'"));
  d = Check(Edit(kFourBar, "{from: input, to: dyad}", "{from: inp, to: dyad}"));
  EXPECT_TRUE(Has(d, 26, "inp", "'from' names an unknown group 'inp'"));
}

TEST(ModelCheckTest, DuplicateGroupName) {
  auto d = Check(Edit(kFourBar, "{name: dyad, unknowns", "{name: input, unknowns"));
  EXPECT_TRUE(Has(d, 24, "input", "duplicate group name"));
}

TEST(ModelCheckTest, UnknownInNoGroup) {
  auto d = Check(Edit(kFourBar, "unknowns: [C]", "unknowns: []"));
  EXPECT_TRUE(Has(d, 13, "C", "belongs to no group"));
}

TEST(ModelCheckTest, UnknownInTwoGroups) {
  auto d = Check(Edit(kFourBar, "unknowns: [C]", "unknowns: [C, B]"));
  EXPECT_TRUE(Has(d, 24, "dyad", "'B' is already an unknown of group 'input'"));
}

TEST(ModelCheckTest, FixedPointAsAGroupUnknown) {
  auto d = Check(Edit(kFourBar, "unknowns: [B]", "unknowns: [B, A]"));
  EXPECT_TRUE(Has(d, 23, "input", "'A' is fixed"));
}

TEST(ModelCheckTest, EquationInNoGroup) {
  auto d = Check(Edit(kFourBar, "equations: [coupler, rocker]", "equations: [coupler]"));
  EXPECT_TRUE(Has(d, 19, "rocker", "belongs to no group"));
}

TEST(ModelCheckTest, EquationInTwoGroups) {
  auto d = Check(Edit(kFourBar, "equations: [coupler, rocker]", "equations: [coupler, crank]"));
  EXPECT_TRUE(Has(d, 24, "dyad", "'crank' already belongs to group 'input'"));
}

TEST(ModelCheckTest, NonSquareGroup) {
  // phi is then in no group as well.
  auto d = Check(Edit(kFourBar, "equations: [crank, phi]", "equations: [crank]"));
  EXPECT_TRUE(Has(d, 23, "input",
                  "the group has too few equations: 2 unknown coordinates (1 unknown x 2) but 1 "
                  "equation (crank: 1);"))
      << Dump(d);
}

// More equations than unknowns may be redundant constraints of a mechanism that still moves,
// or drivers beyond its mobility: only the Jacobian's rank tells them apart, so the structural
// check leaves both to the numerical one (kinematics/model_check_numeric_test.cc names the
// surplus driver, the redundant constraint, or the conflict).
TEST(ModelCheckTest, MoreEquationsThanUnknownsAreLeftToTheNumericalCheck) {
  // A second driver on B: the input group has 3 equations for 2 coordinates.
  const std::string extra =
      "  - {name: phi2, kind: coordinate, point: B, axis: y, law: {type: constant, value: 1}}\n";
  auto d = Check(Edit(Edit(kFourBar, "groups:\n", extra + "groups:\n"), "equations: [crank, phi]",
                      "equations: [crank, phi, phi2]"));
  EXPECT_TRUE(d.empty()) << Dump(d);
  // The same in a model without groups.
  d = Check(Edit(kFrame, "settings:",
                 "  - {name: px, kind: coordinate, point: P, axis: x, law: {type: constant, "
                 "value: 0}}\nsettings:"));
  EXPECT_TRUE(d.empty()) << Dump(d);
  // A fourth constraint in the dyad.
  d = Check(Edit(Edit(kFourBar, "drivers:\n",
                      "  - {name: extra, kind: distance, points: [A, C], length: 3}\n"
                      "drivers:\n"),
                 "equations: [coupler, rocker]", "equations: [coupler, rocker, extra]"));
  EXPECT_TRUE(d.empty()) << Dump(d);
}

TEST(ModelCheckTest, CycleNamesTheGroupsOnIt) {
  auto d = Check(Edit(kFourBar, "  - {from: input, to: dyad}\n",
                      "  - {from: input, to: dyad}\n  - {from: dyad, to: input}\n"));
  EXPECT_TRUE(Has(d, 27, "input", "cycle: input -> dyad -> input"));
  d = Check(Edit(kFourBar, "{from: input, to: dyad}", "{from: dyad, to: dyad}"));
  EXPECT_TRUE(Has(d, 26, "dyad", "cycle: dyad -> dyad"));
}

TEST(ModelCheckTest, EquationsUsingUnknownsOfANonAncestorGroup) {
  // Reversed connection: the dyad's coupler uses B of 'input', which is solved after it.
  auto d = Check(Edit(kFourBar, "{from: input, to: dyad}", "{from: dyad, to: input}"));
  EXPECT_TRUE(Has(d, 24, "dyad",
                  "constraint 'coupler' of group 'dyad' uses 'B', an unknown of group 'input'"));
  // No connection at all.
  d = Check(Edit(kFourBar, "connections:\n  - {from: input, to: dyad}\n", "\n\n"));
  EXPECT_TRUE(Has(d, 24, "dyad", "not solved before 'dyad'"));
}

TEST(ModelCheckTest, GlobalModelMustBeSquare) {
  auto d = Check(Edit(kFrame, "  - {name: wu, kind: dot, a: w, b: u, angle: \"pi/2\"}\n", "\n"));
  EXPECT_TRUE(Has(d, 21, "",
                  "12 unknown coordinates (4 unknowns x 3) but 11 equations (8 constraint "
                  "equations, 3 driver equations); add 1 driver or constraint equation"))
      << Dump(d);
}

TEST(ModelCheckTest, ConnectionsWithoutGroupsAndRepeatedConnections) {
  auto d = Check(std::string(kFrame) + "connections:\n  - {from: a, to: b}\n");
  EXPECT_TRUE(Has(d, 24, "", "no groups"));
  d = Check(Edit(kFourBar, "  - {from: input, to: dyad}\n",
                 "  - {from: input, to: dyad}\n  - {from: input, to: dyad}\n"));
  ASSERT_EQ(d.size(), 1u) << Dump(d);
  EXPECT_EQ(d[0].severity, Diagnostic::Severity::kWarning);
  EXPECT_EQ(d[0].line, 27);
}

TEST(ModelCheckTest, MechanismGroupsHaveNoSizeOrSparsity) {
  auto d =
      Check(Edit(kFourBar, "{name: dyad, unknowns: [C]", "{name: dyad, size: 4, unknowns: [C]"));
  EXPECT_TRUE(Has(d, 24, "dyad", "'size' is only for the groups of a synthetic model"));
  d = Check(
      Edit(kFourBar, "{name: dyad, unknowns: [C]", "{name: dyad, sparsity: 0, unknowns: [C]"));
  EXPECT_TRUE(Has(d, 24, "dyad", "'sparsity' is only for the groups of a synthetic model"));
}

// The ancestor check counts what the equations read, as the compiled terms do: an orientation
// driver reads u and v (not w), so w may be solved after it (as the automatic decomposition
// puts it: u, v from the attitude, then w from u and v).
TEST(ModelCheckTest, AnOrientationDriverDoesNotUseItsThirdVector) {
  const std::string model =
      "gesim: 1\n"
      "vectors:\n"
      "  - {name: u, at: [1, 0, 0]}\n"
      "  - {name: v, at: [0, 1, 0]}\n"
      "  - {name: w, at: [0, 0, 1]}\n"
      "constraints:\n"
      "  - {name: u_unit, kind: unit, vector: u}\n"
      "  - {name: v_unit, kind: unit, vector: v}\n"
      "  - {name: w_unit, kind: unit, vector: w}\n"
      "  - {name: u_v, kind: dot, a: u, b: v, value: 0}\n"
      "  - {name: u_w, kind: dot, a: u, b: w, value: 0}\n"
      "  - {name: v_w, kind: dot, a: v, b: w, value: 0}\n"
      "drivers:\n"
      "  - {name: att, kind: orientation, vectors: [u, v, w], roll: {type: constant, value: 0},\n"
      "     pitch: {type: constant, value: 0}, yaw: {type: constant, value: 0}}\n"
      "groups:\n"
      "  - {name: uv, unknowns: [u, v], equations: [u_unit, v_unit, u_v, att]}\n"
      "  - {name: w, unknowns: [w], equations: [w_unit, u_w, v_w]}\n"
      "connections:\n"
      "  - {from: uv, to: w}\n";
  EXPECT_TRUE(Check(model).empty()) << Dump(Check(model));
  // With the groups the other way round, u and v are read before they are solved.
  std::string reversed = model;
  reversed.replace(reversed.find("{from: uv, to: w}"), 17, "{from: w, to: uv}");
  EXPECT_TRUE(Has(Check(reversed), 18, "w", "uses 'u'"));
}

}  // namespace
}  // namespace gesim::model
