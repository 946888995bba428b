#include "gesim/store/results_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/store/sqlite_connection.h"
#include "gesim/store/store_test_support.h"

namespace gesim::store {
namespace {

// Two machines, two models (one with a failed run), training samples: written by Database.
std::string WriteSampleDatabase() {
  const std::string path = FreshTestFolder() + "/results.db";
  const ModelRecord alpha = SampleModel("alpha"), beta = SampleModel("beta");
  {
    Database a = Database::Open(path, MachineA());
    a.StoreModel(alpha);
    a.InsertRun(SampleRun(alpha, "s1", 0, 1));
    a.InsertRun(SampleRun(alpha, "s1", 1, 1));
    a.InsertRun(SampleRun(alpha, "s1", 0, 2));
    RunRecord failed = SampleRun(alpha, "s1", 1, 2);
    failed.ok = false;
    failed.failure = "no convergence";
    a.InsertRun(failed);
    a.InsertTrainingSamples("job-a", {SampleTraining("solve", 10), SampleTraining("add", 20)});
  }
  {
    Database b = Database::Open(path, MachineB());
    RunRecord mechanism = SampleRun(beta, "s2", 0, 1);
    mechanism.scenario = "";
    b.InsertRun(mechanism);
  }
  return path;
}

TEST(ResultsReaderTest, ReadsWhatTheDatabaseStored) {
  const ResultsReader reader = ResultsReader::Open(WriteSampleDatabase());
  EXPECT_EQ(reader.Models(), (std::vector<std::string>{"alpha", "beta"}));
  const std::string scenario = "numSG=6 dimT=12 dimSG=15 sparsity=70 nIntIter=1 pattern=random";
  EXPECT_EQ(reader.Scenarios(), (std::vector<std::string>{"", scenario}));

  const std::vector<RunRow> all = reader.Runs({});
  ASSERT_EQ(all.size(), 5u);
  const RunRecord expected = SampleRun(SampleModel("alpha"), "s1", 1, 1);
  EXPECT_EQ(all[1].model, "alpha");
  EXPECT_EQ(all[1].scenario, scenario);
  EXPECT_EQ(all[1].configuration, expected.key.configuration);
  EXPECT_EQ(all[1].mode, "normal");
  EXPECT_EQ(all[1].sweep, "s1");
  EXPECT_EQ(all[1].repetition, 1);
  EXPECT_EQ(all[1].steps, expected.steps);
  EXPECT_EQ(all[1].wall_seconds, expected.wall_seconds);
  EXPECT_EQ(all[1].machine, "node-a");
  EXPECT_FALSE(all[1].created.empty());
  EXPECT_FALSE(all[3].ok);
  EXPECT_EQ(all[3].failure, "no convergence");
  EXPECT_EQ(all[4].machine, "node-b");  // every machine's runs

  // Filters: by model, and scenario "" for the mechanism runs.
  EXPECT_EQ(reader.Runs({.model = "alpha"}).size(), 4u);
  const std::vector<RunRow> mechanisms = reader.Runs({.scenario = ""});
  ASSERT_EQ(mechanisms.size(), 1u);
  EXPECT_EQ(mechanisms[0].model, "beta");
  EXPECT_TRUE(reader.Runs({.model = "beta", .scenario = scenario}).empty());
}

TEST(ResultsReaderTest, ConfigurationTimesCountOnlySuccessfulRuns) {
  const ResultsReader reader = ResultsReader::Open(WriteSampleDatabase());
  const std::vector<ConfigurationRow> rows = reader.Configurations({.model = "alpha"});
  ASSERT_EQ(rows.size(), 2u);
  const RunRecord e1r0 = SampleRun(SampleModel("alpha"), "s1", 0, 1);
  const RunRecord e1r1 = SampleRun(SampleModel("alpha"), "s1", 1, 1);
  const RunRecord e2r0 = SampleRun(SampleModel("alpha"), "s1", 0, 2);
  EXPECT_EQ(rows[0].key, e1r0.key.configuration);
  EXPECT_EQ(rows[0].explicit_threads, 1);
  EXPECT_EQ(rows[0].backend, "dense-blis");
  EXPECT_EQ(rows[0].gpu_interface, "host-solve");
  EXPECT_EQ(rows[0].runs, 2);
  EXPECT_DOUBLE_EQ(rows[0].best_seconds, e1r0.wall_seconds);
  EXPECT_DOUBLE_EQ(rows[0].worst_seconds, e1r1.wall_seconds);
  EXPECT_DOUBLE_EQ(rows[0].mean_seconds, (e1r0.wall_seconds + e1r1.wall_seconds) / 2);
  // The failed repetition of E=2 is not timed.
  EXPECT_EQ(rows[1].runs, 1);
  EXPECT_DOUBLE_EQ(rows[1].best_seconds, e2r0.wall_seconds);
  EXPECT_DOUBLE_EQ(rows[1].worst_seconds, e2r0.wall_seconds);
}

TEST(ResultsReaderTest, GroupTimingsAndTrainingSamples) {
  const ResultsReader reader = ResultsReader::Open(WriteSampleDatabase());
  const std::vector<RunRow> runs = reader.Runs({});
  const std::vector<GroupTimingRow> timings = reader.GroupTimings(runs[1].id);
  const RunRecord expected = SampleRun(SampleModel("alpha"), "s1", 1, 1);
  ASSERT_EQ(timings.size(), expected.groups.size());
  EXPECT_EQ(timings[0].group, "SG1");
  EXPECT_EQ(timings[0].routine, "factorisation");
  EXPECT_EQ(timings[1].routine, "solve");
  EXPECT_EQ(timings[3].group, "SG2");
  EXPECT_EQ(timings[0].seconds, expected.groups[0].seconds);
  EXPECT_EQ(timings[0].calls, expected.groups[0].calls);
  EXPECT_TRUE(reader.GroupTimings(runs.back().id + 100).empty());

  const std::vector<TrainingSampleRow> samples = reader.TrainingSamples();
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].machine, "node-a");
  EXPECT_EQ(samples[0].job, "job-a");
  EXPECT_EQ(samples[0].sample.routine, "solve");
  EXPECT_EQ(samples[1].sample.size, 20);
  EXPECT_EQ(samples[1].sample.seconds, SampleTraining("add", 20).seconds);
}

TEST(ResultsReaderTest, RefusesWhatIsNotAGesimDatabaseAndCreatesNothing) {
  const std::string folder = FreshTestFolder();
  const std::string missing = folder + "/missing.db";
  try {
    ResultsReader::Open(missing);
    FAIL() << "opened a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such database"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(missing));

  const std::string other = folder + "/other.db";
  {
    SqliteConnection db(other, kDefaultBusyTimeout);
    db.Execute("CREATE TABLE notes (text TEXT)", "making another program's database");
  }
  try {
    ResultsReader::Open(other);
    FAIL() << "opened another program's database";
  } catch (const InputError& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("not a gesim results database"), std::string::npos) << why;
    EXPECT_NE(why.find("a normal, training or autotuning run wrote"), std::string::npos) << why;
    EXPECT_EQ(why.find("--"), std::string::npos) << why;  // the library names no CLI flag
  }
}

}  // namespace
}  // namespace gesim::store
