#include <gtest/gtest.h>

#include <string>

#include "gesim/core/comma_locale_testing.h"
#include "gesim/core/error.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::synthetic {
namespace {

TEST(ScenarioModel, ThePapersStewartLikeCase) {
  ScenarioParameters p;  // numSG 6, dimT 12, dimSG 15, sparsity 70 (model::Scenario's defaults)
  const model::Model m = MakeScenarioModel(p);
  ASSERT_TRUE(m.is_synthetic());
  EXPECT_EQ(m.name, "scenario");
  EXPECT_EQ(m.scenario->num_sg, 6);
  EXPECT_EQ(m.scenario->dim_t, 12);
  EXPECT_EQ(m.scenario->dim_sg, 15);
  EXPECT_EQ(m.scenario->sparsity, 70);
  EXPECT_TRUE(m.groups.empty());  // the default DAG follows numSG
  EXPECT_NE(m.description.find("gesim new scenario --numSG 6 --dimT 12 --dimSG 15 --sparsity 70 "
                               "--nIntIter 1 --pattern random --tEnd 0.1 --tIncr 0.001 --seed 1"),
            std::string::npos)
      << m.description;
  const SyntheticSystem system = SyntheticSystem::Compile(m);
  EXPECT_EQ(system.groups().size(), 7u);
  EXPECT_EQ(system.step_count(), 100);
}

// The studio writes scenarios under the user's locale; under de_DE printf would write "0,5".
TEST(ScenarioModel, NumbersAreWrittenWithAPointUnderACommaLocale) {
  const gesim::testing::CommaDecimalLocale locale;
  ASSERT_TRUE(locale.ok()) << locale.why();
  ScenarioParameters p;
  p.t_end = 0.5;
  p.t_incr = 0.0025;
  const model::Model m = MakeScenarioModel(p);
  EXPECT_NE(m.description.find("--tEnd 0.5 --tIncr 0.0025"), std::string::npos) << m.description;
  const std::string text = model::WriteModelText(m);
  EXPECT_EQ(text.find("0,5"), std::string::npos) << text;
  const model::ReadResult back = model::ReadModelText(text);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.model.settings.t_end.value, 0.5);
  EXPECT_EQ(back.model.settings.t_incr.value, 0.0025);
  EXPECT_EQ(back.model.description, m.description);
}

TEST(ScenarioModel, ScriptsAndConfigKeepEveryModeShort) {
  const model::Model m = MakeScenarioModel({});
  EXPECT_TRUE(m.has_scripts);
  EXPECT_TRUE(m.has_config);
  EXPECT_EQ(m.scripts.threads, (std::vector<std::pair<int, int>>{{1, 1}, {2, 1}, {1, 2}}));
  EXPECT_EQ(m.scripts.gpus, std::vector<int>{0});
  ASSERT_FALSE(m.scripts.backends.empty());
  EXPECT_EQ(m.scripts.backends.front(), "dense-small");
  for (const std::string& b : m.scripts.backends) {
    EXPECT_NE(linalg::BackendRegistry::Instance().Find(b), nullptr) << b;
    EXPECT_TRUE(b == "dense-small" || b == "dense-lapack" || b == "sparse-klu") << b;
  }
  EXPECT_EQ(m.config.mode, "simple");
  EXPECT_EQ(m.config.repetitions, 2);
  EXPECT_EQ(m.config.backend, "dense-small");
}

TEST(ScenarioModel, OtherParametersAndTheirCommandLine) {
  ScenarioParameters p;
  p.scenario.num_sg = 3;
  p.scenario.dim_t = 60;
  p.scenario.pattern = Pattern::kBlock;
  p.scenario.routines = {"solve"};
  p.t_end = 1.0;
  p.t_incr = 0.01;
  p.name = "big";
  const model::Model m = MakeScenarioModel(p);
  EXPECT_EQ(m.name, "big");
  EXPECT_NE(m.description.find("--pattern block --tEnd 1 --tIncr 0.01 --seed 1 --routines solve "
                               "--name big"),
            std::string::npos)
      << m.description;
  EXPECT_EQ(SyntheticSystem::Compile(m).step_count(), 100);
}

TEST(ScenarioModel, ParametersOutOfRangeAreModelErrors) {
  ScenarioParameters p;
  p.scenario.sparsity = 100;
  EXPECT_THROW(MakeScenarioModel(p), ModelError);
  p = {};
  p.t_incr = 0.0;
  EXPECT_THROW(MakeScenarioModel(p), ModelError);
}

TEST(ScenarioModel, TheExampleFileIsWhatTheCommandWritesAndRuns) {
  const std::string path = std::string(GESIM_SOURCE_DIR) + "/models/scenario.yaml";
  model::Model on_disk = model::LoadModel(path);
  // The file lists the backends of the build that wrote it; this build may lack some.
  std::erase_if(on_disk.scripts.backends, [](const std::string& b) {
    return linalg::BackendRegistry::Instance().Find(b) == nullptr;
  });
  EXPECT_TRUE(model::SameModel(on_disk, MakeScenarioModel({})))
      << "regenerate it: gesim new scenario --numSG 6 --dimT 12 --dimSG 15 --sparsity 70 -o "
         "models/scenario.yaml";
  const SyntheticSystem system = SyntheticSystem::Compile(on_disk, path);
  ASSERT_EQ(system.groups().size(), 7u);
  SyntheticRun run(
      system,
      [](const SyntheticGroup&, const linalg::SparsityPattern&) {
        return linalg::BackendRegistry::Instance().Create("dense-small");
      },
      1);
  run.Initialise();
  for (int s = 0; s < 3; ++s) {
    run.BeginStep();
    for (int g = 0; g < 7; ++g) ASSERT_TRUE(run.RunGroup(g, nullptr)) << run.FailureMessage();
  }
}

TEST(ScenarioModel, ErrorsPointAtTheLinesTheReaderRecorded) {
  const std::string text =
      "gesim: 1\n"
      "name: bad\n"
      "scenario:\n"
      "  numSG: 2\n"
      "  dimT: 12\n"
      "  dimSG: 15\n"
      "  routines: [solve, invert]\n"
      "settings: {tEnd: 0.1, tIncr: 0.001}\n"
      "groups:\n"
      "  - {name: T}\n"
      "  - {name: A, size: 30000}\n"
      "connections:\n"
      "  - {from: T, to: A}\n";
  const model::ReadResult read = model::ReadModelText(text, "bad.yaml");
  ASSERT_TRUE(read.diagnostics.empty()) << read.diagnostics.front().Format("bad.yaml");
  try {
    SyntheticSystem::Compile(read.model, "bad.yaml");
    ADD_FAILURE() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.line(), 7) << e.what();  // the routines list (or its second entry)
  }
  model::Model fixed = read.model;
  fixed.scenario->routines = {"solve"};
  try {
    SyntheticSystem::Compile(fixed, "bad.yaml");
    ADD_FAILURE() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.line(), 11) << e.what();
    EXPECT_EQ(e.element(), "A");
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:11: error: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace gesim::synthetic
