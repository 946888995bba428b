#include "gesim/model/model_check.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "gesim/model/model_reader.h"
#include "gesim/model/utf8.h"

namespace gesim::model {
namespace {

std::string Dump(const Diagnostics& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.Format("t.yaml") + "\n";
  return out;
}

// A clean planar four-bar in two groups; the line numbers below are the tests' reference.
const char* const kFourBar = R"yaml(gesim: 1
name: four-bar
dimension: 2
parameters:
  - {name: L1, value: 1}
  - {name: L2, value: 3}
  - {name: L3, value: 2.5}
  - {name: L4, value: 3}
points:
  - {name: A, fixed: [0, 0]}
  - {name: D, fixed: [L4, 0]}
  - {name: B, at: [0, L1]}
  - {name: C, at: [3, 2]}
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: L1}
  - {name: coupler, kind: distance, points: [B, C], length: L2}
  - {name: rocker, kind: distance, points: [D, C], length: L3}
drivers:
  - {name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 1.5, rate: 1}}
groups:
  - {name: input, unknowns: [B], equations: [crank, phi]}
  - {name: dyad, unknowns: [C], equations: [coupler, rocker]}
connections:
  - {from: input, to: dyad}
outputs:
  - {name: Cx, kind: coordinate, point: C, axis: x}
settings: {tEnd: 1, tIncr: 0.01}
)yaml";

// A clean spatial body (one global group): a point on a spherical joint and a driven frame.
const char* const kFrame = R"yaml(gesim: 1
dimension: 3
points:
  - {name: O, fixed: [0, 0, 0]}
  - {name: P, at: [0, 0, 1]}
vectors:
  - {name: ez, fixed: [0, 0, 1]}
  - {name: ex, fixed: [1, 0, 0]}
  - {name: u, at: [1, 0, 0]}
  - {name: v, at: [0, 1, 0]}
  - {name: w, at: [0, 0, 1]}
constraints:
  - {name: s, kind: spherical, points: [O, P]}
  - {name: uu, kind: unit, vector: u}
  - {name: vv, kind: unit, vector: v}
  - {name: ww, kind: unit, vector: w}
  - {name: uv, kind: dot, a: u, b: v, value: 0}
  - {name: vw, kind: dot, a: v, b: w, value: 0}
  - {name: wu, kind: dot, a: w, b: u, angle: "pi/2"}
drivers:
  - {name: att, kind: orientation, vectors: [u, v, w], roll: {type: constant, value: 0}, pitch: {type: constant, value: 0}, yaw: {type: linear, value: 0, rate: 1}}
settings: {tEnd: 1, tIncr: 0.01}
)yaml";

// `text` with its one occurrence of `from` replaced (the line count stays the same).
std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

Diagnostics Check(const std::string& yaml) {
  ReadResult r = ReadModelText(yaml);
  EXPECT_TRUE(r.ok()) << Dump(r.diagnostics);
  return CheckStructure(r.model);
}

