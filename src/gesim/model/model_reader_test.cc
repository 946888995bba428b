#include "gesim/model/model_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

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
  EXPECT_EQ(m.settings.relative_tolerance.value, 1e-13);  // default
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

// A synthetic model in block style, so that every key has its own line.
const char* const kScenario = R"yaml(gesim: 1
name: scenario
scenario:
  numSG: 2
  dimT: 40
  dimSG: 30
  sparsity: 80
  nIntIter: 3
  pattern: banded
  routines:
    - multiply
    - solve
  seed: 4000000000
groups:
  - {name: T, size: 50}
  - {name: SG1, sparsity: 60}
  - {name: SG2}
connections:
  - {from: T, to: SG1}
  - {from: T, to: SG2}
settings: {tEnd: 0.5, tIncr: 0.01}
scripts:
  maxThreads: 8
  threads: ["1x1", 2x4, "10x1"]
  gpus: [0, 1]
  backends: [dense-small, "terminal=dense-blis,structural=dense-small"]
config:
  mode: normal
  repetitions: 5
  database: results.db
  explicitThreads: 2
  implicitThreads: 4
  backend: "terminal=dense-blis,structural=dense-small"
  gpus: 1
  gpuInterface: host-solve
)yaml";

TEST(ModelReaderTest, ReadsScenarioScriptsAndConfigWithTheLineOfEveryKey) {
  ReadResult r = ReadModelText(kScenario);
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  const Model& m = r.model;
  ASSERT_TRUE(m.is_synthetic());
  const Scenario& sc = *m.scenario;
  EXPECT_EQ(sc.num_sg, 2);
  EXPECT_EQ(sc.dim_t, 40);
  EXPECT_EQ(sc.dim_sg, 30);
  EXPECT_EQ(sc.sparsity, 80);
  EXPECT_EQ(sc.n_int_iter, 3);
  EXPECT_EQ(sc.pattern, Scenario::Pattern::kBanded);
  EXPECT_EQ(sc.routines, (std::vector<std::string>{"multiply", "solve"}));
  EXPECT_EQ(sc.seed, 4000000000u);  // above INT_MAX: read as unsigned
  EXPECT_EQ(sc.where.line, 4);
  EXPECT_EQ(sc.key_where.at("numSG").line, 4);
  EXPECT_EQ(sc.key_where.at("nIntIter").line, 8);
  EXPECT_EQ(sc.key_where.at("routines[1]").line, 12);
  EXPECT_EQ(sc.key_where.at("seed").line, 13);
  EXPECT_EQ(sc.key_where.at("seed").column, 9);
  ASSERT_EQ(m.groups.size(), 3u);
  EXPECT_EQ(m.groups[0].size, 50);
  EXPECT_EQ(m.groups[0].sparsity, -1);  // not written: the scenario's
  EXPECT_EQ(m.groups[1].size, 0);       // not written: dimSG
  EXPECT_EQ(m.groups[1].sparsity, 60);
  EXPECT_TRUE(m.groups[2].unknowns.empty());
  EXPECT_EQ(m.connections.size(), 2u);
  EXPECT_EQ(m.settings.t_end.value, 0.5);
  EXPECT_TRUE(m.has_scripts);
  EXPECT_EQ(m.scripts.max_threads, 8);
  EXPECT_EQ(m.scripts.threads, (std::vector<std::pair<int, int>>{{1, 1}, {2, 4}, {10, 1}}));
  EXPECT_EQ(m.scripts.gpus, (std::vector<int>{0, 1}));
  EXPECT_EQ(m.scripts.backends, (std::vector<std::string>{
                                    "dense-small", "terminal=dense-blis,structural=dense-small"}));
  EXPECT_EQ(m.scripts.key_where.at("threads[2]").line, 24);
  EXPECT_TRUE(m.has_config);
  const RunConfig& c = m.config;
  EXPECT_EQ(c.mode, "normal");
  EXPECT_EQ(c.repetitions, 5);
  EXPECT_EQ(c.database, "results.db");
  EXPECT_EQ(c.explicit_threads, 2);
  EXPECT_EQ(c.implicit_threads, 4);
  EXPECT_EQ(c.backend, "terminal=dense-blis,structural=dense-small");
  EXPECT_EQ(c.gpus, 1);
  EXPECT_EQ(c.gpu_interface, "host-solve");
  EXPECT_EQ(c.key_where.at("gpuInterface").line, 35);
}

