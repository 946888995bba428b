#include "gesim/run/simple_run.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/exec/synthetic_workload.h"
#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_file.h"
#include "gesim/output/trajectory_hdf5.h"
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
      EXPECT_EQ(std::stod(line.substr(start, comma - start)), rows[k++]);  // the CSV round-trips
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

// The rows the file gets with trajectoryEvery and trajectoryLevels are the ones on_row sees and
// the in-memory rows: the steps 0, 3, 6, 9, 10 and only the positions.
TEST(SimpleRun, EveryAndLevelsGoToTheFileOnRowAndTheMemoryAlike) {
  const std::string folder = FreshTestFolder();
  model::Model m = SmallMechanism();
  m.settings.trajectory_every = 3;
  m.settings.trajectory_levels = {true, false, false};
  const RunnableModel model = RunnableModel::Compile(m, folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  std::vector<int> steps;
  std::vector<double> streamed, kept;
  options.on_row = [&](int step, std::span<const double> row) {
    steps.push_back(step);
    streamed.insert(streamed.end(), row.begin(), row.end());
  };
  int columns = 0;
  options.on_end = [&](const output::TrajectoryRecorder& r, const output::RunStatistics&) {
    columns = r.columns();
    for (int i = 0; i < r.rows(); ++i) kept.insert(kept.end(), r.row(i).begin(), r.row(i).end());
  };
  const SimpleRunOutcome outcome = RunSimple(model, options);
  ASSERT_EQ(outcome.status, "ok") << outcome.failure;
  EXPECT_EQ(steps, (std::vector<int>{0, 3, 6, 9, 10}));
  EXPECT_EQ(kept, streamed);
  const output::TrajectoryTable file = output::ReadTrajectoryCsv(outcome.trajectory_path);
  ASSERT_EQ(file.rows(), 5u);
  ASSERT_EQ(static_cast<int>(file.names.size()), columns);
  for (std::size_t c = 1; c < file.names.size(); ++c) {
    EXPECT_EQ(file.names[c].substr(0, 2), "q:") << file.names[c];
  }
  for (std::size_t r = 0; r < file.rows(); ++r) {
    for (std::size_t c = 0; c < file.names.size(); ++c) {
      EXPECT_EQ(file.columns[c][r], streamed[r * file.names.size() + c]);
    }
    EXPECT_NEAR(file.columns[0][r], 0.01 * steps[r], 1e-12);
  }
  EXPECT_NE(outcome.summary_json.find("\"trajectory\": \"trajectory.csv\""), std::string::npos);
}

// Without keep_rows on_end sees no rows (the design study's case): memory independent of the
// steps, while on_row still gets every row.
TEST(SimpleRun, WithoutKeepRowsOnEndSeesNoRows) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(SmallMechanism(), folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  options.keep_rows = false;
  int rows_seen = -1, capacity = -1, streamed = 0;
  options.on_row = [&](int, std::span<const double>) { ++streamed; };
  options.on_end = [&](const output::TrajectoryRecorder& r, const output::RunStatistics&) {
    rows_seen = r.rows();
    capacity = r.capacity();
  };
  ASSERT_EQ(RunSimple(model, options).status, "ok");
  EXPECT_EQ(rows_seen, 0);
  EXPECT_EQ(capacity, 0);
  EXPECT_EQ(streamed, 11);
}

// A cancel mid-run: the temporary file is removed, an earlier trajectory too, summary.json
// says stopped.
TEST(SimpleRun, ACancelledRunLeavesNoTrajectoryAndNoTemporaryFile) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(SmallMechanism(), folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  ASSERT_EQ(RunSimple(model, options).status, "ok");  // an earlier result in the folder
  std::atomic<bool> cancel{false};
  options.cancel = &cancel;
  bool temporary_seen = false;
  options.on_step = [&](int step, double) {
    for (const auto& e : std::filesystem::directory_iterator(options.out_dir)) {
      temporary_seen =
          temporary_seen || e.path().filename().string().find("trajectory.csv.tmp.") == 0;
    }
    if (step == 4) cancel = true;
  };
  const SimpleRunOutcome outcome = RunSimple(model, options);
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_TRUE(temporary_seen);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(options.out_dir)) {
    files.push_back(e.path().filename().string());
  }
  EXPECT_EQ(files, std::vector<std::string>{"summary.json"});
  EXPECT_NE(outcome.summary_json.find("\"trajectory\": null"), std::string::npos);
}

// Cancelled before the workload is prepared (Ctrl-C during the set-up): a summary of a run that
// never stepped, and no trajectory, rather than an internal error.
TEST(SimpleRun, ACancelBeforeTheFirstStepLeavesASummaryAndNoTrajectory) {
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(SmallMechanism(), folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/out";
  const std::atomic<bool> cancel{true};
  options.cancel = &cancel;
  const SimpleRunOutcome outcome = RunSimple(model, options);
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_EQ(outcome.status, "stopped");
  EXPECT_EQ(outcome.steps_completed, 0);
  EXPECT_TRUE(std::filesystem::exists(outcome.summary_path));
  EXPECT_FALSE(std::filesystem::exists(folder + "/out/trajectory.csv"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(options.out_dir))
    ++files;
  EXPECT_EQ(files, 1u);  // summary.json only: no temporary file
}

// The same run written as trajectory.h5 and as trajectory.csv: the same names and the same
// doubles, bit for bit; summary.json names the file written, and the HDF5 file carries it.
TEST(SimpleRun, AnHdf5TrajectoryHoldsWhatTheCsvHolds) {
  const std::string folder = FreshTestFolder();
  model::Model m = SmallMechanism();
  const RunnableModel csv_model = RunnableModel::Compile(m, folder + "/m.yaml");
  m.settings.trajectory_format = "hdf5";
  const RunnableModel hdf5_model = RunnableModel::Compile(m, folder + "/m.yaml");
  SimpleRunOptions options;
  options.out_dir = folder + "/csv";
  const SimpleRunOutcome csv = RunSimple(csv_model, options);
  options.out_dir = folder + "/hdf5";
  const SimpleRunOutcome hdf5 = RunSimple(hdf5_model, options);
  ASSERT_TRUE(csv.ok() && hdf5.ok()) << csv.failure << hdf5.failure;
  EXPECT_EQ(hdf5.trajectory_path, folder + "/hdf5/trajectory.h5");
  EXPECT_EQ(nlohmann::json::parse(hdf5.summary_json)["trajectory"], "trajectory.h5");
  const output::TrajectoryTable a = output::ReadTrajectory(csv.trajectory_path);
  const output::TrajectoryTable b = output::ReadTrajectory(hdf5.trajectory_path);
  EXPECT_EQ(a.names, b.names);
  ASSERT_EQ(a.columns.size(), b.columns.size());
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    ASSERT_EQ(a.columns[c].size(), b.columns[c].size());
    EXPECT_EQ(
        std::memcmp(a.columns[c].data(), b.columns[c].data(), a.columns[c].size() * sizeof(double)),
        0)
        << a.names[c];
  }
  // The file keeps the summary as it was before the file's own last write was timed.
  nlohmann::json kept = nlohmann::json::parse(
      output::ReadTrajectoryHdf5Attributes(hdf5.trajectory_path).summary_json);
  nlohmann::json written = nlohmann::json::parse(hdf5.summary_json);
  kept["timings"].erase("write_s");
  written["timings"].erase("write_s");
  EXPECT_EQ(kept, written);
}

}  // namespace
}  // namespace gesim::run