// True when an error at `line` names `element` and says `words`; also asserts that every
// diagnostic has a line and a hint.
::testing::AssertionResult Has(const Diagnostics& diagnostics, int line, const std::string& element,
                               const std::string& words) {
  for (const Diagnostic& d : diagnostics) {
    if (d.line <= 0 || d.hint.empty()) {
      return ::testing::AssertionFailure() << "no line or no hint: " << d.Format("t.yaml");
    }
  }
  for (const Diagnostic& d : diagnostics) {
    const std::string text = d.Format("t.yaml");
    if (d.severity == Diagnostic::Severity::kError && d.line == line && d.element == element &&
        (element.empty() || text.find("'" + element + "'") != std::string::npos) &&
        text.find(words) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure() << "no error at line " << line << " naming '" << element
                                       << "' with \"" << words << "\" in:\n"
                                       << Dump(diagnostics);
}

TEST(ModelCheckTest, CleanModelsHaveNoDiagnostics) {
  EXPECT_TRUE(Check(kFourBar).empty()) << Dump(Check(kFourBar));
  EXPECT_TRUE(Check(kFrame).empty()) << Dump(Check(kFrame));
}

// --- unknown references -------------------------------------------------------------------

TEST(ModelCheckTest, UnknownPoint) {
  auto d = Check(Edit(kFourBar, "points: [B, C], length: L2", "points: [B, X], length: L2"));
  EXPECT_TRUE(Has(d, 18, "coupler", "unknown point 'X'"));
}

TEST(ModelCheckTest, UnknownVector) {
  auto d = Check(Edit(kFrame, "vector: w}", "vector: q}"));
  EXPECT_TRUE(Has(d, 16, "ww", "unknown vector 'q'"));
}

TEST(ModelCheckTest, UnknownOperandPoint) {
  auto d = Check(Edit(kFourBar, "b: [A, B]", "b: [A, Z]"));
  EXPECT_TRUE(Has(d, 21, "phi", "unknown point 'Z'"));
}

TEST(ModelCheckTest, VectorWherePointIsNeeded) {
  auto d = Check(Edit(kFourBar, "points: [A, B], length: L1", "points: [A, ex], length: L1"));
  EXPECT_TRUE(Has(d, 17, "crank", "'ex' is a vector"));
}

TEST(ModelCheckTest, PointWhereVectorIsNeeded) {
  auto d = Check(Edit(kFourBar, "a: ex, b: [A, B]", "a: A, b: [A, B]"));
  EXPECT_TRUE(Has(d, 21, "phi", "'A' is a point"));
}

TEST(ModelCheckTest, UnknownReferenceInAnOutput) {
  auto d = Check(Edit(kFourBar, "point: C, axis: x", "point: K, axis: x"));
  EXPECT_TRUE(Has(d, 28, "Cx", "unknown point or vector 'K'"));
}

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

// --- duplicate names ----------------------------------------------------------------------

TEST(ModelCheckTest, DuplicateNameAcrossPointsAndVectors) {
  auto d = Check(Edit(kFourBar, "{name: ex, fixed", "{name: A, fixed"));
  EXPECT_TRUE(Has(d, 15, "A", "already defined at line 10"));
}

TEST(ModelCheckTest, DuplicateNameAcrossConstraintsAndDrivers) {
  auto d = Check(Edit(kFourBar, "{name: phi, kind: angle", "{name: crank, kind: angle"));
  EXPECT_TRUE(Has(d, 21, "crank", "already defined at line 17"));
}

TEST(ModelCheckTest, DuplicateGroupName) {
  auto d = Check(Edit(kFourBar, "{name: dyad, unknowns", "{name: input, unknowns"));
  EXPECT_TRUE(Has(d, 24, "input", "duplicate group name"));
}

TEST(ModelCheckTest, DuplicateParameterAndOutputNames) {
  auto d = Check(Edit(Edit(kFourBar, "{name: L4, value: 3}", "{name: L1, value: 3}"),
                      "fixed: [L4, 0]", "fixed: [3, 0]"));
  EXPECT_TRUE(Has(d, 8, "L1", "duplicate parameter name (first defined at line 5)"));
  d = Check(
      Edit(kFourBar, "settings: {", "  - {name: Cx, kind: distance, points: [A, C]}\nsettings: {"));
  EXPECT_TRUE(Has(d, 29, "Cx", "duplicate output name"));
}

// --- numbers ------------------------------------------------------------------------------

TEST(ModelCheckTest, NonFiniteNumbers) {
  auto d = Check(Edit(kFourBar, "at: [3, 2]", "at: [3, \"1/0\"]"));
  EXPECT_TRUE(Has(d, 13, "C", "not a finite number ('1/0')"));
  d = Check(Edit(kFourBar, "length: L3", "length: .nan"));
  EXPECT_TRUE(Has(d, 19, "rocker", "length is not a finite number"));
  d = Check(Edit(kFourBar, "value: 1.5, rate: 1", "value: 1.5, rate: \"sqrt(-1)\""));
  EXPECT_TRUE(Has(d, 21, "phi", "law.rate is not a finite number"));
}

TEST(ModelCheckTest, SettingsOutOfRange) {
  auto d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}", "{tEnd: 0, tIncr: -0.01}"));
  EXPECT_TRUE(Has(d, 29, "settings", "tEnd must be positive"));
  EXPECT_TRUE(Has(d, 29, "settings", "tIncr must be positive"));
  d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}", "{tEnd: 1e3, tIncr: 1e-6}"));
  EXPECT_TRUE(Has(d, 29, "settings", "more than the limit of 1e8"));
  d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}",
                 "{tEnd: 1, tIncr: 0.01, absoluteTolerance: 0, relativeTolerance: -1, "
                 "residualTolerance: 0, maxIterations: 0}"));
  EXPECT_TRUE(Has(d, 29, "settings", "relativeTolerance must be 0 or positive, not -1"));
  EXPECT_TRUE(Has(d, 29, "settings", "maxIterations must be at least 1"));
  // 0 is a valid tolerance: only relativeTolerance (negative) and maxIterations are wrong.
  EXPECT_EQ(d.size(), 2u) << Dump(d);
}

