#include "gesim/model/model_check.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "gesim/model/model_reader.h"
#include "gesim/model/model_testing.h"
#include "gesim/model/utf8.h"

namespace gesim::model {
namespace {

using fixture::Check;
using fixture::Dump;
using fixture::Edit;
using fixture::Has;
using fixture::kFourBar;
using fixture::kFrame;

TEST(ModelCheckTest, CleanModelsHaveNoDiagnostics) {
  EXPECT_TRUE(Check(kFourBar).empty()) << Dump(Check(kFourBar));
  EXPECT_TRUE(Check(kFrame).empty()) << Dump(Check(kFrame));
}

// --- duplicate names ----------------------------------------------------------------------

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

TEST(ModelCheckTest, DimensionMustBe2Or3) {
  auto d = Check(Edit(kFourBar, "dimension: 2", "dimension: 4"));
  EXPECT_TRUE(Has(d, 3, "", "dimension must be 2 or 3"));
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
