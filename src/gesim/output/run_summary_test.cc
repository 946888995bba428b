#include "gesim/output/run_summary.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/core/version.h"
#include "gesim/output/testing_models.h"

namespace gesim::output {
namespace {

RunSummary Example() {
  RunSummary s;
  s.status = "failures";
  s.model_name = "stewart";
  s.model_file = "models/stewart.yaml";
  s.steps = 1000;
  s.steps_completed = 1000;
  s.t_end = 1.0;
  s.t_incr = 1e-3;
  s.max_iterations = 25;
  s.stop_on_failure = false;
  s.coordinates = 102;
  s.outputs = {"leg1_length", "leg2_length"};
  GroupSummary platform;
  platform.name = "platform";
  platform.unknowns = 12;
  platform.terminal = true;
  platform.iterations_total = 3003;
  platform.iterations_mean = 3.0;
  platform.iterations_max = 4;
  platform.max_residual = 1e-15;
  GroupSummary leg;
  leg.name = "leg1";
  leg.unknowns = 15;
  leg.level = 1;
  leg.predecessors = {"platform"};
  leg.failures = 1;
  leg.max_residual = std::nan("");
  s.groups = {platform, leg};
  s.max_constraint_residual = 2e-14;
  s.failures_total = 1;
  s.failures.push_back({"leg1", 0.25, 250, 3.1e-4, 25, "no-convergence", "group 'leg1' ..."});
  s.timings.loop_s = 0.01;
  s.timings.write_s = 0.002;
  s.trajectory = "trajectory.csv";
  return s;
}

TEST(RunSummaryTest, JsonHasEveryField) {
  const auto j = nlohmann::json::parse(SummaryToJson(Example()));
  EXPECT_EQ(j["status"], "failures");
  EXPECT_EQ(j["model"]["name"], "stewart");
  EXPECT_EQ(j["model"]["file"], "models/stewart.yaml");
  EXPECT_EQ(j["steps"], 1000);
  EXPECT_EQ(j["t_incr"], 1e-3);
  EXPECT_EQ(j["settings"]["on_failure"], "continue");
  EXPECT_EQ(j["coordinates"], 102);
  EXPECT_EQ(j["outputs"].size(), 2u);
  ASSERT_EQ(j["groups"].size(), 2u);
  EXPECT_EQ(j["groups"][0]["name"], "platform");
  EXPECT_EQ(j["groups"][0]["iterations"]["total"], 3003);
  EXPECT_EQ(j["groups"][0]["iterations"]["max"], 4);
  EXPECT_EQ(j["groups"][1]["level"], 1);
  EXPECT_EQ(j["groups"][1]["predecessors"][0], "platform");
  EXPECT_TRUE(j["groups"][1]["max_residual"].is_null());  // NaN is not JSON
  EXPECT_EQ(j["failures_total"], 1);
  EXPECT_EQ(j["failures"][0]["kind"], "no-convergence");
  EXPECT_EQ(j["failures"][0]["step"], 250);
  // 1000 steps in 10 ms: 10 us per step, 100 000 steps per second.
  EXPECT_NEAR(j["timings"]["us_per_step"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["timings"]["steps_per_second"].get<double>(), 1e5, 1e-6);
  EXPECT_EQ(j["configuration"]["mode"], "simple");
  EXPECT_EQ(j["configuration"]["explicit_threads"], 1);
  EXPECT_EQ(j["configuration"]["implicit_threads"], 1);
  EXPECT_EQ(j["configuration"]["backends"][1]["group"], "leg1");
  EXPECT_EQ(j["configuration"]["backends"][1]["backend"], "dense-small");
  EXPECT_EQ(j["machine"]["logical_cores"], ThisMachine().logical_cores);
  EXPECT_EQ(j["machine"]["cpu"], ThisMachine().cpu_model);
  EXPECT_EQ(j["gesim"]["version"], kVersion);
  EXPECT_EQ(j["trajectory"], "trajectory.csv");
}

TEST(RunSummaryTest, StoppedRunHasNoTrajectory) {
  RunSummary s = Example();
  s.status = "stopped";
  s.trajectory.clear();
  const auto j = nlohmann::json::parse(SummaryToJson(s));
  EXPECT_TRUE(j["trajectory"].is_null());
}

// A path the user typed may hold any bytes; the summary is still written, as valid JSON, with
// U+FFFD for each byte that is not UTF-8 (issue 16: the run died with json type_error 316).
TEST(RunSummaryTest, BytesThatAreNotUtf8BecomeReplacementCharacters) {
  RunSummary s = Example();
  s.model_file = "models/\xFF\xFEwalker.yaml";
  s.model_name = "caf\xC3\xA9";
  const auto j = nlohmann::json::parse(SummaryToJson(s));
  EXPECT_EQ(j["model"]["file"], "models/\xEF\xBF\xBD\xEF\xBF\xBDwalker.yaml");
  EXPECT_EQ(j["model"]["name"], "caf\xC3\xA9");  // UTF-8 stays as it is
}

TEST(RunSummaryTest, WritesAtomically) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_run_summary_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "summary.json").string();
  WriteSummaryJson(Example(), path);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(path))["steps"], 1000);
  std::filesystem::remove_all(dir);
}

TEST(RunSummaryTest, FailureKindNames) {
  using F = kinematics::StepStatus::Failure;
  EXPECT_STREQ(FailureKindName(F::kSingularJacobian), "singular-jacobian");
  EXPECT_STREQ(FailureKindName(F::kNoConvergence), "no-convergence");
  EXPECT_STREQ(FailureKindName(F::kBranchFlip), "branch-flip");
  EXPECT_STREQ(FailureKindName(F::kNonFinite), "non-finite");
  EXPECT_STREQ(FailureKindName(F::kNone), "none");
}

TEST(RunSummaryTest, BackendsNameEachGroup) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle());
  kinematics::Simulation sim(system);
  RunStatistics stats(system);
  stats.Observe(sim, sim.Initialise());
  // Without names: the Simulation's default solver.
  EXPECT_EQ(SummarizeRun(system, sim, stats, "circle.yaml").groups.at(0).backend, "dense-small");
  const RunSummary s = SummarizeRun(system, sim, stats, "circle.yaml", {"sparse-klu"});
  EXPECT_EQ(s.groups.at(0).backend, "sparse-klu");
  const auto j = nlohmann::json::parse(SummaryToJson(s));
  EXPECT_EQ(j["configuration"]["backends"][0]["backend"], "sparse-klu");
  EXPECT_THROW(SummarizeRun(system, sim, stats, "circle.yaml", {"a", "b"}), InputError);
}

}  // namespace
}  // namespace gesim::output