// tIncr past tEnd ran to t = tIncr (issue 16); equal is one step and allowed.
TEST(ModelCheckTest, TimeStepLargerThanTheDurationIsRefused) {
  auto d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}", "{tEnd: 0.1, tIncr: 0.5}"));
  EXPECT_TRUE(Has(d, 29, "settings", "tIncr = 0.5 is larger than tEnd = 0.1")) << Dump(d);
  EXPECT_EQ(d.size(), 1u) << Dump(d);
  EXPECT_TRUE(Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}", "{tEnd: 0.5, tIncr: 0.5}")).empty());
}

// The reader refuses a file that is not UTF-8; a model built in code is checked here, each
// text named, shown with its bad bytes escaped (the message itself stays UTF-8).
TEST(ModelCheckTest, TextThatIsNotUtf8IsRefused) {
  ReadResult r = ReadModelText(kFourBar);
  ASSERT_TRUE(r.ok());
  Model m = r.model;
  m.name =
      "four\xFF"
      "bar";
  m.description = "caf\xC3\xA9 ok";  // UTF-8: fine
  m.points[1].name = "B\xC0";
  m.outputs[0].name = "\xE2\x82";
  const Diagnostics d = CheckStructure(m);
  auto has = [&](const std::string& words) {
    return std::any_of(d.begin(), d.end(), [&](const Diagnostic& x) {
      return x.message.find(words) != std::string::npos;
    });
  };
  EXPECT_TRUE(has("the model's name 'four\\xFFbar' is not UTF-8 text")) << Dump(d);
  EXPECT_TRUE(has("the point name 'B\\xC0' is not UTF-8 text")) << Dump(d);
  EXPECT_TRUE(has("the output name '\\xE2\\x82' is not UTF-8 text")) << Dump(d);
  EXPECT_FALSE(has("description")) << Dump(d);
  for (const Diagnostic& x : d) {
    EXPECT_TRUE(IsValidUtf8(x.Format("t.yaml"))) << x.message;
    if (x.message.find("point name") != std::string::npos) {
      EXPECT_GT(x.line, 0);
    }
  }
}

TEST(ModelCheckTest, NumbersInMessagesReadBackExactly) {
  // std::to_string would print "-0.000000" and "400000000.000000".
  auto d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}", "{tEnd: 1, tIncr: -1e-7}"));
  EXPECT_TRUE(Has(d, 29, "settings", "tIncr must be positive, not -1e-07;")) << Dump(d);
  d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}", "{tEnd: 1e8, tIncr: 0.25}"));
  EXPECT_TRUE(Has(d, 29, "settings", "tEnd / tIncr = 4e+08 steps is more than")) << Dump(d);
  d = Check(Edit(kFourBar, "length: L2", "length: -0.1"));
  EXPECT_TRUE(Has(d, 18, "coupler", "length must be positive, not -0.1;")) << Dump(d);
  d = Check(Edit(kFourBar, "{name: ex, fixed: [1, 0]}", "{name: ex, fixed: [0.5, 0]}"));
  EXPECT_TRUE(Has(d, 15, "ex", "its length is 0.5;")) << Dump(d);
}

TEST(ModelCheckTest, EachToleranceMayBeZeroButNotAll) {
  // Residual test off: the step test decides.
  auto d = Check(
      Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}", "{tEnd: 1, tIncr: 0.01, residualTolerance: 0}"));
  EXPECT_TRUE(d.empty()) << Dump(d);
  // Step test off: the residual test (off by default) decides.
  d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}",
                 "{tEnd: 1, tIncr: 0.01, absoluteTolerance: 0, relativeTolerance: 0, "
                 "residualTolerance: 1e-10}"));
  EXPECT_TRUE(d.empty()) << Dump(d);
  // Both off: nothing but an exact zero could converge.
  d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}",
                 "{tEnd: 1, tIncr: 0.01, absoluteTolerance: 0, relativeTolerance: 0, "
                 "residualTolerance: 0}"));
  EXPECT_TRUE(Has(d, 29, "settings", "are all 0")) << Dump(d);
  EXPECT_EQ(d.size(), 1u) << Dump(d);
  d = Check(Edit(kFourBar, "{tEnd: 1, tIncr: 0.01}",
                 "{tEnd: 1, tIncr: 0.01, absoluteTolerance: -1e-12}"));
  EXPECT_TRUE(Has(d, 29, "settings", "absoluteTolerance must be 0 or positive, not -1e-12"));
}

