#include "gesim/run/simple_run.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/exec/synthetic_workload.h"
#include "gesim/synthetic/synthetic_system.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::run {
namespace {

using tuning::FreshTestFolder;
using tuning::RunnableModel;
using tuning::TinyScenario;

std::size_t StoredRuns(const std::string& path) {
  store::Database db = store::Database::Open(path, tuning::ThisMachineFingerprint());
  return db.Runs({}).size();
}

// The slider-crank over 10 steps (milliseconds).
model::Model SmallMechanism() {
  model::Model m = mechanisms::MakeMechanism("slider-crank");
  m.settings.t_incr = 0.01;
  m.settings.t_end = 0.1;
  return m;
}

int LineCount(const std::string& path) {
  std::ifstream in(path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

TEST(SimpleRun, AScenarioRunsEveryStepWritesItsSummaryAndIsStoredOnce) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(TinyScenario(2, 8, 6, 5), folder + "/t.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  options.database = folder + "/gesim.db";
  int planned = 0;
  int last_step = 0;
  int calls = 0;
  options.on_start = [&](int steps, double, double) { planned = steps; };
  options.on_step = [&](int step, double) {
    last_step = step;
    ++calls;
  };
  const SimpleRunOutcome outcome = RunSimple(model, options);
  EXPECT_EQ(outcome.status, "ok");
  EXPECT_TRUE(outcome.ok());
  EXPECT_FALSE(outcome.cancelled);
  EXPECT_EQ(planned, 5);
  EXPECT_EQ(outcome.steps_planned, 5);
  EXPECT_EQ(outcome.steps_completed, 5);
  EXPECT_EQ(last_step, 5);
  EXPECT_EQ(calls, 5);
  EXPECT_TRUE(std::filesystem::exists(outcome.summary_path));
  EXPECT_TRUE(outcome.trajectory_path.empty());  // a scenario has no trajectory
  EXPECT_TRUE(outcome.stored);
  EXPECT_EQ(StoredRuns(options.database), 1u);
}

// summary.json's checksum of each group is the bits of the workload's own State() after the same
// steps through exec::Execute, independent of the thread count (a digest, read back from text).
TEST(SimpleRun, AScenariosSummaryCarriesEachGroupsChecksumToTheLastBit) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(TinyScenario(3, 8, 6, 4), folder + "/t.yaml");
  exec::SyntheticWorkload workload(*model.synthetic_system());
  exec::ExecutionOptions direct;
  direct.configuration.backend = "dense-small";
  ASSERT_TRUE(exec::Execute(workload, direct).ok);
  const std::vector<double> expected = workload.State();
  ASSERT_EQ(expected.size(), 4u);
  SimpleRunOptions options;
  options.write_files = false;
  SimpleChoices two_threads;
  two_threads.threads = std::pair{2, 1};
  options.configuration = SimpleConfiguration(model, two_threads);
  const SimpleRunOutcome outcome = RunSimple(model, options);
  ASSERT_TRUE(outcome.ok());
  const auto summary = nlohmann::json::parse(outcome.summary_json);
  ASSERT_EQ(summary["groups"].size(), expected.size());
  for (std::size_t g = 0; g < expected.size(); ++g) {
    const double got = summary["groups"][g]["checksum"].get<double>();
    EXPECT_EQ(std::memcmp(&got, &expected[g], sizeof got), 0) << g;
  }
  EXPECT_FALSE(summary.contains("distribution"));
}

// A synthetic executor replaces exec::Execute: its result, checksums, distribution object and note
// are what the summary and the outcome carry.
TEST(SimpleRun, ASyntheticExecutorRunsTheStepsAndItsDistributionIsRecorded) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(TinyScenario(2, 8, 6, 3), folder + "/t.yaml");
  SimpleRunOptions options;
  options.write_files = false;
  options.configuration = SimpleConfiguration(model);
  int called = 0;
  options.synthetic_executor = [&](exec::Workload& w, const exec::ExecutionOptions& o) {
    ++called;
    SyntheticExecution e;
    e.result = exec::Execute(w, o);
    e.checksums = {0.25, 0.5, 0.75};
    e.distribution_json = R"({"form": "levels", "ranks": 4})";
    e.note = "spread over 4 ranks";
    return e;
  };
  const SimpleRunOutcome outcome = RunSimple(model, options);
  ASSERT_TRUE(outcome.ok());
  EXPECT_EQ(called, 1);
  EXPECT_EQ(outcome.steps_completed, 3);
  EXPECT_EQ(outcome.note, "spread over 4 ranks");
  const auto summary = nlohmann::json::parse(outcome.summary_json);
  EXPECT_EQ(summary["distribution"]["ranks"], 4);
  EXPECT_EQ(summary["groups"][2]["checksum"], 0.75);
}

TEST(SimpleRun, AMechanismWritesOneTrajectoryRowPerStepAndTheStart) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(SmallMechanism(), folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  const SimpleRunOutcome outcome = RunSimple(model, options);
  ASSERT_EQ(outcome.status, "ok") << outcome.failure;
  EXPECT_FALSE(outcome.stored);  // no database given
  ASSERT_EQ(outcome.trajectory_path, options.out_dir + "/trajectory.csv");
  // A header, t = 0, then one row per step.
  EXPECT_EQ(LineCount(outcome.trajectory_path), outcome.steps_planned + 2);
  EXPECT_EQ(outcome.steps_completed, model.step_count());
}

TEST(SimpleRun, ACancelledRunIsNotStoredAndLeavesNoTrajectory) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(SmallMechanism(), folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  options.database = folder + "/gesim.db";
  // A first, finished run leaves a trajectory that the cancelled one must remove.
  ASSERT_EQ(RunSimple(model, options).status, "ok");
  std::atomic<bool> cancel{false};
  options.cancel = &cancel;
  options.on_step = [&](int step, double) {
    if (step == 2) cancel = true;
  };
  const SimpleRunOutcome outcome = RunSimple(model, options);
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_EQ(outcome.status, "stopped");
  EXPECT_FALSE(outcome.ok());
  EXPECT_EQ(outcome.steps_completed, 2);
  EXPECT_FALSE(outcome.stored);
  EXPECT_TRUE(outcome.trajectory_path.empty());
  EXPECT_FALSE(std::filesystem::exists(options.out_dir + "/trajectory.csv"));
  EXPECT_TRUE(std::filesystem::exists(outcome.summary_path));
  EXPECT_EQ(StoredRuns(options.database), 1u);  // the first run only
}

TEST(SimpleRun, AFolderThatCannotBeMadeIsNamedWithoutAnApplicationsOption) {
  const std::string folder = FreshTestFolder();
  std::ofstream(folder + "/taken") << "a file, not a folder";
  const RunnableModel model = RunnableModel::Compile(TinyScenario(), folder + "/t.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/taken";
  try {
    RunSimple(model, options);
    FAIL() << "the run went ahead";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("cannot create the output folder"), std::string::npos) << message;
    EXPECT_NE(message.find(kOutFolderAdvice), std::string::npos) << message;
    EXPECT_EQ(message.find("--out"), std::string::npos) << message;
  }
}

TEST(SimpleRun, TheConfigurationIsTheConfigSectionsUnlessTheCallerChooses) {
  model::Model m = TinyScenario();
  m.config.explicit_threads = 2;
  m.config.backend = "terminal=sparse-klu";
  m.config.gpu_interface = "host-solve";
  const RunnableModel model = RunnableModel::Compile(m, "t.yaml");
  const exec::Configuration configured = SimpleConfiguration(model);
  EXPECT_EQ(configured.explicit_threads, 2);
  EXPECT_EQ(configured.implicit_threads, 1);
  EXPECT_EQ(configured.backend, "dense-small,terminal=sparse-klu");  // the canonical text
  EXPECT_EQ(configured.gpus, 0);
  EXPECT_EQ(configured.gpu_interface, exec::GpuInterface::kHostSolve);

  SimpleChoices choices;
  choices.threads = std::pair<int, int>{1, 2};
  choices.backends = {"dense-lapack"};
  choices.gpu_interface = exec::GpuInterface::kDevice;
  const exec::Configuration chosen = SimpleConfiguration(model, choices);
  EXPECT_EQ(chosen.explicit_threads, 1);
  EXPECT_EQ(chosen.implicit_threads, 2);
  EXPECT_EQ(chosen.backend, "dense-lapack");
  EXPECT_EQ(chosen.gpu_interface, exec::GpuInterface::kDevice);

  choices.backends = {"nosuchgroup=dense-small"};
  EXPECT_THROW(SimpleConfiguration(model, choices), ArgumentError);
}

// A front end that keeps the results in memory: the rows it is given are the ones
// trajectory.csv holds (read back here as the file's text), and without files nothing is written
// while summary.json's text still comes back, equal apart from the files' own fields.
TEST(SimpleRun, InMemoryRowsEqualTheWrittenTrajectoryAndWriteFilesFalseWritesNothing) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(SmallMechanism(), folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  std::vector<double> rows;
  int columns = 0;
  options.on_end = [&](const output::TrajectoryRecorder& r, const output::RunStatistics&) {
    columns = r.columns();
    for (int i = 0; i < r.rows(); ++i) rows.insert(rows.end(), r.row(i).begin(), r.row(i).end());
  };
  const SimpleRunOutcome written = RunSimple(model, options);
  ASSERT_EQ(written.status, "ok") << written.failure;
  std::ifstream csv(written.trajectory_path);
  std::string line;
  std::getline(csv, line);  // the header
  std::size_t k = 0;
  while (std::getline(csv, line)) {
    std::size_t start = 0;
    while (start <= line.size()) {
      const std::size_t comma = std::min(line.find(',', start), line.size());
      ASSERT_LT(k, rows.size());
      EXPECT_EQ(std::stod(line.substr(start, comma - start)), rows[k++]);  // %.17g round-trips
      start = comma + 1;
    }
  }
  EXPECT_EQ(k, rows.size());
  EXPECT_EQ(static_cast<int>(rows.size()) % columns, 0);
  std::ifstream summary(written.summary_path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(summary), {}), written.summary_json);

  options.out_dir = folder + "/never";
  options.write_files = false;
  std::vector<double> again;
  options.on_end = [&](const output::TrajectoryRecorder& r, const output::RunStatistics&) {
    for (int i = 0; i < r.rows(); ++i) again.insert(again.end(), r.row(i).begin(), r.row(i).end());
  };
  const SimpleRunOutcome memory = RunSimple(model, options);
  EXPECT_EQ(memory.status, "ok");
  EXPECT_EQ(again, rows);
  EXPECT_FALSE(std::filesystem::exists(options.out_dir));
  EXPECT_TRUE(memory.summary_path.empty());
  EXPECT_TRUE(memory.trajectory_path.empty());
  EXPECT_NE(memory.summary_json.find("\"status\": \"ok\""), std::string::npos);
  EXPECT_NE(memory.summary_json.find("\"trajectory\": null"), std::string::npos);
}

}  // namespace
}  // namespace gesim::run