TEST(ModelReaderTest, EmptySectionsMeanTheDefaults) {
  ReadResult r = ReadModelText("gesim: 1\nscenario: {}\nscripts:\nconfig: {}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  ASSERT_TRUE(r.model.scenario.has_value());
  const Scenario defaults;
  EXPECT_EQ(r.model.scenario->num_sg, defaults.num_sg);
  EXPECT_EQ(r.model.scenario->routines, defaults.routines);
  EXPECT_EQ(r.model.scenario->where.line, 2);
  EXPECT_TRUE(r.model.has_scripts);
  EXPECT_TRUE(r.model.has_config);
  EXPECT_EQ(r.model.scripts.gpus, std::vector<int>{0});
  EXPECT_EQ(r.model.config.mode, "simple");
  // Without the sections: no scenario, and the flags say the file did not have them.
  r = ReadModelText(kFourBar);
  EXPECT_FALSE(r.model.is_synthetic());
  EXPECT_FALSE(r.model.has_scripts);
  EXPECT_FALSE(r.model.has_config);
}

TEST(ModelReaderTest, ScenarioKeysAreCheckedWithTheirLines) {
  auto read = [](const std::string& from, const std::string& to) {
    std::string text = kScenario;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return FirstError(ReadModelText(text));
  };
  Diagnostic d = read("  dimT: 40", "  dimt: 40");
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.element, "scenario");
  EXPECT_NE(d.message.find("unknown key 'dimt' in scenario"), std::string::npos) << d.message;
  EXPECT_NE(d.hint.find("numSG, dimT, dimSG, sparsity, nIntIter, pattern, routines, seed"),
            std::string::npos)
      << d.hint;
  d = read("dimSG: 30", "dimSG: 30.5");
  EXPECT_EQ(d.line, 6);
  EXPECT_NE(d.message.find("'dimSG' must be a whole number, not '30.5'"), std::string::npos);
  EXPECT_NE(d.hint.find("write dimSG: 15"), std::string::npos) << d.hint;
  d = read("pattern: banded", "pattern: diagonal");
  EXPECT_EQ(d.line, 9);
  EXPECT_NE(d.message.find("random, banded or block, not 'diagonal'"), std::string::npos);
  d = read("seed: 4000000000", "seed: -1");
  EXPECT_EQ(d.line, 13);
  EXPECT_NE(d.message.find("'seed' must be a whole number from 0 to 4294967295"), std::string::npos)
      << d.message;
  d = read("    - solve\n", "    - [solve]\n");
  EXPECT_EQ(d.line, 12);
  EXPECT_NE(d.message.find("an entry of 'routines' must be a routine name, not a list"),
            std::string::npos)
      << d.message;
  d = FirstError(ReadModelText("gesim: 1\nscenario: [6, 12, 15]\n"));
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("'scenario' must be a map, not a list"), std::string::npos);
  EXPECT_NE(d.hint.find("scenario: {numSG: 6"), std::string::npos);
}

