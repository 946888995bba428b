#include "gesim/tuning/training_mode.h"

#include <gtest/gtest.h>

#include <set>

#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::tuning {
namespace {

ConfigurationSpace TwoByTwo(const model::Model& m) {
  SpaceContext context = MachineSpaceContext();
  context.logical_cores = 2;
  return EnumerateConfigurations(m.scripts, context);
}

TEST(TrainingMode, PlansExactlyThePointsTheAutotunerWillAsk) {
  const model::Model m = TinyScenario(2, 8, 6);
  const RunnableModel model = RunnableModel::Compile(m, "tiny.yaml");
  const auto jobs = PlanTraining(model, TwoByTwo(m), {});
  // Per backend: T (n = 8) alone on its level (c = 1); SG1, SG2 (n = 6) at c = 1 (E = 1) and
  // c = 2 (E = 2).
  ASSERT_EQ(jobs.size(), 6u);
  std::set<std::string> keys;
  for (const auto& j : jobs) {
    keys.insert(j.key);
    EXPECT_FALSE(j.mechanism);
    EXPECT_EQ(j.implicit_threads, 1);
    EXPECT_EQ(j.sparsity, 60);
    EXPECT_EQ(j.pattern, "random");
    if (j.size == 8) {
      EXPECT_EQ(j.concurrent, 1);
    }
  }
  EXPECT_EQ(keys.size(), 6u);
  EXPECT_EQ(jobs.front().size, 6);  // small sizes first
  EXPECT_EQ(jobs.back().size, 8);
  EXPECT_NE(jobs.front().key.find("routines=solve,multiply,add"), std::string::npos);
}

TEST(TrainingMode, PassesRepeatThePlanUnderTheirOwnKeysAfterTheFirst) {
  const model::Model m = TinyScenario(2, 8, 6);
  const RunnableModel model = RunnableModel::Compile(m, "tiny.yaml");
  TrainingOptions options;
  options.passes = 3;
  const auto one = PlanTraining(model, TwoByTwo(m), {});
  const auto three = PlanTraining(model, TwoByTwo(m), options);
  ASSERT_EQ(three.size(), 3 * one.size());
  std::set<std::string> keys;
  for (std::size_t k = 0; k < three.size(); ++k) {
    keys.insert(three[k].key);
    const TrainingJob& first = one[k % one.size()];
    const std::size_t pass = k / one.size() + 1;
    // The same point, after the whole previous pass (so a disturbance rarely hits it twice).
    EXPECT_EQ(three[k].size, first.size);
    EXPECT_EQ(three[k].concurrent, first.concurrent);
    EXPECT_EQ(three[k].backend, first.backend);
    EXPECT_EQ(three[k].key, pass == 1 ? first.key : first.key + " pass=" + std::to_string(pass));
  }
  EXPECT_EQ(keys.size(), three.size());
}

TEST(TrainingMode, StoresOneTransactionPerJobAndResumes) {
  const std::string folder = FreshTestFolder();
  const model::Model m = TinyScenario(2, 8, 6);
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  const ConfigurationSpace space = TwoByTwo(m);
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  std::atomic<bool> cancel{false};
  TrainingOptions options;
  options.repetitions = 2;
  options.min_seconds = 0.0;
  options.cancel = &cancel;
  options.progress = [&](int done, int, const TrainingJob&, bool) {
    if (done == 2) cancel = true;
  };
  const TrainingOutcome interrupted = RunTraining(model, space, db, options);
  EXPECT_TRUE(interrupted.cancelled);
  EXPECT_EQ(interrupted.ran, 2);
  cancel = false;
  options.progress = nullptr;
  const TrainingOutcome resumed = RunTraining(model, space, db, options);
  EXPECT_FALSE(resumed.cancelled);
  EXPECT_EQ(resumed.planned, 6);
  EXPECT_EQ(resumed.skipped, 2);
  EXPECT_EQ(resumed.ran, 4);
  // Assembly (new values), factorisation, solve, multiply, add: five samples per job.
  const auto samples = db.TrainingSamples();
  EXPECT_EQ(samples.size(), 30u);
  for (const auto& s : samples) {
    EXPECT_GT(s.seconds, 0.0);
    EXPECT_GE(s.calls, 2);
    EXPECT_GE(s.concurrent, 1);
    EXPECT_LE(s.concurrent, 2);
  }
  EXPECT_EQ(RunTraining(model, space, db, options).ran, 0);
}

// The parts a distributed training is built of: each job timed on its own and stored by the
// caller under its key is what RunTraining then finds stored; the guard leaves out a job
// predicted slower than the limit and only that.
TEST(TrainingMode, JobsTimedOneByOneAndStoredByTheCallerAreTheTraining) {
  const std::string folder = FreshTestFolder();
  const model::Model m = TinyScenario(2, 8, 6);
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  const ConfigurationSpace space = TwoByTwo(m);
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  TrainingOptions options;
  options.repetitions = 2;
  options.min_seconds = 0.0;
  const std::vector<TrainingJob> jobs = PlanTraining(model, space, options);
  ASSERT_EQ(jobs.size(), 6u);
  std::vector<store::TrainingSample> known;
  for (const TrainingJob& job : jobs) {
    const TrainingJobResult result = RunTrainingJob(model, job, options);
    EXPECT_FALSE(result.cancelled);
    EXPECT_EQ(result.note, "");
    EXPECT_EQ(result.samples.size(), 5u) << job.key;
    db.InsertTrainingSamples(job.key, result.samples);
    known.insert(known.end(), result.samples.begin(), result.samples.end());
  }
  const TrainingOutcome outcome = RunTraining(model, space, db, options);
  EXPECT_EQ(outcome.skipped, 6);
  EXPECT_EQ(outcome.ran, 0);

  const CostModel guard = CostModel::Fit(known);
  EXPECT_FALSE(TooSlowNote(model, jobs.front(), guard, options).has_value());
  options.max_call_seconds = 0.0;  // every timed point is slower than nothing
  const std::optional<std::string> note = TooSlowNote(model, jobs.front(), guard, options);
  ASSERT_TRUE(note.has_value());
  EXPECT_EQ(note->rfind(jobs.front().key + ": left out, predicted ", 0), 0u) << *note;
}

TEST(TrainingMode, AMechanismTrainsOnItsGroupsThroughTheExecutor) {
  const std::string folder = FreshTestFolder();
  model::Model m = mechanisms::MakeMechanism("four-bar", {{"t-end", "0.01"}});
  m.scripts.max_threads = 1;
  m.scripts.threads = {{1, 1}};
  m.scripts.backends = {"dense-small", "sparse-klu"};
  const RunnableModel model = RunnableModel::Compile(m, folder + "/fb.yaml");
  SpaceContext context = MachineSpaceContext();
  const ConfigurationSpace space = EnumerateConfigurations(m.scripts, context);
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  TrainingOptions options;
  options.mechanism_steps = 5;
  const TrainingOutcome outcome = RunTraining(model, space, db, options);
  EXPECT_EQ(outcome.planned, 2);  // one job per configuration
  EXPECT_EQ(outcome.ran, 2);
  std::set<std::string> routines, backends;
  for (const auto& s : db.TrainingSamples()) {
    EXPECT_EQ(s.pattern, "mechanism");
    EXPECT_EQ(s.calls, 5);  // per time step
    EXPECT_EQ(s.size, 2);   // crank: B; dyad: C (planar points)
    routines.insert(s.routine);
    backends.insert(s.backend);
  }
  EXPECT_EQ(routines, (std::set<std::string>{"assembly", "factorisation", "solve"}));
  EXPECT_EQ(backends, (std::set<std::string>{"dense-small", "sparse-klu"}));
}

}  // namespace
}  // namespace gesim::tuning
