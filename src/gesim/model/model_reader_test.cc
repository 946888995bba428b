#include "gesim/model/model_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "gesim/core/error.h"

namespace gesim::model {
namespace {

std::string Dump(const Diagnostics& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.Format("t.yaml") + "\n";
  return out;
}

// The first error, after asserting there is one.
Diagnostic FirstError(const ReadResult& r) {
  EXPECT_FALSE(r.ok());
  for (const Diagnostic& d : r.diagnostics) {
    if (d.severity == Diagnostic::Severity::kError) return d;
  }
  return {};
}

const char* const kFourBar = R"yaml(gesim: 1
name: four-bar
description: a planar four-bar
dimension: 2
parameters:
  - {name: L1, value: 1.0}
  - {name: L2, value: "2*L1"}
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [0, L1]}
  - name: C
    at: [L2, 1e-3]
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: L1}
drivers:
  - {name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 0, rate: 6.283185307179586}}
outputs:
  - {name: Cx, kind: coordinate, point: C, axis: y}
settings: {tEnd: 2, tIncr: 0.001, maxIterations: 7, onFailure: continue, trajectory: outputs}
)yaml";

TEST(ModelReaderTest, ReadsElementsValuesTextsAndLines) {
  ReadResult r = ReadModelText(kFourBar);
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  const Model& m = r.model;
  EXPECT_EQ(m.name, "four-bar");
  EXPECT_EQ(m.description, "a planar four-bar");
  EXPECT_EQ(m.dimension, 2);
  EXPECT_EQ(m.dimension_where.line, 4);
  ASSERT_EQ(m.parameters.size(), 2u);
  EXPECT_EQ(m.parameters[1].value.value, 2.0);
  EXPECT_EQ(m.parameters[1].value.text, "2*L1");
  EXPECT_EQ(m.parameters[0].value.text, "");  // a plain number keeps no text
  ASSERT_EQ(m.points.size(), 3u);
  EXPECT_TRUE(m.points[0].fixed);
  EXPECT_FALSE(m.points[1].fixed);
  EXPECT_EQ(m.points[1].at[1].value, 1.0);
  EXPECT_EQ(m.points[1].at[1].text, "L1");
  EXPECT_EQ(m.points[1].where.line, 10);
  EXPECT_EQ(m.points[2].where.line, 11);  // block style: the map starts at its first key
  EXPECT_EQ(m.points[2].at[0].value, 2.0);
  EXPECT_EQ(m.points[2].at[1].value, 1e-3);
  EXPECT_EQ(m.points[2].at[1].where.line, 12);
  ASSERT_EQ(m.constraints.size(), 1u);
  EXPECT_EQ(m.constraints[0].kind, Constraint::Kind::kDistance);
  EXPECT_EQ(m.constraints[0].points, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(m.constraints[0].where.line, 16);
  ASSERT_EQ(m.drivers.size(), 1u);
  const Driver& phi = m.drivers[0];
  EXPECT_EQ(phi.kind, Driver::Kind::kAngle);
  EXPECT_EQ(phi.a.vector, "ex");
  EXPECT_EQ(phi.b.from, "A");
  EXPECT_EQ(phi.b.to, "B");
  EXPECT_EQ(phi.law.type, MotionLaw::Type::kLinear);
  EXPECT_EQ(phi.law.rate.value, 2 * std::numbers::pi);  // exact: 17 digits round-trip
  ASSERT_EQ(m.outputs.size(), 1u);
  EXPECT_EQ(m.outputs[0].axis, 1);
  EXPECT_EQ(m.settings.t_end.value, 2.0);
  EXPECT_EQ(m.settings.max_iterations, 7);
  EXPECT_FALSE(m.settings.stop_on_failure);
  EXPECT_FALSE(m.settings.write_coordinates);
  EXPECT_EQ(m.settings.relative_tolerance.value, 1e-12);  // default
  EXPECT_EQ(m.settings.where.line, 21);
}

TEST(ModelReaderTest, MalformedYamlGivesTheParsersLineAndColumn) {
  ReadResult r = ReadModelText("gesim: 1\npoints:\n  - {name: A, fixed: [0, 0}\n");
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 3);
  EXPECT_GT(d.column, 0);
  EXPECT_NE(d.message.find("malformed YAML"), std::string::npos) << d.message;
}

TEST(ModelReaderTest, TypoInAKeyIsReportedWithItsLineAndTheAllowedKeys) {
  ReadResult r = ReadModelText(
      "gesim: 1\n"
      "constraints:\n"
      "  - {name: crank, kind: distance, points: [A, B], length: 1}\n"
      "  - {name: coupler, kind: distance, points: [B, C], lenght: 2}\n");
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.element, "coupler");
  EXPECT_NE(d.message.find("unknown key 'lenght'"), std::string::npos) << d.message;
  EXPECT_NE(d.hint.find("name, kind, points, length"), std::string::npos) << d.hint;
  // And the required key it replaced is missing.
  ASSERT_EQ(r.diagnostics.size(), 2u) << Dump(r.diagnostics);
  EXPECT_NE(r.diagnostics[1].message.find("needs 'length'"), std::string::npos);
}