TEST(ModelReaderTest, ThreadsAreExIStringsAndNothingElse) {
  auto threads = [](const std::string& list) {
    return ReadModelText("gesim: 1\nscripts:\n  threads: " + list + "\n");
  };
  Diagnostic d = FirstError(threads("[[2, 1]]"));
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.element, "scripts");
  EXPECT_NE(d.message.find("must be the text \"ExI\", not the list [2, 1]"), std::string::npos)
      << d.message;
  EXPECT_NE(d.hint.find("write \"2x1\" instead"), std::string::npos) << d.hint;
  for (const char* bad : {"[\"2*1\"]", "[\"2X1\"]", "[\"x1\"]", "[\"2x\"]", "[\"2x1x1\"]",
                          "[\"-1x2\"]", "[\" 2x1\"]", "[2]", "[\"99999999999x1\"]"}) {
    d = FirstError(threads(bad));
    EXPECT_EQ(d.line, 3) << bad;
    EXPECT_NE(d.message.find("an entry of 'threads' must be \"ExI\""), std::string::npos)
        << bad << ": " << d.message;
  }
  d = FirstError(threads("\"2x1\""));
  EXPECT_NE(d.message.find("'threads' must be a list, not '2x1'"), std::string::npos) << d.message;
  ReadResult r = threads("[]");  // empty: every pair up to maxThreads
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_TRUE(r.model.scripts.threads.empty());
  d = FirstError(ReadModelText("gesim: 1\nscripts: {gpus: [0, one]}\n"));
  EXPECT_NE(d.message.find("an entry of 'gpus' must be a whole number, not 'one'"),
            std::string::npos)
      << d.message;
  d = FirstError(ReadModelText("gesim: 1\nscripts: {backend: [dense-small]}\n"));
  EXPECT_NE(d.message.find("unknown key 'backend' in scripts"), std::string::npos);
  EXPECT_NE(d.hint.find("maxThreads, threads, gpus, backends"), std::string::npos);
}