TEST(ModelCheckTest, DistanceLengthMustBePositive) {
  auto d = Check(Edit(kFourBar, "length: L2", "length: \"L1 - 1\""));
  EXPECT_TRUE(Has(d, 18, "coupler", "length must be positive"));
}

TEST(ModelCheckTest, DimensionMustBe2Or3) {
  auto d = Check(Edit(kFourBar, "dimension: 2", "dimension: 4"));
  EXPECT_TRUE(Has(d, 3, "", "dimension must be 2 or 3"));
}

TEST(ModelCheckTest, FixedVectorsHaveUnitLength) {
  auto d = Check(Edit(kFourBar, "{name: ex, fixed: [1, 0]}", "{name: ex, fixed: [1, 1e-4]}"));
  EXPECT_TRUE(Has(d, 15, "ex", "unit length"));
  // Within 1e-9 is accepted: the nearest double to 0.6 and 0.8 are not exact either.
  d = Check(Edit(kFourBar, "{name: ex, fixed: [1, 0]}", "{name: ex, fixed: [0.6, 0.8]}"));
  EXPECT_TRUE(d.empty()) << Dump(d);
}

TEST(ModelCheckTest, TableLaws) {
  const std::string law = "law: {type: linear, value: 1.5, rate: 1}";
  auto d = Check(Edit(kFourBar, law, "law: {type: table, t: [0, 1, 1], values: [0, 1, 2]}"));
  EXPECT_TRUE(Has(d, 21, "phi", "must increase strictly"));
  d = Check(Edit(kFourBar, law, "law: {type: table, t: [0], values: [0]}"));
  EXPECT_TRUE(Has(d, 21, "phi", "at least 2 knots"));
  d = Check(Edit(kFourBar, law, "law: {type: table, t: [0, 1], values: [0, 1, 2]}"));
  EXPECT_TRUE(Has(d, 21, "phi", "2 times but 3 values"));
  d = Check(Edit(kFourBar, law, "law: {type: polynomial, coefficients: []}"));
  EXPECT_TRUE(Has(d, 21, "phi", "has no coefficients"));
}

TEST(ModelCheckTest, AxisMustExistInTheDimension) {
  auto d = Check(Edit(kFourBar, "point: C, axis: x", "point: C, axis: z"));
  EXPECT_TRUE(Has(d, 28, "Cx", "axis z does not exist in a 2D model"));
  d = Check(
      Edit(kFourBar,
           "{name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 1.5, "
           "rate: 1}}",
           "{name: phi, kind: coordinate, point: B, axis: z, law: {type: constant, value: 1}}"));
  EXPECT_TRUE(Has(d, 21, "phi", "axis z does not exist"));
}

TEST(ModelCheckTest, OrientationDriverOnlyIn3D) {
  auto d = Check(Edit(kFourBar,
                      "{name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: "
                      "1.5, rate: 1}}",
                      "{name: phi, kind: orientation, vectors: [ex, ex, ex], roll: {type: "
                      "constant, value: 0}, pitch: {type: constant, value: 0}, yaw: {type: "
                      "constant, value: 0}}"));
  EXPECT_TRUE(Has(d, 21, "phi", "an orientation driver exists only in 3D"));
}

TEST(ModelCheckTest, UniversalJointOnlyIn3D) {
  auto d = Check(Edit(kFourBar, "{name: crank, kind: distance, points: [A, B], length: L1}",
                      "{name: crank, kind: universal, points: [A, B], vectors: [ex, ex]}"));
  EXPECT_TRUE(Has(d, 17, "crank", "exists only in 3D"));
}