TEST(ModelReaderTest, UnknownTopLevelSectionListsTheSections) {
  ReadResult r = ReadModelText("gesim: 1\nscenarios: {}\n");
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("unknown key 'scenarios'"), std::string::npos);
  EXPECT_NE(d.hint.find("parameters, points, vectors, constraints"), std::string::npos) << d.hint;
}

TEST(ModelReaderTest, RepeatedKeyIsReported) {
  Diagnostic d =
      FirstError(ReadModelText("gesim: 1\npoints:\n  - {name: A, at: [0, 0, 0], at: [1, 1, 1]}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("appears twice"), std::string::npos) << d.message;
}

TEST(ModelReaderTest, WrongTypesAreReported) {
  Diagnostic d = FirstError(ReadModelText(
      "gesim: 1\nconstraints:\n  - {name: c, kind: distance, points: A, length: 1}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.element, "c");
  EXPECT_NE(d.message.find("'points' must be a list of 2 point names"), std::string::npos)
      << d.message;
  d = FirstError(ReadModelText("gesim: 1\npoints:\n  - {name: A, fixed: [0, [1], 0]}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("must be a number or an expression"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\ndimension: three\n"));
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("whole number"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\npoints: {A: 1}\n"));
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("must be a list"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nsettings: {onFailure: maybe}\n"));
  EXPECT_NE(d.message.find("stop or continue"), std::string::npos);
  d = FirstError(
      ReadModelText("gesim: 1\ndrivers:\n  - {name: d, kind: coordinate, point: P, axis: w, "
                    "law: {type: constant, value: 0}}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("x, y or z"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nconstraints:\n  - {name: c, kind: distanse}\n"));
  EXPECT_NE(d.message.find("unknown constraint kind 'distanse'"), std::string::npos);
  EXPECT_NE(d.hint.find("distance, unit, dot"), std::string::npos);
  d = FirstError(ReadModelText(
      "gesim: 1\ndrivers:\n  - {name: d, kind: distance, points: [A, B], law: {type: sine}}\n"));
  EXPECT_NE(d.message.find("unknown motion law type 'sine'"), std::string::npos);
}

TEST(ModelReaderTest, WrongArrayLengthMustEqualTheDimension) {
  Diagnostic d =
      FirstError(ReadModelText("gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n  - "
                               "{name: B, at: [0, 0, 1]}\n"));
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.element, "B");
  EXPECT_NE(d.message.find("has 3 entries but the model's dimension is 2"), std::string::npos)
      << d.message;
}

TEST(ModelReaderTest, BadExpressionsAndUnknownParametersAreReported) {
  Diagnostic d = FirstError(
      ReadModelText("gesim: 1\nparameters:\n  - {name: L1, value: 1}\nconstraints:\n"
                    "  - {name: c, kind: distance, points: [A, B], length: \"2*L3\"}\n"));
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.element, "c");
  EXPECT_NE(d.message.find("unknown parameter 'L3'"), std::string::npos) << d.message;
  EXPECT_NE(d.hint.find("define 'L3' under parameters"), std::string::npos) << d.hint;
  d = FirstError(ReadModelText("gesim: 1\nparameters:\n  - {name: L1, value: \"(1 + \"}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("unexpected end of expression"), std::string::npos) << d.message;
}

TEST(ModelReaderTest, ParametersMayUseEarlierParametersOnly) {
  ReadResult r = ReadModelText(
      "gesim: 1\nparameters:\n  - {name: a, value: 2}\n  - {name: b, value: \"a^2 + 1\"}\n"
      "  - {name: c, value: \"b*a\"}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.parameters[2].value.value, 10.0);
  Diagnostic d = FirstError(ReadModelText(
      "gesim: 1\nparameters:\n  - {name: b, value: \"2*a\"}\n  - {name: a, value: 1}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.hint.find("evaluated in order"), std::string::npos) << d.hint;
}

TEST(ModelReaderTest, ReservedParameterNamesAreRejected) {
  Diagnostic d = FirstError(ReadModelText("gesim: 1\nparameters:\n  - {name: pi, value: 3}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("reserved"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nparameters:\n  - {name: \"my length\", value: 3}\n"));
  EXPECT_NE(d.message.find("word usable in expressions"), std::string::npos);
}

TEST(ModelReaderTest, OverridesReplaceParametersBeforeEvaluation) {
  ReadResult r = ReadModelText(kFourBar, "t.yaml", {{"L1", 0.25}});
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.parameters[0].value.value, 0.25);
  EXPECT_EQ(r.model.parameters[0].value.text, "");
  EXPECT_EQ(r.model.parameters[1].value.value, 0.5);  // L2 = 2*L1 sees the override
  EXPECT_EQ(r.model.constraints[0].length.value, 0.25);
  r = ReadModelText(kFourBar, "t.yaml", {{"L9", 1.0}});
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.element, "L9");
  EXPECT_NE(d.message.find("no parameter 'L9'"), std::string::npos);
  EXPECT_NE(d.hint.find("L1, L2"), std::string::npos);
}

TEST(ModelReaderTest, AngleOfADotConstraintIsStoredAsItsCosine) {
  ReadResult r = ReadModelText(
      "gesim: 1\nconstraints:\n  - {name: right, kind: dot, a: u, b: v, angle: \"pi/3\"}\n"
      "  - {name: flat, kind: dot, a: u, b: v, angle: 0}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.constraints[0].value.value, std::cos(std::numbers::pi / 3));
  EXPECT_EQ(r.model.constraints[0].value.text, "cos(pi/3)");
  EXPECT_EQ(r.model.constraints[1].value.value, 1.0);
  EXPECT_EQ(r.model.constraints[1].value.text, "cos(0)");
  Diagnostic d = FirstError(ReadModelText(
      "gesim: 1\nconstraints:\n  - {name: bad, kind: dot, a: u, b: [A, B], angle: 1}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("only meaningful between two unit vectors"), std::string::npos);
}

TEST(ModelReaderTest, LinearTermsAndOperands) {
  ReadResult r = ReadModelText(
      "gesim: 1\nconstraints:\n"
      "  - {name: Bdef, kind: linear, target: B, base: P, terms: [[b1, u], [0.5, [P, Q]]]}\n"
      "parameters:\n  - {name: b1, value: 2}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  const Constraint& c = r.model.constraints[0];
  EXPECT_EQ(c.target, "B");
  EXPECT_EQ(c.base, "P");
  ASSERT_EQ(c.terms.size(), 2u);
  EXPECT_EQ(c.coefficients[0].value, 2.0);  // parameters are read first, whatever the order
  EXPECT_EQ(c.terms[0].vector, "u");
  EXPECT_EQ(c.terms[1].from, "P");
  EXPECT_EQ(c.terms[1].to, "Q");
  EXPECT_EQ(c.coefficients[1].value, 0.5);
}

TEST(ModelReaderTest, FormatVersionIsRequiredAndChecked) {
  Diagnostic d = FirstError(ReadModelText("name: x\n"));
  EXPECT_EQ(d.line, 1);
  EXPECT_NE(d.message.find("format version is missing"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 2\n"));
  EXPECT_EQ(d.line, 1);
  EXPECT_NE(d.message.find("unsupported format version 2"), std::string::npos);
  d = FirstError(ReadModelText("- a\n- b\n"));
  EXPECT_NE(d.message.find("must be a YAML map"), std::string::npos);
}

TEST(ModelReaderTest, DiagnosticsComeInFileOrder) {
  ReadResult r = ReadModelText(
      "gesim: 1\nsettings: {tEnd: x}\npoints:\n  - {name: A, fixed: [0, 0, 0], colour: red}\n");
  ASSERT_EQ(r.diagnostics.size(), 2u) << Dump(r.diagnostics);
  EXPECT_EQ(r.diagnostics[0].line, 2);
  EXPECT_EQ(r.diagnostics[1].line, 4);
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gesim_model_reader_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ModelFileTest, LoadModelReadsAFile) {
  Model m = LoadModel(Write("ok.yaml", kFourBar));
  EXPECT_EQ(m.name, "four-bar");
  EXPECT_TRUE(ReadModelFile(Write("ok2.yaml", kFourBar)).ok());
}

TEST_F(ModelFileTest, LoadModelThrowsModelErrorWithFileLineAndElement) {
  const std::string path =
      Write("bad.yaml",
            "gesim: 1\nconstraints:\n  - {name: crank, kind: distance, points: [A, B], "
            "lenght: 1}\n");
  try {
    LoadModel(path);
    FAIL() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.element(), "crank");
    EXPECT_NE(std::string(e.what()).find(path + ":3: error: 'crank': unknown key 'lenght'"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ModelFileTest, UnreadableFileIsAnInputErrorOrOneDiagnostic) {
  const std::string missing = (dir_ / "missing.yaml").string();
  EXPECT_THROW(LoadModel(missing), InputError);
  ReadResult r = ReadModelFile(missing);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].line, 0);
  EXPECT_NE(r.diagnostics[0].message.find("missing.yaml"), std::string::npos);
}

}  // namespace
}  // namespace gesim::model