TEST(ModelReaderTest, ConfigKeysAreCheckedWithTheirLines) {
  Diagnostic d = FirstError(ReadModelText("gesim: 1\nconfig:\n  mode: simple\n  threads: 2\n"));
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.element, "config");
  EXPECT_NE(d.message.find("unknown key 'threads' in config"), std::string::npos);
  EXPECT_NE(d.hint.find("explicitThreads, implicitThreads"), std::string::npos) << d.hint;
  d = FirstError(ReadModelText("gesim: 1\nconfig:\n  mode: simple\n  repetitions: three\n"));
  EXPECT_EQ(d.line, 4);
  EXPECT_NE(d.message.find("'repetitions' must be a whole number"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nconfig: {backend: [a, b]}\n"));
  EXPECT_NE(d.message.find("'backend' must be a backend choice, not a list"), std::string::npos)
      << d.message;
  d = FirstError(ReadModelText("gesim: 1\nconfig: simple\n"));
  EXPECT_NE(d.message.find("'config' must be a map"), std::string::npos);
}

TEST(ModelReaderTest, SyntheticGroupsNeedNoUnknownsButMechanismGroupsDo) {
  ReadResult r = ReadModelText("gesim: 1\nscenario: {}\ngroups:\n  - {name: T}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  // Without a scenario the same group is a mechanism group, which lists what it owns.
  Diagnostic d = FirstError(ReadModelText("gesim: 1\ngroups:\n  - {name: T}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("a group needs 'unknowns'"), std::string::npos) << d.message;
  // The scenario may come after the groups: the file's sections are known first.
  EXPECT_TRUE(ReadModelText("gesim: 1\ngroups:\n  - {name: T}\nscenario: {}\n").ok());
  // 0 and -1 stand for "the scenario's" and cannot be written.
  d = FirstError(ReadModelText("gesim: 1\nscenario: {}\ngroups:\n  - {name: T, size: 0}\n"));
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.element, "T");
  EXPECT_NE(d.message.find("'size' must be at least 1, not 0"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nscenario: {}\ngroups:\n  - {name: T, sparsity: -1}\n"));
  EXPECT_NE(d.message.find("'sparsity' must be 0 or more, not -1"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nscenario: {}\ngroups:\n  - {name: T, size: big}\n"));
  EXPECT_NE(d.message.find("'size' must be a whole number"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nscenario: {}\ngroups:\n  - {name: T, dim: 3}\n"));
  EXPECT_NE(d.hint.find("name, unknowns, equations, size, sparsity"), std::string::npos);
}

std::string Repeat(const std::string& piece, std::size_t count) {
  std::string out;
  out.reserve(piece.size() * count);
  for (std::size_t i = 0; i < count; ++i) out += piece;
  return out;
}

// The circle of kFourBar's first lines with `length` as written.
std::string WithLength(const std::string& length) {
  return "gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n  - {name: B, at: [1, "
         "0]}\nconstraints:\n  - name: c\n    kind: distance\n    points: [A, B]\n    length: \"" +
         length + "\"\n";
}

// The expressions that crashed the reader (issue 16) are refused at their line, with a hint,
// the message quoting only the start of the expression.
TEST(ModelReaderTest, ExpressionLimitsAreLocatedErrors) {
  for (const std::string& expression :
       {Repeat("(", 19400) + "0.3" + Repeat(")", 19400), Repeat("-", 1000000) + "1",
        Repeat("1^", 4000) + "1", Repeat("abs(", 2000) + "1" + Repeat(")", 2000)}) {
    const Diagnostic d = FirstError(ReadModelText(WithLength(expression)));
    EXPECT_EQ(d.line, 10) << d.message.substr(0, 80);
    EXPECT_EQ(d.element, "c");
    EXPECT_TRUE(d.message.find("more than the limit of 10000") != std::string::npos ||
                d.message.find("nested more than 200 deep") != std::string::npos)
        << d.message.substr(0, 200);
    EXPECT_LT(d.message.size(), 200u);
    EXPECT_NE(d.hint.find("split the expression"), std::string::npos) << d.hint;
  }
  ReadResult ok = ReadModelText(WithLength(Repeat("(", 200) + "0.3" + Repeat(")", 200)));
  ASSERT_TRUE(ok.ok()) << Dump(ok.diagnostics);
  EXPECT_EQ(ok.model.constraints[0].length.value, 0.3);
}

// Bytes that are not UTF-8 in a name passed the check and broke the run's JSON (issue 16): the
// reader refuses them at their line and column, whatever string holds them.
TEST(ModelReaderTest, TextThatIsNotUtf8IsRefusedAtItsLineAndColumn) {
  struct Case {
    std::string text;
    int line, column;
  };
  const std::vector<Case> cases = {
      {"gesim: 1\nname: four\xFF"
       "bar\n",
       2, 11},
      {"gesim: 1\ndescription: \"caf\xC3\xA9 \xC3(\"\n", 2, 20},
      {"gesim: 1\ngroups:\n  - {name: g\xC0\xAF, unknowns: [], equations: []}\n", 3, 13},
      {"gesim: 1\noutputs:\n  - {name: \xED\xA0\x80, kind: coordinate, point: A, axis: x}\n", 3,
       12},
      {"# a comment \xFE\ngesim: 1\n", 1, 13},
      {"\xFF\xFEg\0", 1, 1},  // UTF-16 with its byte-order mark
  };
  for (const Case& c : cases) {
    const Diagnostic d = FirstError(ReadModelText(c.text));
    EXPECT_EQ(d.line, c.line) << c.text;
    EXPECT_EQ(d.column, c.column) << c.text;
    EXPECT_NE(d.message.find("is not UTF-8 text"), std::string::npos) << d.message;
    EXPECT_NE(d.hint.find("save the file as UTF-8"), std::string::npos) << d.hint;
  }
  // UTF-8 names, and a UTF-8 byte-order mark, read as before.
  ReadResult r = ReadModelText("\xEF\xBB\xBFgesim: 1\nname: Gelenkviereck-\xC3\xBC\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.name, "Gelenkviereck-\xC3\xBC");
}

// The counts are of items, whatever they hold: plain numbers keep the test fast (a list of
// 100 000 maps takes seconds to parse).
TEST(ModelReaderTest, SectionsOverTheElementLimitAreRefused) {
  const auto items = [](std::size_t n) {
    return "gesim: 1\ndimension: 2\nconnections: [" + Repeat("0, ", n - 1) + "0]\n";
  };
  const ReadResult over = ReadModelText(items(kMaxElementsPerSection + 1));
  Diagnostic d = FirstError(over);
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("'connections' has 100001 items, more than the limit of 100000"),
            std::string::npos)
      << d.message;
  EXPECT_EQ(over.diagnostics.size(), 1u);
  // At the limit the items are read (and each is found not to be a map).
  const ReadResult at = ReadModelText(items(kMaxElementsPerSection));
  EXPECT_EQ(at.diagnostics.size(), kMaxElementsPerSection);
  EXPECT_NE(FirstError(at).message.find("must be a map"), std::string::npos);
}

// yaml-cpp spends about 0.5 KB a value: 4 MB of "0," took 0.9 GB and 10 s before the limit.
TEST(ModelReaderTest, FilesOverTheValueLimitAreRefusedBeforeTheyAreBuilt) {
  const std::string many =
      "gesim: 1\nname: x\nparameters: [" + Repeat("0,", kMaxYamlValues) + "0]\n";
  Diagnostic d = FirstError(ReadModelText(many));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("more than 1000000 YAML values"), std::string::npos) << d.message;
  // A few lines of nested aliases (the "billion laughs") stand for 9^9 values.
  std::string laughs = "gesim: 1\na0: &a0 [" + Repeat("0, ", 8) + "0]\n";
  for (int i = 1; i <= 8; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + Repeat(prev + ", ", 8) +
              prev + "]\n";
  }
  d = FirstError(ReadModelText(laughs));
  EXPECT_NE(d.message.find("more than 1000000 YAML values"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("an alias counting as what it names"), std::string::npos);
  // One alias to a short law is fine.
  ReadResult r = ReadModelText(
      "gesim: 1\nparameters:\n  - {name: a, value: &v 2}\n  - {name: b, value: *v}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.parameters[1].value.value, 2.0);
}

TEST(ModelReaderTest, TextOverTheSizeLimitIsRefusedUnparsed) {
  const std::string big = "gesim: 1\n#" + std::string(kMaxModelFileBytes, 'x') + "\n";
  const Diagnostic d = FirstError(ReadModelText(big));
  EXPECT_NE(d.message.find("larger than the limit of 64 MiB"), std::string::npos) << d.message;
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

// /dev/zero was read forever, a FIFO opened twice could block (issue 16): files that are not
// regular are refused without reading, a regular one is read at most one byte past the limit.
TEST_F(ModelFileTest, OnlyRegularFilesAreReadAndOnlyUpToTheLimit) {
  for (const char* device : {"/dev/zero", "/dev/null"}) {
    try {
      ReadModelFileText(device);
      FAIL() << device << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
    }
  }
  const std::string fifo = (dir_ / "pipe.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(ReadModelFileText(fifo), InputError);  // at once: no writer is waited for
  ReadResult r = ReadModelFile(fifo);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_NE(r.diagnostics[0].message.find("pipe.yaml: is not a regular file"), std::string::npos);
  EXPECT_THROW(ReadModelFileText(dir_.string()), InputError);

  const std::string link = (dir_ / "link.yaml").string();
  std::filesystem::create_symlink(Write("real.yaml", "gesim: 1\nname: linked\n"), link);
  EXPECT_EQ(LoadModel(link).name, "linked");

  const std::string big = (dir_ / "big.yaml").string();
  {
    std::ofstream out(big, std::ios::binary);
    out << "gesim: 1\n#";
    const std::string chunk(1 << 20, 'x');
    for (std::size_t i = 0; i <= (kMaxModelFileBytes >> 20); ++i) out << chunk;
  }
  EXPECT_EQ(ReadModelFileText(big).size(), kMaxModelFileBytes + 1);
  try {
    LoadModel(big);
    FAIL() << "a file over the limit was loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the limit of 64 MiB"), std::string::npos)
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

namespace gesim::model {
namespace {

TEST(ModelReaderTest, GroupsAutoAsksForTheAutomaticDecomposition) {
  const std::string text =
      "gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n"
      "groups: auto\n";
  ReadResult r = ReadModelText(text);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.model.auto_groups);
  EXPECT_TRUE(r.model.groups.empty());
  EXPECT_EQ(r.model.auto_groups_where.line, 5);
  ReadResult absent = ReadModelText("gesim: 1\ndimension: 2\n");
  ASSERT_TRUE(absent.ok());
  EXPECT_FALSE(absent.model.auto_groups);
}

TEST(ModelReaderTest, GroupsAnotherWordIsAnErrorThatOffersAuto) {
  ReadResult r = ReadModelText("gesim: 1\ndimension: 2\ngroups: automatic\n");
  const Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("a list of groups or 'auto', not 'automatic'"), std::string::npos)
      << d.message;
  EXPECT_NE(d.hint.find("groups: auto"), std::string::npos) << d.hint;
}

}  // namespace
}  // namespace gesim::model

namespace gesim::model {
namespace {

// A context model: a 2D mechanism with one parameter.
Model ElementContext() {
  ReadResult r = ReadModelText(
      "gesim: 1\ndimension: 2\nparameters:\n  - {name: L, value: 0.5}\npoints:\n"
      "  - {name: A, fixed: [0, 0]}\n");
  EXPECT_TRUE(r.ok());
  return r.model;
}

TEST(ReadElementText, ReadsOneItemWithTheContextsDimensionAndParameters) {
  const Model context = ElementContext();
  ReadResult r = ReadElementText(context, "points", "{name: B, at: [2*L, L]}");
  ASSERT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : r.diagnostics[0].message);
  ASSERT_EQ(r.model.points.size(), 1u);
  EXPECT_EQ(r.model.points[0].name, "B");
  EXPECT_EQ(r.model.points[0].at[0].value, 1.0);
  EXPECT_EQ(r.model.points[0].at[0].text, "2*L");
  EXPECT_TRUE(r.model.parameters.empty());  // the item alone

  r = ReadElementText(context, "parameters", "{name: M, value: L + 1}");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.model.parameters.size(), 1u);
  EXPECT_EQ(r.model.parameters[0].value.value, 1.5);

  // A 3D point in the 2D model: the file's coordinate count rule.
  EXPECT_FALSE(ReadElementText(context, "points", "{name: C, at: [0, 0, 1]}").ok());
  EXPECT_THROW(ReadElementText(context, "settings", "{tEnd: 1}"), Error);
}

// The same item gives the same message and hint as in a file.
TEST(ReadElementText, ABadItemGetsTheMessageOfTheFile) {
  const Model context = ElementContext();
  const std::string items[][2] = {
      {"constraints", "{name: AB, kind: distance, points: [A, B], lenght: 1}"},
      {"drivers", "{name: d, kind: coordinate, point: A, axis: w, law: {type: linear}}"},
      {"points", "{name: B, at: [0, 1], fixed: [0, 1]}"},
      {"parameters", "{name: pi, value: 3}"},
      {"outputs", "{name: o, kind: nonsense}"},
      {"points", "{name: B, at: [0, q]}"},
  };
  for (const auto& [section, item] : items) {
    // The file with the item in its section (points and parameters already have one).
    std::string text = "gesim: 1\ndimension: 2\nparameters:\n  - {name: L, value: 0.5}\n";
    if (section == "parameters") text += "  - " + item + "\n";
    text += "points:\n  - {name: A, fixed: [0, 0]}\n";
    if (section == "points") text += "  - " + item + "\n";
    if (section != "parameters" && section != "points") text += section + ":\n  - " + item + "\n";
    const ReadResult in_file = ReadModelText(text);
    const ReadResult alone = ReadElementText(context, section, item);
    ASSERT_FALSE(in_file.ok()) << item;
    ASSERT_FALSE(alone.ok()) << item;
    EXPECT_EQ(alone.diagnostics[0].message, in_file.diagnostics[0].message) << item;
    EXPECT_EQ(alone.diagnostics[0].hint, in_file.diagnostics[0].hint) << item;
    EXPECT_EQ(alone.diagnostics[0].line, 1) << item;
  }
  // Text that is not YAML: the file's malformed-YAML message.
  const ReadResult malformed = ReadElementText(context, "points", "{name: B, at: [0, 1}");
  ASSERT_FALSE(malformed.ok());
  EXPECT_NE(malformed.diagnostics[0].message.find("malformed YAML"), std::string::npos);
}

}  // namespace
}  // namespace gesim::model