TEST(ModelCheckTest, SpatialAngleDriverNeedsAFixedAxis) {
  const std::string att =
      "{name: att, kind: orientation, vectors: [u, v, w], roll: {type: constant, value: 0}, "
      "pitch: {type: constant, value: 0}, yaw: {type: linear, value: 0, rate: 1}}";
  auto d = Check(Edit(kFrame, att,
                      "{name: att, kind: angle, a: ex, b: u, law: {type: "
                      "constant, value: 0}}"));
  EXPECT_TRUE(Has(d, 21, "att", "needs the axis it measures about"));
  d = Check(Edit(kFrame, att,
                 "{name: att, kind: angle, a: ex, b: u, axis: w, law: {type: "
                 "constant, value: 0}}"));
  EXPECT_TRUE(Has(d, 21, "att", "must be a fixed vector"));
  d = Check(Edit(kFourBar, "a: ex, b: [A, B],", "a: ex, b: [A, B], axis: ex,"));
  EXPECT_TRUE(Has(d, 21, "phi", "a planar angle driver takes no axis"));
}

TEST(ModelCheckTest, JointShapes) {
  auto d = Check(Edit(kFrame, "points: [O, P]}", "points: [P, P]}"));
  EXPECT_TRUE(Has(d, 13, "s", "names 'P' twice"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: revolute, points: [O, P]}"));
  EXPECT_TRUE(Has(d, 13, "s", "'vectors' must list 2"));
  d = Check(Edit(kFourBar, "{name: crank, kind: distance, points: [A, B], length: L1}",
                 "{name: crank, kind: revolute, points: [A, B], vectors: [ex, ex]}"));
  EXPECT_TRUE(Has(d, 17, "crank", "planar revolute joint takes points only"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: cylindrical, points: [O, P], vectors: [ez, w], normals: [u]}"));
  EXPECT_TRUE(Has(d, 13, "s", "'normals' must list 2 vectors"));
  d = Check(Edit(kFrame, "{name: uv, kind: dot, a: u, b: v, value: 0}",
                 "{name: uv, kind: dot, a: u, b: v, value: 1.5}"));
  EXPECT_TRUE(Has(d, 17, "uv", "lies in [-1, 1]"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: linear, target: P, terms: [[1, u]]}"));
  EXPECT_TRUE(Has(d, 13, "s", "needs a base point"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: linear, target: P, base: u, terms: [[1, u]]}"));
  EXPECT_TRUE(Has(d, 13, "s", "both points or both vectors"));
}

// --- groups -------------------------------------------------------------------------------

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

// --- synthetic models, scripts, config --------------------------------------------------------

// A clean synthetic model: the scenario and scripts in block style (a line per key).
const char* const kScenario = R"yaml(gesim: 1
name: stewart-scenario
scenario:
  numSG: 2
  dimT: 12
  dimSG: 15
  sparsity: 70
  nIntIter: 1
  pattern: random
  routines:
    - solve
    - multiply
  seed: 1
groups:
  - {name: T, size: 12}
  - {name: SG1, sparsity: 60}
  - {name: SG2, size: 20, sparsity: 50}
connections:
  - {from: T, to: SG1}
  - {from: T, to: SG2}
settings: {tEnd: 0.1, tIncr: 0.01}
scripts:
  maxThreads: 4
  threads: ["1x1", "2x1", "1x2", "2x2"]
  gpus: [0]
  backends: [dense-small, "terminal=dense-blis,structural=dense-small"]
config:
  mode: normal
  repetitions: 2
  explicitThreads: 2
  implicitThreads: 1
  backend: dense-small
  gpus: 0
  gpuInterface: device
)yaml";

TEST(ModelCheckTest, CleanSyntheticModelsHaveNoDiagnostics) {
  EXPECT_TRUE(Check(kScenario).empty()) << Dump(Check(kScenario));
  // The default DAG (no groups), and every default.
  EXPECT_TRUE(Check("gesim: 1\nscenario: {}\n").empty()) << Dump(Check("gesim: 1\nscenario: {}\n"));
  // numSG 0: the terminal group alone.
  auto d = Check(Edit(kScenario, "numSG: 2", "numSG: 0"));
  EXPECT_TRUE(d.empty()) << Dump(d);
}

TEST(ModelCheckTest, ScenarioNumbersOutOfRange) {
  EXPECT_TRUE(Has(Check(Edit(kScenario, "numSG: 2", "numSG: -1")), 4, "scenario",
                  "numSG must be at least 0, not -1"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "dimT: 12", "dimT: 0")), 5, "scenario",
                  "dimT must be from 1 to 20000, not 0"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "dimT: 12", "dimT: 20001")), 5, "scenario",
                  "dimT must be from 1 to 20000, not 20001"));
  EXPECT_TRUE(Check(Edit(kScenario, "dimT: 12", "dimT: 20000")).empty());
  EXPECT_TRUE(Has(Check(Edit(kScenario, "dimSG: 15", "dimSG: -3")), 6, "scenario",
                  "dimSG must be from 1 to 20000, not -3"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "sparsity: 70", "sparsity: 100")), 7, "scenario",
                  "sparsity must be from 0 to 99, not 100"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "sparsity: 70", "sparsity: -1")), 7, "scenario",
                  "sparsity must be from 0 to 99"));
  EXPECT_TRUE(Check(Edit(kScenario, "sparsity: 70", "sparsity: 99")).empty());
  EXPECT_TRUE(Has(Check(Edit(kScenario, "nIntIter: 1", "nIntIter: 0")), 8, "scenario",
                  "nIntIter must be at least 1, not 0"));
}

