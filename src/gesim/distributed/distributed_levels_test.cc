// Distributed levels in one process without MPI (a session of one rank): the step loop of
// ExecuteDistributedLevels (forced) against exec::Execute, bit for bit, and the decision that one
// rank does not pay. The same over 3 ranks: tests/cli_mpi_levels_test.cc.
#include "gesim/distributed/distributed_levels.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/exec/synthetic_workload.h"

namespace gesim::distributed {
namespace {

synthetic::SyntheticSystem Scenario() {
  model::Model m;
  m.name = "levels";
  model::Scenario s;
  s.num_sg = 5;
  s.dim_t = 40;
  s.dim_sg = 24;
  s.sparsity = 50;
  s.seed = 11;
  s.routines = {"solve", "multiply", "add"};
  m.scenario = s;
  m.settings.t_end = 0.006;
  m.settings.t_incr = 0.001;
  return synthetic::SyntheticSystem::Compile(m);
}

exec::ExecutionOptions Options(int explicit_threads) {
  exec::ExecutionOptions o;
  o.configuration.explicit_threads = explicit_threads;
  o.configuration.implicit_threads = 1;
  o.configuration.backend = "dense-small";
  o.allow_oversubscription = true;
  return o;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class DistributedLevelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr) {
      GTEST_SKIP() << "started under an MPI launcher; this test is for a plain process";
    }
  }
  int argc_ = 0;
  char** argv_ = nullptr;
};

TEST_F(DistributedLevelsTest, ForcedOnOneRankEqualsTheExecutorBitForBit) {
  exec::SyntheticWorkload serial(Scenario());
  const exec::ExecutionResult expected = exec::Execute(serial, Options(1));
  ASSERT_TRUE(expected.ok);
  const std::vector<double> state = serial.State();
  ASSERT_EQ(state.size(), 6u);
  MpiSession session(&argc_, &argv_);
  for (int threads : {1, 2, 3}) {
    exec::SyntheticWorkload w(Scenario());
    const run::SyntheticExecution run =
        ExecuteDistributedLevels(session, w, Options(threads), LevelsPolicy::kAlways);
    ASSERT_TRUE(run.result.ok) << run.result.failure;
    EXPECT_EQ(run.result.steps, 6);
    EXPECT_TRUE(SameBits(run.checksums, state)) << threads << " threads";
    // Every group ran every step: each routine's calls equal the executor's.
    for (std::size_t g = 0; g < state.size(); ++g) {
      EXPECT_EQ(run.result.group_times[g].calls, expected.group_times[g].calls) << g;
      EXPECT_GT(run.result.group_wall_seconds[g], 0.0);
    }
    const auto json = nlohmann::json::parse(run.distribution_json);
    EXPECT_EQ(json["ranks"], 1);
    EXPECT_EQ(json["distributed"], true);
    EXPECT_EQ(json["owners"], nlohmann::json(std::vector<int>(6, 0)));
    EXPECT_DOUBLE_EQ(json["predicted"]["gain"].get<double>(), 1.0);  // nothing to split
    EXPECT_NE(run.note.find("forced on 1 ranks"), std::string::npos) << run.note;
  }
}

TEST_F(DistributedLevelsTest, OneRankDoesNotPayAndRunsAsTheExecutorDoes) {
  exec::SyntheticWorkload serial(Scenario());
  ASSERT_TRUE(exec::Execute(serial, Options(1)).ok);
  MpiSession session(&argc_, &argv_);
  exec::SyntheticWorkload w(Scenario());
  const run::SyntheticExecution run =
      ExecuteDistributedLevels(session, w, Options(1), LevelsPolicy::kWhenItPays);
  ASSERT_TRUE(run.result.ok);
  EXPECT_EQ(run.result.steps, 6);
  EXPECT_TRUE(SameBits(run.checksums, serial.State()));
  EXPECT_NE(run.note.find("do not pay on 1 ranks"), std::string::npos) << run.note;
  EXPECT_EQ(nlohmann::json::parse(run.distribution_json)["distributed"], false);
}

TEST_F(DistributedLevelsTest, RefusesGpus) {
  MpiSession session(&argc_, &argv_);
  exec::SyntheticWorkload w(Scenario());
  exec::ExecutionOptions o = Options(1);
  o.configuration.gpus = 1;
  EXPECT_THROW(ExecuteDistributedLevels(session, w, o, LevelsPolicy::kAlways), ArgumentError);
}

}  // namespace
}  // namespace gesim::distributed
