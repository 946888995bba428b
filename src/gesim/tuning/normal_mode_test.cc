#include "gesim/tuning/normal_mode.h"

#include <gtest/gtest.h>

#include <set>

#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::tuning {
namespace {

ConfigurationSpace TwoByTwo(const model::Model& m) {
  SpaceContext context = MachineSpaceContext();
  context.logical_cores = 2;  // the same four configurations on any machine
  return EnumerateConfigurations(m.scripts, context);
}

std::set<std::pair<std::string, int>> Keys(const std::vector<store::RunRecord>& runs) {
  std::set<std::pair<std::string, int>> keys;
  for (const auto& r : runs) keys.insert({r.key.configuration, r.key.repetition});
  return keys;
}

TEST(NormalMode, StoresRepetitionsTimesConfigurationsAndASecondRunAddsNone) {
  const std::string folder = FreshTestFolder();
  const model::Model m = TinyScenario();
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  const ConfigurationSpace space = TwoByTwo(m);
  ASSERT_EQ(space.configurations.size(), 4u);
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  SweepOptions options;
  options.repetitions = 2;
  const SweepOutcome first = RunNormalSweep(model, space, db, options);
  EXPECT_EQ(first.planned, 8);
  EXPECT_EQ(first.ran, 8);
  EXPECT_EQ(first.skipped, 0);
  EXPECT_FALSE(first.cancelled);
  ASSERT_EQ(first.runs.size(), 8u);
  EXPECT_EQ(Keys(first.runs).size(), 8u);  // every (configuration, repetition) once
  for (const auto& r : first.runs) {
    EXPECT_EQ(r.key.mode, "normal");
    EXPECT_EQ(r.key.sweep, first.sweep);
    EXPECT_EQ(r.key.model_hash, model.record().hash);
    EXPECT_EQ(r.steps, 4);
    // Either it ran (timings of all three groups) or the machine refused it, as stored.
    if (r.ok) {
      EXPECT_GT(r.wall_seconds, 0.0);
      EXPECT_FALSE(r.groups.empty());
    }
  }
  ASSERT_TRUE(first.best.has_value());
  for (const auto& r : first.runs) {
    if (r.ok) {
      EXPECT_LE(first.best->wall_seconds, r.wall_seconds);
    }
  }

  const SweepOutcome second = RunNormalSweep(model, space, db, options);
  EXPECT_EQ(second.sweep, first.sweep);
  EXPECT_EQ(second.ran, 0);
  EXPECT_EQ(second.skipped, 8);
  EXPECT_EQ(second.runs.size(), 8u);
  EXPECT_EQ(db.Runs({}).size(), 8u);

  // Another repetition count is another sweep.
  options.repetitions = 1;
  EXPECT_NE(RunNormalSweep(model, space, db, options).sweep, first.sweep);
}

TEST(NormalMode, AnInterruptedSweepResumesToTheFullSetExactlyOnce) {
  const std::string folder = FreshTestFolder();
  const model::Model m = TinyScenario();
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  const ConfigurationSpace space = TwoByTwo(m);
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  std::atomic<bool> cancel{false};
  SweepOptions options;
  options.repetitions = 2;
  options.cancel = &cancel;
  options.progress = [&](const SweepProgress& p) {
    if (p.done == 3) cancel = true;  // Ctrl-C after the third run
  };
  const SweepOutcome interrupted = RunNormalSweep(model, space, db, options);
  EXPECT_TRUE(interrupted.cancelled);
  EXPECT_EQ(interrupted.ran, 3);
  EXPECT_EQ(interrupted.runs.size(), 3u);

  cancel = false;
  options.progress = nullptr;
  const SweepOutcome resumed = RunNormalSweep(model, space, db, options);
  EXPECT_FALSE(resumed.cancelled);
  EXPECT_EQ(resumed.skipped, 3);
  EXPECT_EQ(resumed.ran, 5);
  EXPECT_EQ(resumed.runs.size(), 8u);
  EXPECT_EQ(Keys(resumed.runs).size(), 8u);
  EXPECT_EQ(db.Runs({}).size(), 8u);
}

// The parts a distributed sweep is built of: the jobs run in any order (here backwards) and stored
// by the caller make the sweep RunNormalSweep makes, which then finds every one stored.
TEST(NormalMode, JobsRunInAnyOrderAndStoredByTheCallerAreTheSweep) {
  const std::string folder = FreshTestFolder();
  const model::Model m = TinyScenario();
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  const ConfigurationSpace space = TwoByTwo(m);
  SweepOptions options;
  options.repetitions = 2;
  const SweepPlan plan = PlanNormalSweep(model, space, options);
  ASSERT_EQ(plan.jobs.size(), 8u);
  EXPECT_EQ(plan.steps, 4);
  // Repetitions are the outer loop.
  EXPECT_EQ(plan.jobs[3].repetition, 0);
  EXPECT_EQ(plan.jobs[4].repetition, 1);
  EXPECT_EQ(plan.jobs[4].configuration, 0);
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  db.StoreModel(model.record());
  for (auto job = plan.jobs.rbegin(); job != plan.jobs.rend(); ++job) {
    const std::optional<store::RunRecord> record = RunSweepJob(model, space, plan, *job, options);
    ASSERT_TRUE(record.has_value());
    EXPECT_EQ(record->key.configuration, job->key.configuration);
    EXPECT_EQ(record->key.repetition, job->key.repetition);
    EXPECT_EQ(record->key.sweep, plan.sweep);
    db.InsertRun(*record);
  }
  const SweepOutcome outcome = RunNormalSweep(model, space, db, options);
  EXPECT_EQ(outcome.sweep, plan.sweep);
  EXPECT_EQ(outcome.skipped, 8);
  EXPECT_EQ(outcome.ran, 0);
  EXPECT_EQ(Keys(outcome.runs).size(), 8u);

  std::atomic<bool> cancel{true};
  options.cancel = &cancel;
  EXPECT_FALSE(RunSweepJob(model, space, plan, plan.jobs[0], options).has_value());
}

TEST(NormalMode, BestRunIgnoresFailures) {
  std::vector<store::RunRecord> runs(3);
  runs[0].wall_seconds = 2.0;
  runs[1].wall_seconds = 0.5;
  runs[1].ok = false;
  runs[2].wall_seconds = 1.0;
  ASSERT_TRUE(BestRun(runs).has_value());
  EXPECT_EQ(BestRun(runs)->wall_seconds, 1.0);
  EXPECT_FALSE(BestRun({}).has_value());
}

}  // namespace
}  // namespace gesim::tuning