TEST(ModelCheckTest, ScenarioRoutinesAreKnownAndNotEmpty) {
  auto d = Check(Edit(kScenario, "    - multiply\n", "    - invert\n"));
  EXPECT_TRUE(Has(d, 12, "scenario", "unknown routine 'invert'"));
  EXPECT_TRUE(Has(d, 12, "scenario", "the routines are solve, multiply, add"));
  d = Check(Edit(kScenario, "  routines:\n    - solve\n    - multiply\n", "  routines: []\n\n\n"));
  EXPECT_TRUE(Has(d, 10, "scenario", "routines is empty"));
}

TEST(ModelCheckTest, ASyntheticModelHasNoMechanism) {
  auto d =
      Check(Edit(kScenario, "groups:\n", "points:\n  - {name: A, fixed: [0, 0, 0]}\ngroups:\n"));
  EXPECT_TRUE(Has(d, 15, "",
                  "a synthetic model (one with a scenario) solves no mechanism, so "
                  "it takes no points"));
  d = Check(Edit(kScenario, "groups:\n",
                 "constraints:\n  - {name: c, kind: distance, points: [A, B], length: 1}\n"
                 "groups:\n"));
  EXPECT_TRUE(Has(d, 15, "", "so it takes no constraints"));
}

TEST(ModelCheckTest, SyntheticGroupsOwnNothing) {
  auto d = Check(
      Edit(kScenario, "{name: SG1, sparsity: 60}", "{name: SG1, sparsity: 60, unknowns: [B]}"));
  EXPECT_TRUE(Has(d, 16, "SG1", "a group of a synthetic model owns no unknowns"));
  d = Check(
      Edit(kScenario, "{name: SG1, sparsity: 60}", "{name: SG1, sparsity: 60, equations: [c1]}"));
  EXPECT_TRUE(Has(d, 16, "SG1", "a group of a synthetic model owns no equations"));
  // An empty list owns nothing either.
  d = Check(Edit(kScenario, "{name: SG1, sparsity: 60}",
                 "{name: SG1, sparsity: 60, unknowns: [], equations: []}"));
  EXPECT_TRUE(d.empty()) << Dump(d);
}

TEST(ModelCheckTest, SyntheticGroupSizesAndSparsities) {
  EXPECT_TRUE(Has(Check(Edit(kScenario, "{name: T, size: 12}", "{name: T, size: 20001}")), 15, "T",
                  "size must be from 1 to 20000, not 20001"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "{name: SG1, sparsity: 60}", "{name: SG1, sparsity: 100}")),
                  16, "SG1", "sparsity must be from 0 to 99, not 100"));
}

TEST(ModelCheckTest, MechanismGroupsHaveNoSizeOrSparsity) {
  auto d =
      Check(Edit(kFourBar, "{name: dyad, unknowns: [C]", "{name: dyad, size: 4, unknowns: [C]"));
  EXPECT_TRUE(Has(d, 24, "dyad", "'size' is only for the groups of a synthetic model"));
  d = Check(
      Edit(kFourBar, "{name: dyad, unknowns: [C]", "{name: dyad, sparsity: 0, unknowns: [C]"));
  EXPECT_TRUE(Has(d, 24, "dyad", "'sparsity' is only for the groups of a synthetic model"));
}

