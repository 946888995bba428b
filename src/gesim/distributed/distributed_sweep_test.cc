#include "gesim/distributed/distributed_sweep.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>

#include "gesim/distributed/mpi_launch.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::distributed {
namespace {

using tuning::FreshTestFolder;
using tuning::RunnableModel;
using tuning::TinyScenario;

std::set<std::pair<std::string, int>> Keys(const std::string& database) {
  store::Database db = store::Database::Open(database, tuning::ThisMachineFingerprint());
  std::set<std::pair<std::string, int>> keys;
  for (const auto& r : db.Runs({})) keys.insert({r.key.configuration, r.key.repetition});
  return keys;
}

// Outside mpirun the session has one rank and the sweep is ExecuteRun's, resume included (the
// ranks' form is tested under mpirun by tests/cli_mpi_test.cc).
TEST(DistributedSweepTest, WithOneRankItIsTheSingleProcessSweepAndResumes) {
  if (StartedByMpiLauncher()) GTEST_SKIP() << "runs outside mpirun only";
  int argc = 0;
  char** argv = nullptr;
  MpiSession session(&argc, &argv);
  ASSERT_FALSE(session.distributed());
  const std::string folder = FreshTestFolder();
  const RunnableModel model = RunnableModel::Compile(TinyScenario(), folder + "/tiny.yaml");
  run::RunChoices choices;
  choices.mode = run::Mode::kNormal;
  choices.repetitions = 2;
  choices.threads = {{1, 1}};
  choices.database = folder + "/ranks.db";
  const run::PreparedRun ranks =
      run::PrepareRun(model, run::PlanRun(model.model(), folder + "/tiny.yaml", choices));
  choices.database = folder + "/serial.db";
  const run::PreparedRun serial =
      run::PrepareRun(model, run::PlanRun(model.model(), folder + "/tiny.yaml", choices));
  const run::RunOutcome a = ExecuteRunOverRanks(session, model, ranks, {});
  const run::RunOutcome b = run::ExecuteRun(model, serial, {});
  EXPECT_TRUE(a.ok);
  EXPECT_EQ(a.normal.sweep, b.normal.sweep);
  EXPECT_EQ(a.normal.ran, b.normal.ran);
  EXPECT_EQ(Keys(folder + "/ranks.db"), Keys(folder + "/serial.db"));
  EXPECT_EQ(Keys(folder + "/ranks.db").size(), 4u);  // 2 backends x 2 repetitions
  const run::RunOutcome again = ExecuteRunOverRanks(session, model, ranks, {});
  EXPECT_EQ(again.normal.ran, 0);
  EXPECT_EQ(again.normal.skipped, 4);
}

}  // namespace
}  // namespace gesim::distributed
