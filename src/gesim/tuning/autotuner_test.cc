#include "gesim/tuning/autotuner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/training_mode.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::tuning {
namespace {

ConfigurationSpace TwoByTwo(const model::Model& m) {
  SpaceContext context = MachineSpaceContext();
  context.logical_cores = 2;
  return EnumerateConfigurations(m.scripts, context);
}

void Train(const model::Model& m, store::Database& db) {
  const RunnableModel model = RunnableModel::Compile(m, "train.yaml");
  TrainingOptions options;
  options.repetitions = 2;
  options.min_seconds = 0.0;
  RunTraining(model, TwoByTwo(m), db, options);
}

TEST(Autotuner, TrainingThenAutotuningRunsThePredictedBestAndStoresItsPrediction) {
  const std::string folder = FreshTestFolder();
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  const model::Model m = TinyScenario();
  Train(m, db);
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  const AutotuneOutcome outcome =
      Autotune(model, TwoByTwo(m), db, ThisMachineFingerprint(), AutotuneOptions{});
  EXPECT_FALSE(outcome.used_foreign);
  ASSERT_EQ(outcome.predictions.size(), 4u);
  for (std::size_t k = 0; k < outcome.predictions.size(); ++k) {
    const auto& p = outcome.predictions[k];
    ASSERT_TRUE(p.ok) << p.missing;
    EXPECT_GT(p.seconds, 0.0);
    EXPECT_NEAR(p.seconds, 4 * p.step_seconds, 1e-12 * p.seconds);  // four steps
    EXPECT_GE(p.step_seconds, p.overhead_step_seconds);
    if (k > 0) {
      EXPECT_LE(outcome.predictions[k - 1].seconds, p.seconds);  // ascending
    }
  }
  EXPECT_EQ(outcome.chosen.configuration, outcome.predictions.front().configuration);
  ASSERT_TRUE(outcome.ran);
  EXPECT_TRUE(outcome.result.ok) << outcome.result.failure;
  EXPECT_EQ(outcome.result.configuration, outcome.chosen.configuration);

  store::RunFilter filter;
  filter.mode = "autotuning";
  const auto runs = db.Runs(filter);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].key.configuration, outcome.chosen.configuration.Key());
  EXPECT_DOUBLE_EQ(runs[0].predicted_seconds, outcome.chosen.seconds);
  EXPECT_TRUE(std::isfinite(runs[0].predicted_seconds));
  EXPECT_EQ(runs[0].steps, 4);
}

TEST(Autotuner, PredictsSizesAndGroupCountsNeverTrainedOn) {
  const std::string folder = FreshTestFolder();
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  Train(TinyScenario(2, 8, 6), db);
  // Three structural groups of 7, a terminal group of 10, 70 % zeros: none of it was trained.
  const model::Model other = TinyScenario(3, 10, 7, 4, 70);
  const RunnableModel model = RunnableModel::Compile(other, folder + "/other.yaml");
  const CostModel cost = CostModel::Fit(db.TrainingSamples());
  const auto predictions = PredictSpace(model, TwoByTwo(other), cost, 4);
  ASSERT_EQ(predictions.size(), 4u);
  for (const auto& p : predictions) {
    EXPECT_TRUE(p.ok) << p.missing;
    EXPECT_GT(p.seconds, 0.0);
  }
}

TEST(Autotuner, RefusesAnotherMachinesSamplesUnlessAllowed) {
  const std::string folder = FreshTestFolder();
  const std::string path = folder + "/gesim.db";
  store::MachineFingerprint other;
  other.cpu_model = "Imaginary CPU 9000";
  other.logical_cores = 64;
  other.libraries = "dense-small=0.0";
  other.hostname = "elsewhere";
  const model::Model m = TinyScenario();
  {
    store::Database db = store::Database::Open(path, other);
    Train(m, db);
    ASSERT_FALSE(db.TrainingSamples().empty());
  }
  store::Database db = store::Database::Open(path, ThisMachineFingerprint());
  ASSERT_TRUE(db.TrainingSamples(false).empty());
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  AutotuneOptions options;
  options.run = false;
  try {
    Autotune(model, TwoByTwo(m), db, ThisMachineFingerprint(), options);
    FAIL() << "foreign samples were used";
  } catch (const ArgumentError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.reason(), "foreign-samples");
    EXPECT_NE(message.find("Imaginary CPU 9000"), std::string::npos) << message;
    EXPECT_NE(message.find("elsewhere"), std::string::npos) << message;
    EXPECT_NE(message.find(ThisMachineFingerprint().cpu_model), std::string::npos) << message;
    // The library names the quantity; each application adds its own syntax.
    EXPECT_EQ(message.find("--allow-foreign"), std::string::npos) << message;
  }
  options.allow_foreign = true;
  const AutotuneOutcome outcome =
      Autotune(model, TwoByTwo(m), db, ThisMachineFingerprint(), options);
  EXPECT_TRUE(outcome.used_foreign);
  EXPECT_TRUE(outcome.chosen.ok);
  EXPECT_FALSE(outcome.ran);
}

TEST(Autotuner, WithoutSamplesSaysToTrainFirst) {
  const std::string folder = FreshTestFolder();
  store::Database db = store::Database::Open(folder + "/gesim.db", ThisMachineFingerprint());
  const model::Model m = TinyScenario();
  const RunnableModel model = RunnableModel::Compile(m, folder + "/tiny.yaml");
  try {
    Autotune(model, TwoByTwo(m), db, ThisMachineFingerprint(), AutotuneOptions{});
    FAIL();
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.reason(), "no-training-samples");
    EXPECT_NE(std::string(e.what()).find("run the training mode first"), std::string::npos)
        << e.what();
  }
  // Samples of another backend only: no configuration of this space can be predicted.
  store::TrainingSample s;
  s.routine = "factorisation";
  s.backend = "dense-lapack";
  s.size = 10;
  s.seconds = 1e-6;
  db.InsertTrainingSamples("other", {s});
  try {
    Autotune(model, TwoByTwo(m), db, ThisMachineFingerprint(), AutotuneOptions{});
    FAIL();
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.reason(), "unpredictable");
    EXPECT_NE(std::string(e.what()).find("no training samples for"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gesim::tuning