TEST(ModelCheckTest, SyntheticDagUsesTheSameRulesAsMechanisms) {
  auto d = Check(Edit(kScenario, "{from: T, to: SG2}", "{from: T, to: SG3}"));
  EXPECT_TRUE(Has(d, 20, "SG3", "the connection's 'to' names an unknown group 'SG3'"));
  d = Check(Edit(kScenario, "  - {from: T, to: SG2}\n",
                 "  - {from: T, to: SG2}\n  - {from: SG2, to: T}\n"));
  EXPECT_TRUE(Has(d, 21, "T", "the connections form a cycle: T -> SG2 -> T"));
  d = Check(Edit(kScenario, "{name: SG2, size", "{name: SG1, size"));
  EXPECT_TRUE(Has(d, 17, "SG1", "duplicate group name (first defined at line 16)"));
  d = Check("gesim: 1\nscenario: {}\nconnections:\n  - {from: T, to: SG1}\n");
  EXPECT_TRUE(Has(d, 4, "", "connections are given but there are no groups"));
  EXPECT_NE(Dump(d).find("T followed by SG1..SGn"), std::string::npos) << Dump(d);
}

TEST(ModelCheckTest, ScriptsOutOfRange) {
  EXPECT_TRUE(Has(Check(Edit(kScenario, "maxThreads: 4", "maxThreads: -2")), 23, "scripts",
                  "maxThreads must be from 0 to 1024, not -2"));
  auto d = Check(Edit(kScenario, "[\"1x1\", \"2x1\", \"1x2\", \"2x2\"]",
                      "[\"1x1\", \"0x1\", \"1x0\", \"2x2\"]"));
  EXPECT_TRUE(Has(d, 24, "scripts", "threads '0x1' needs at least 1 explicit and 1 implicit"));
  EXPECT_TRUE(Has(d, 24, "scripts", "threads '1x0' needs at least 1"));
  d = Check(Edit(kScenario, "\"2x2\"]", "\"4x2\"]"));
  EXPECT_TRUE(Has(d, 24, "scripts", "threads '4x2' uses 8 threads, more than maxThreads 4"));
  d = Check(Edit(Edit(kScenario, "\"2x2\"]", "\"4x2\"]"), "maxThreads: 4", "maxThreads: 0"));
  EXPECT_TRUE(d.empty()) << Dump(d);  // 0: the machine decides
  EXPECT_TRUE(Has(Check(Edit(kScenario, "gpus: [0]", "gpus: []")), 25, "scripts", "gpus is empty"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "gpus: [0]", "gpus: [0, -1]")), 25, "scripts",
                  "a GPU count must be 0 or more, not -1"));
  d = Check(Edit(kScenario, "backends: [dense-small,", "backends: [\"\", \" \", dense-small,"));
  ASSERT_EQ(d.size(), 2u) << Dump(d);
  EXPECT_TRUE(Has(d, 26, "scripts", "a backend choice is empty"));
}

TEST(ModelCheckTest, ScriptsListedOnePerLineAreReportedAtTheirLine) {
  auto d = Check(Edit(kScenario, "  threads: [\"1x1\", \"2x1\", \"1x2\", \"2x2\"]\n",
                      "  threads:\n    - \"1x1\"\n    - \"0x2\"\n"));
  EXPECT_TRUE(Has(d, 26, "scripts", "threads '0x2'"));
}

TEST(ModelCheckTest, ConfigOutOfRange) {
  EXPECT_TRUE(Has(Check(Edit(kScenario, "mode: normal", "mode: fast")), 28, "config",
                  "unknown mode 'fast'"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "repetitions: 2", "repetitions: 0")), 29, "config",
                  "repetitions must be at least 1, not 0"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "explicitThreads: 2", "explicitThreads: 0")), 30, "config",
                  "explicitThreads must be from 1 to 1024, not 0"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "implicitThreads: 1", "implicitThreads: -1")), 31, "config",
                  "implicitThreads must be from 1 to 1024, not -1"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "backend: dense-small", "backend: \"  \"")), 32, "config",
                  "the backend choice is blank"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "  gpus: 0\n", "  gpus: -1\n")), 33, "config",
                  "gpus must be at least 0, not -1"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "  gpus: 0\n", "  gpus: 3\n")), 33, "config",
                  "gpus: 3 needs as many explicit threads (one drives each GPU), but "
                  "explicitThreads is 2"));
  EXPECT_TRUE(Check(Edit(kScenario, "  gpus: 0\n", "  gpus: 2\n")).empty());
  EXPECT_TRUE(Has(Check(Edit(kScenario, "gpuInterface: device", "gpuInterface: host")), 34,
                  "config", "unknown gpuInterface 'host'"));
}

