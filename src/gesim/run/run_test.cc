#include "gesim/run/run.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::run {
namespace {

using tuning::FreshTestFolder;
using tuning::RunnableModel;
using tuning::TinyScenario;

std::size_t StoredRuns(const std::string& path) {
  if (!std::filesystem::exists(path)) return 0;
  store::Database db = store::Database::Open(path, tuning::ThisMachineFingerprint());
  return db.Runs({}).size();
}

TEST(RunPlanTest, TheDatabaseAndTheResultsGoBesideTheModelFile) {
  model::Model m = TinyScenario();
  m.name = "tiny";
  m.config.repetitions = 5;
  const RunPlan simple = PlanRun(m, "/models/a/t.yaml", {});
  EXPECT_EQ(simple.mode, Mode::kSimple);
  EXPECT_EQ(simple.database, "");  // a simple run stores only when asked
  EXPECT_EQ(simple.out_dir, "/models/a/out/tiny");
  EXPECT_EQ(simple.repetitions, 5);  // the config's

  RunChoices choices;
  choices.store_simple = true;
  EXPECT_EQ(PlanRun(m, "/models/a/t.yaml", choices).database, "/models/a/gesim.db");

  m.config.mode = "normal";
  m.config.database = "results/r.db";
  m.config.repetitions = 0;
  const RunPlan normal = PlanRun(m, "/models/a/t.yaml", {});
  EXPECT_EQ(normal.mode, Mode::kNormal);
  EXPECT_EQ(normal.database, "/models/a/results/r.db");
  EXPECT_EQ(normal.repetitions, 1);  // at least one

  choices.mode = Mode::kTraining;
  choices.database = "/elsewhere.db";
  choices.out_dir = "here";
  const RunPlan chosen = PlanRun(m, "/models/a/t.yaml", choices);
  EXPECT_EQ(chosen.mode, Mode::kTraining);
  EXPECT_EQ(chosen.database, "/elsewhere.db");
  EXPECT_EQ(chosen.out_dir, "here");

  m.name.clear();
  m.config.mode.clear();
  m.config.database = "/abs/g.db";
  const RunPlan unnamed = PlanRun(m, "rel/crank.yaml", {});
  EXPECT_EQ(unnamed.name, "crank");
  EXPECT_EQ(unnamed.database, "/abs/g.db");
  EXPECT_EQ(unnamed.out_dir, "rel/out/crank");
}

TEST(RunPlanTest, AnUnknownModeInTheConfigSectionNamesTheFileAndTheModes) {
  model::Model m = TinyScenario();
  m.config.mode = "quick";
  try {
    PlanRun(m, "t.yaml", {});
    FAIL() << "no error";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown mode 'quick' in the config section of t.yaml; modes: simple, normal, "
              "training, autotuning");
    EXPECT_EQ(e.reason(), "unknown-mode");
  }
}

TEST(RunPrepareTest, ASimpleRunTakesOneThreadPairAndTheSweepsTheChosenOnes) {
  const RunnableModel model = RunnableModel::Compile(TinyScenario(), "t.yaml");
  RunChoices choices;
  choices.threads = {{1, 1}, {2, 1}};
  EXPECT_THROW(PrepareRun(model, PlanRun(model.model(), "t.yaml", choices)), ArgumentError);
  choices.mode = Mode::kNormal;
  choices.threads = {{1, 1}};
  choices.backends = {"dense-small"};
  const PreparedRun normal = PrepareRun(model, PlanRun(model.model(), "t.yaml", choices));
  ASSERT_EQ(normal.space.configurations.size(), 1u);
  EXPECT_EQ(normal.space.configurations.front().Key(), "E=1 I=1 backend=dense-small gpus=0");
  choices.backends = {"nosuchgroup=dense-small"};
  EXPECT_THROW(PrepareRun(model, PlanRun(model.model(), "t.yaml", choices)), ArgumentError);
}

TEST(RunPrepareTest, ARunThatCannotFitThisMachineIsRefusedUnlessAllowed) {
  model::Model m = TinyScenario(50, 20000, 20000, 4);
  const RunnableModel model = RunnableModel::Compile(m, "huge.yaml");
  RunChoices choices;
  EXPECT_THROW(PrepareRun(model, PlanRun(m, "huge.yaml", choices)), MemoryRefusalError);
  choices.allow_large = true;
  EXPECT_NO_THROW(PrepareRun(model, PlanRun(m, "huge.yaml", choices)));
}

TEST(RunExecuteTest, TheObserverReceivesEveryStepAndTheRunIsStored) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(TinyScenario(2, 8, 6, 5), folder + "/t.yaml");
  RunChoices choices;
  choices.store_simple = true;
  const PreparedRun run = PrepareRun(model, PlanRun(model.model(), model.file(), choices));
  int planned = 0;
  int last = 0;
  RunObserver observer;
  observer.on_start = [&](int steps, double, double) { planned = steps; };
  observer.on_step = [&](int step, double) { last = step; };
  const RunOutcome outcome = ExecuteRun(model, run, observer);
  EXPECT_TRUE(outcome.ok);
  EXPECT_FALSE(outcome.cancelled);
  EXPECT_EQ(planned, 5);
  EXPECT_EQ(last, 5);
  EXPECT_EQ(outcome.simple.steps_completed, 5);
  EXPECT_EQ(StoredRuns(folder + "/gesim.db"), 1u);
}

TEST(RunExecuteTest, ACancelledRunStoresNothing) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(TinyScenario(2, 8, 6, 20), folder + "/t.yaml");
  std::atomic<bool> cancel{false};
  RunObserver observer;
  observer.cancel = &cancel;
  observer.on_step = [&](int step, double) {
    if (step == 2) cancel = true;
  };
  RunChoices simple;
  simple.store_simple = true;
  const RunOutcome a =
      ExecuteRun(model, PrepareRun(model, PlanRun(model.model(), model.file(), simple)), observer);
  EXPECT_TRUE(a.cancelled);
  EXPECT_FALSE(a.ok);
  EXPECT_FALSE(a.simple.stored);
  EXPECT_EQ(StoredRuns(folder + "/gesim.db"), 0u);

  // A sweep cancelled before its first run finishes stores none of its runs.
  cancel = true;
  RunChoices normal;
  normal.mode = Mode::kNormal;
  normal.repetitions = 1;
  const RunOutcome b =
      ExecuteRun(model, PrepareRun(model, PlanRun(model.model(), model.file(), normal)), observer);
  EXPECT_TRUE(b.cancelled);
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.normal.ran, 0);
  EXPECT_EQ(StoredRuns(folder + "/gesim.db"), 0u);
}

TEST(RunExecuteTest, ANormalSweepReportsEachRunToTheObserver) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(TinyScenario(), folder + "/t.yaml");
  RunChoices choices;
  choices.mode = Mode::kNormal;
  choices.repetitions = 1;
  choices.threads = {{1, 1}};
  const PreparedRun run = PrepareRun(model, PlanRun(model.model(), model.file(), choices));
  int last_done = 0;
  int planned = 0;
  RunObserver observer;
  observer.on_run = [&](const tuning::SweepProgress& p) {
    last_done = p.done;
    planned = p.planned;
  };
  const RunOutcome outcome = ExecuteRun(model, run, observer);
  EXPECT_TRUE(outcome.ok);
  EXPECT_EQ(planned, static_cast<int>(run.space.configurations.size()));
  EXPECT_EQ(last_done, planned);
  EXPECT_EQ(StoredRuns(folder + "/gesim.db"), static_cast<std::size_t>(planned));
}

}  // namespace
}  // namespace gesim::run
