// The study worker: a design study on its own thread gives the table run::RunStudy gives on
// this one, and a cancel ends it without a table.
#include "study_worker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "gesim/output/study_table.h"
#include "gesim/run/study_testing.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

using Clock = std::chrono::steady_clock;

run::DesignStudy CentredStudy(const std::string& vary) {
  run::StudySpec spec;
  spec.variations = {run::ParseVariation(vary)};
  return run::DesignStudy::Prepare("centred.yaml", run::fixture::kCentredSliderCrank, spec);
}

// Polls until the study ends (true) or `seconds` pass.
bool WaitForEnd(StudyWorker* worker, StudyWorker::Snapshot* last, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    *last = worker->Poll();
    if (last->finished) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(StudyWorker, TheTableIsRunStudysOnThisThread) {
  const std::string dir = TempPath("study-worker/threaded").toStdString();
  const run::DesignStudy study = CentredStudy("l=0.05:0.3:6");
  ASSERT_TRUE(study.base().coherent());
  StudyWorker worker;
  run::StudyOptions options;
  options.out_dir = dir;
  options.threads = 2;
  ASSERT_TRUE(worker.Start(study, options, {}));
  StudyWorker::Snapshot s;
  ASSERT_TRUE(WaitForEnd(&worker, &s, 60.0));
  EXPECT_TRUE(s.ok) << s.error;
  EXPECT_EQ(s.done, 6);
  EXPECT_EQ(s.total, 6);
  ASSERT_TRUE(worker.outcome().has_value());

  run::StudyOptions direct;
  direct.out_dir = TempPath("study-worker/direct").toStdString();
  const run::StudyOutcome expected = run::RunStudy(study, direct);
  EXPECT_EQ(output::FormatStudyCsv(worker.outcome()->table),
            output::FormatStudyCsv(expected.table));
  // l below r = 0.1 cannot turn the crank all the way round: both assembled and failed rows.
  EXPECT_GT(expected.assembled, 0);
  EXPECT_GT(expected.failed, 0);
}

TEST(StudyWorker, CancelEndsTheStudyWithoutATable) {
  const std::string dir = TempPath("study-worker/cancelled").toStdString();
  // Small steps: each variant takes a while, and the cancel flag is checked between steps.
  const run::DesignStudy study = CentredStudy("tIncr=0.00001:0.00002:40");
  ASSERT_TRUE(study.base().coherent());
  StudyWorker worker;
  run::StudyOptions options;
  options.out_dir = dir;
  ASSERT_TRUE(worker.Start(study, options, {}));
  EXPECT_FALSE(worker.Start(study, options, {}));  // one at a time
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto asked = Clock::now();
  worker.Cancel();
  StudyWorker::Snapshot s;
  ASSERT_TRUE(WaitForEnd(&worker, &s, 10.0));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - asked).count(), 1.0);
  EXPECT_TRUE(s.cancelled);
  EXPECT_FALSE(s.ok);
  EXPECT_LT(s.done, 40);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(dir) / "study.csv"));
}

}  // namespace
}  // namespace gesim::studio
