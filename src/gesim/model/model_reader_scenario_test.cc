// A synthetic model's sections (model_reader_scenario.cc), with its groups, scripts and config.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gesim/model/model_reader.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Dump;
using fixture::Edit;
using fixture::FirstError;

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

TEST(ModelReaderTest, ScenarioKeysAreCheckedWithTheirLines) {
  auto read = [](const std::string& from, const std::string& to) {
    return FirstError(ReadModelText(Edit(kScenario, from, to)));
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
  // One past the largest unsigned, and a number written with a sign, are refused alike.
  for (const char* seed : {"seed: 4294967296", "seed: +1"}) {
    d = read("seed: 4000000000", seed);
    EXPECT_EQ(d.line, 13) << seed;
    EXPECT_NE(d.message.find("'seed' must be a whole number"), std::string::npos) << d.message;
  }
  ASSERT_TRUE(ReadModelText(Edit(kScenario, "seed: 4000000000", "seed: 4294967295")).ok());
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

}  // namespace
}  // namespace gesim::model