// explicitThreads: 65536 crashed `gesim run` inside the OpenMP runtime: the thread limit is part
// of the format, refused at its line in config and scripts.
TEST(ModelCheckTest, ThreadCountsAboveTheLimitAreRefusedAtTheirLine) {
  ASSERT_EQ(kMaxThreads, 1024);  // docs/model-format.md and docs/executor.md say so
  EXPECT_TRUE(Has(Check(Edit(kScenario, "explicitThreads: 2", "explicitThreads: 65536")), 30,
                  "config", "explicitThreads must be from 1 to 1024, not 65536"));
  EXPECT_TRUE(Has(Check(Edit(kScenario, "implicitThreads: 1", "implicitThreads: 40000")), 31,
                  "config", "implicitThreads must be from 1 to 1024, not 40000"));
  auto d = Check(Edit(kScenario, "implicitThreads: 1", "implicitThreads: 513"));
  EXPECT_TRUE(
      Has(d, 31, "config", "explicitThreads x implicitThreads = 1026 threads, more than the 1024"))
      << Dump(d);
  d = Check(Edit(kScenario, "implicitThreads: 1", "implicitThreads: 512"));
  EXPECT_TRUE(d.empty()) << Dump(d);
  EXPECT_TRUE(Has(Check(Edit(kScenario, "maxThreads: 4", "maxThreads: 4096")), 23, "scripts",
                  "maxThreads must be from 0 to 1024, not 4096"));
  d = Check(Edit(Edit(kScenario, "\"2x2\"]", "\"65536x1\"]"), "maxThreads: 4", "maxThreads: 0"));
  EXPECT_TRUE(Has(d, 24, "scripts", "threads '65536x1' uses 65536 threads, more than the 1024"))
      << Dump(d);
}

TEST(ModelCheckTest, ScriptsAndConfigAreAllowedInMechanismModels) {
  const std::string text = std::string(kFourBar) +
                           "scripts: {threads: [\"1x1\", \"2x1\"], backends: [dense-small]}\n"
                           "config: {mode: normal, repetitions: 1}\n";
  auto d = Check(text);
  EXPECT_TRUE(d.empty()) << Dump(d);
  d = Check(Edit(text, "repetitions: 1", "repetitions: 0"));
  EXPECT_TRUE(Has(d, 31, "config", "repetitions must be at least 1"));
}

TEST(ModelCheckTest, ModelsBuiltInCodeAreCheckedToo) {
  // No locations: the diagnostics have line 0, but the rules are the same.
  Model m;
  m.scenario.emplace();
  m.scenario->routines = {"solve", "invert"};
  m.scenario->dim_sg = 0;
  m.config.mode = "fastest";
  Diagnostics d = CheckStructure(m);
  ASSERT_EQ(d.size(), 3u) << Dump(d);
  EXPECT_NE(Dump(d).find("unknown routine 'invert'"), std::string::npos);
  EXPECT_NE(Dump(d).find("dimSG must be from 1 to 20000, not 0"), std::string::npos);
  EXPECT_NE(Dump(d).find("unknown mode 'fastest'"), std::string::npos);
}

TEST(ModelCheckTest, DiagnosticsAreInFileOrder) {
  auto d = Check(Edit(Edit(kFourBar, "length: L3", "length: -1"), "at: [3, 2]", "at: [3, .inf]"));
  ASSERT_GE(d.size(), 2u);
  for (size_t i = 1; i < d.size(); ++i) EXPECT_LE(d[i - 1].line, d[i].line) << Dump(d);
}

}  // namespace
}  // namespace gesim::model

namespace gesim::model {
namespace {

TEST(ModelCheckTest, GroupsAutoIsForMechanismsOnly) {
  EXPECT_TRUE(Has(Check("gesim: 1\nscenario: {}\ngroups: auto\n"), 3, "",
                  "'groups: auto' decomposes a mechanism's equations"));
  // A mechanism with `groups: auto` is checked as one without groups: as many equations as
  // unknowns at least.
  const std::string planar =
      "gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n"
      "  - {name: B, at: [1, 0]}\n"
      "constraints:\n  - {name: AB, kind: distance, points: [A, B], "
      "length: 1}\ngroups: auto\n";
  EXPECT_TRUE(Has(Check(planar), 7, "", "the model has too few equations")) << Dump(Check(planar));
}

}  // namespace
}  // namespace gesim::model

namespace gesim::model {
namespace {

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
