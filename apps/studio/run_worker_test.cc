// The studio's run worker without Qt (and under ThreadSanitizer in the tsan preset): a run
// polled to its end, cancelled mid-run, its worker destroyed while it runs, and a second Start
// while one runs. Only outcomes are asserted (what ended, what was stored), never how long
// anything took; the waits poll until a state is reached.
#include "run_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/store/database.h"
#include "gesim/synthetic/synthetic_system.h"
#include "gesim/tuning/machine_fingerprint.h"

namespace gesim::studio {
namespace {

namespace fs = std::filesystem;

// An empty folder named after the running test (ctest runs each test in its own process).
std::string FreshFolder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path folder = fs::path(GESIM_STUDIO_RUN_WORKER_TEST_TMP) /
                          (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder.string();
}

// A synthetic scenario of `steps` steps on one thread and dense-small: no trajectory, so a run
// of millions of steps needs no memory, and one is cancelled long before it could end.
model::Model Scenario(int steps) {
  synthetic::ScenarioParameters p;
  p.scenario.num_sg = 1;
  p.scenario.dim_t = 4;
  p.scenario.dim_sg = 4;
  p.scenario.sparsity = 50;
  p.t_incr = 0.001;
  p.t_end = 0.001 * steps;
  p.name = "scenario";
  model::Model m = synthetic::MakeScenarioModel(p);
  m.scripts.max_threads = 1;
  m.scripts.threads = {{1, 1}};
  m.scripts.backends = {"dense-small"};
  return m;
}

// Far more steps than a test could wait for: the runs that use it end only by being cancelled.
constexpr int kEndless = 50'000'000;

// A bound on the waits, only so that a broken worker fails the test instead of hanging it.
constexpr auto kPatience = std::chrono::minutes(10);

// Every Poll's lines until the run has finished; the last snapshot's state.
struct Finished {
  RunWorker::Snapshot last;
  std::vector<std::string> lines;
  bool reached = false;
};

Finished PollUntilFinished(RunWorker& worker) {
  Finished f;
  const auto give_up = std::chrono::steady_clock::now() + kPatience;
  while (std::chrono::steady_clock::now() < give_up) {
    RunWorker::Snapshot s = worker.Poll();
    f.lines.insert(f.lines.end(), s.new_lines.begin(), s.new_lines.end());
    if (s.finished) {
      f.last = std::move(s);
      f.reached = true;
      return f;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return f;
}

// Polls until the run has made at least one step (false when it finished first).
bool PollUntilStepping(RunWorker& worker, std::vector<std::string>* lines) {
  const auto give_up = std::chrono::steady_clock::now() + kPatience;
  while (std::chrono::steady_clock::now() < give_up) {
    RunWorker::Snapshot s = worker.Poll();
    lines->insert(lines->end(), s.new_lines.begin(), s.new_lines.end());
    if (s.finished) return false;
    if (s.done > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

bool AnyLineHas(const std::vector<std::string>& lines, const std::string& text) {
  for (const auto& line : lines) {
    if (line.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

int StoredRuns(const std::string& database) {
  if (!fs::exists(database)) return 0;
  store::RunFilter every;
  every.this_machine_only = false;
  return static_cast<int>(
      store::Database::OpenForReading(database, tuning::ThisMachineFingerprint())
          .Runs(every)
          .size());
}

TEST(RunWorker, ASimpleRunOfAMechanismEndsWithItsFilesAndItsRecord) {
  const std::string folder = FreshFolder();
  const std::string file = folder + "/four-bar.yaml";
  const model::Model m = mechanisms::MakeMechanism("four-bar", {{"t-end", "0.05"}});
  const run::RunPlan plan = PlanRun(m, file, "");
  ASSERT_EQ(plan.mode, run::Mode::kSimple);
  std::atomic<int> wakes{0};
  RunWorker worker;
  ASSERT_TRUE(worker.Start(m, file, plan, [&] { ++wakes; }));
  const Finished f = PollUntilFinished(worker);
  ASSERT_TRUE(f.reached) << Joined(f.lines);
  EXPECT_TRUE(f.last.ok) << Joined(f.lines);
  EXPECT_FALSE(f.last.cancelled);
  EXPECT_FALSE(f.last.running);
  EXPECT_EQ(f.last.done, 50);  // 0.05 s in steps of the generator's 0.001 s
  EXPECT_EQ(f.last.planned, 50);
  EXPECT_EQ(wakes.load(), 1);
  EXPECT_TRUE(fs::is_regular_file(fs::path(plan.out_dir) / "trajectory.csv"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(plan.out_dir) / "summary.json"));
  EXPECT_EQ(StoredRuns(plan.database), 1);
  EXPECT_TRUE(AnyLineHas(f.lines, "simple [50/50]")) << Joined(f.lines);
  EXPECT_FALSE(worker.Poll().finished);  // read once
}

TEST(RunWorker, ACancelledRunStopsBetweenStepsAndStoresNothing) {
  const std::string folder = FreshFolder();
  const std::string file = folder + "/scenario.yaml";
  const model::Model m = Scenario(kEndless);
  const run::RunPlan plan = PlanRun(m, file, "simple");
  RunWorker worker;
  ASSERT_TRUE(worker.Start(m, file, plan, nullptr));
  std::vector<std::string> lines;
  ASSERT_TRUE(PollUntilStepping(worker, &lines)) << Joined(lines);
  worker.Cancel();
  Finished f = PollUntilFinished(worker);
  ASSERT_TRUE(f.reached);
  lines.insert(lines.end(), f.lines.begin(), f.lines.end());
  EXPECT_TRUE(f.last.cancelled);
  EXPECT_FALSE(f.last.ok);
  EXPECT_FALSE(worker.running());
  EXPECT_GT(f.last.done, 0);
  EXPECT_LT(f.last.done, kEndless);
  EXPECT_TRUE(AnyLineHas(lines, "cancelled")) << Joined(lines);
  EXPECT_EQ(StoredRuns(plan.database), 0);
}

TEST(RunWorker, DestroyingTheWorkerWhileItRunsCancelsAndJoins) {
  const std::string folder = FreshFolder();
  const std::string file = folder + "/scenario.yaml";
  const model::Model m = Scenario(kEndless);
  const run::RunPlan plan = PlanRun(m, file, "simple");
  std::atomic<int> wakes{0};
  {
    auto worker = std::make_unique<RunWorker>();
    ASSERT_TRUE(worker->Start(m, file, plan, [&] { ++wakes; }));
    std::vector<std::string> lines;
    ASSERT_TRUE(PollUntilStepping(*worker, &lines)) << Joined(lines);
    worker.reset();  // cancels and joins: the thread has ended when this returns
  }
  EXPECT_EQ(wakes.load(), 1);
  EXPECT_EQ(StoredRuns(plan.database), 0);
}

TEST(RunWorker, ASecondStartWhileOneRunsIsRefusedAndOneAfterItRuns) {
  const std::string folder = FreshFolder();
  const std::string endless_file = folder + "/endless.yaml";
  const model::Model endless = Scenario(kEndless);
  RunWorker worker;
  ASSERT_TRUE(
      worker.Start(endless, endless_file, PlanRun(endless, endless_file, "simple"), nullptr));
  const std::string short_file = folder + "/short.yaml";
  const model::Model brief = Scenario(20);
  const run::RunPlan short_plan = PlanRun(brief, short_file, "simple");
  EXPECT_FALSE(worker.Start(brief, short_file, short_plan, nullptr));  // one at a time
  std::vector<std::string> lines;
  ASSERT_TRUE(PollUntilStepping(worker, &lines)) << Joined(lines);
  worker.Cancel();
  const Finished first = PollUntilFinished(worker);
  ASSERT_TRUE(first.reached);
  EXPECT_TRUE(first.last.cancelled);

  // Finished: the next Start runs the other model from the beginning, with a fresh state.
  ASSERT_TRUE(worker.Start(brief, short_file, short_plan, nullptr));
  const Finished second = PollUntilFinished(worker);
  ASSERT_TRUE(second.reached);
  EXPECT_TRUE(second.last.ok) << Joined(second.lines);
  EXPECT_FALSE(second.last.cancelled);
  EXPECT_EQ(second.last.done, 20);
  EXPECT_EQ(StoredRuns(short_plan.database), 1);

  // Once more, started before any Poll saw the last run end: Start joins its thread itself.
  ASSERT_TRUE(worker.Start(brief, short_file, short_plan, nullptr));
  const auto give_up = std::chrono::steady_clock::now() + kPatience;
  while (worker.running() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(worker.running());
  ASSERT_TRUE(worker.Start(brief, short_file, short_plan, nullptr));
  const Finished again = PollUntilFinished(worker);
  ASSERT_TRUE(again.reached);
  EXPECT_TRUE(again.last.ok) << Joined(again.lines);
  EXPECT_EQ(StoredRuns(short_plan.database), 3);
}

TEST(RunWorker, PlanRunRefusesAnUnknownMode) {
  const std::string folder = FreshFolder();
  const std::string file = folder + "/scenario.yaml";
  EXPECT_THROW(PlanRun(Scenario(5), file, "fast"), ArgumentError);
}

}  // namespace
}  // namespace gesim::studio
