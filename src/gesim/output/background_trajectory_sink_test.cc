#include "gesim/output/background_trajectory_sink.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv_writer.h"

namespace gesim::output {
namespace {

// What the writer thread hands on: every row, the commit or the abandon. Optionally slow (the
// step loop then fills the ring and must wait) or failing at one row, as a full disk does.
struct Log {
  std::vector<std::vector<double>> rows;
  int commits = 0;
  int abandons = 0;
  std::string summary;
};

class LoggingSink : public TrajectorySink {
 public:
  LoggingSink(Log* log, int fail_at_row = -1, bool slow = false)
      : log_(log), fail_at_row_(fail_at_row), slow_(slow) {}
  void Begin(const TrajectoryHeader&) override {}
  void Append(std::span<const double> row) override {
    if (static_cast<int>(log_->rows.size()) == fail_at_row_) {
      throw InputError("out/trajectory.csv: cannot write: No space left on device");
    }
    if (slow_ && log_->rows.size() % 64 == 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    log_->rows.emplace_back(row.begin(), row.end());
  }
  void Commit(const std::string& summary_json) override {
    ++log_->commits;
    log_->summary = summary_json;
  }
  void Abandon() noexcept override { ++log_->abandons; }
  const std::string& path() const override { return path_; }

 private:
  Log* log_;
  int fail_at_row_;
  bool slow_;
  std::string path_ = "out/trajectory.csv";
};

TrajectoryHeader Header() {
  TrajectoryHeader header;
  header.names = {"t", "q:x", "v:x"};
  return header;
}

std::vector<double> Row(int k) { return {k * 1e-3, 0.1 * k, -1.0 / (k + 1)}; }

// Many times the ring, into a writer slower than the loop: every row arrives once, in order.
TEST(BackgroundTrajectorySinkTest, EveryRowReachesTheInnerSinkInOrder) {
  for (const bool slow : {false, true}) {
    SCOPED_TRACE(slow ? "slow writer" : "fast writer");
    Log log;
    const int ring = 2 * BackgroundTrajectorySink::kWakeRows;
    const int rows = 5 * ring + 17;
    {
      BackgroundTrajectorySink sink(std::make_unique<LoggingSink>(&log, -1, slow), ring);
      sink.Begin(Header());
      for (int k = 0; k < rows; ++k) sink.Append(Row(k));
      sink.Commit("{\"status\": \"ok\"}");
    }
    ASSERT_EQ(static_cast<int>(log.rows.size()), rows);
    for (int k = 0; k < rows; ++k) ASSERT_EQ(log.rows[static_cast<std::size_t>(k)], Row(k)) << k;
    EXPECT_EQ(log.commits, 1);
    EXPECT_EQ(log.abandons, 0);
    EXPECT_EQ(log.summary, "{\"status\": \"ok\"}");
  }
}

// A CSV written through the background thread is the CSV written directly, byte for byte.
TEST(BackgroundTrajectorySinkTest, ACsvThroughTheThreadIsTheCsvWrittenDirectly) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_background_sink_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string direct = (dir / "direct.csv").string();
  const std::string threaded = (dir / "threaded.csv").string();
  CsvTrajectoryWriter writer(direct);
  BackgroundTrajectorySink background(std::make_unique<CsvTrajectoryWriter>(threaded));
  writer.Begin(Header());
  background.Begin(Header());
  for (int k = 0; k < 20000; ++k) {
    writer.Append(Row(k));
    background.Append(Row(k));
  }
  writer.Commit("");
  background.Commit("");
  auto slurp = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_GT(slurp(direct).size(), 100000u);
  EXPECT_EQ(slurp(threaded), slurp(direct));
  std::filesystem::remove_all(dir);
}

// The inner sink fails at row 700 (a full disk): the failure reaches the step loop as the same
// InputError, by a later Append or by Commit, and the inner sink is abandoned, never committed.
TEST(BackgroundTrajectorySinkTest, AWriteFailureOnTheThreadIsThrownToTheLoop) {
  Log log;
  std::string message;
  {
    BackgroundTrajectorySink sink(std::make_unique<LoggingSink>(&log, 700),
                                  2 * BackgroundTrajectorySink::kWakeRows);
    sink.Begin(Header());
    try {
      for (int k = 0; k < 100000; ++k) sink.Append(Row(k));
      sink.Commit("");
    } catch (const InputError& e) {
      message = e.what();
    }
  }
  EXPECT_EQ(message, "out/trajectory.csv: cannot write: No space left on device");
  EXPECT_EQ(log.rows.size(), 700u);
  EXPECT_EQ(log.commits, 0);
  EXPECT_EQ(log.abandons, 1);
}

TEST(BackgroundTrajectorySinkTest, AnAbandonedOrForgottenRunAbandonsTheInnerSink) {
  Log abandoned;
  Log forgotten;
  {
    BackgroundTrajectorySink sink(std::make_unique<LoggingSink>(&abandoned));
    sink.Begin(Header());
    for (int k = 0; k < 1000; ++k) sink.Append(Row(k));
    sink.Abandon();
    sink.Abandon();  // once is enough
  }
  {
    BackgroundTrajectorySink sink(std::make_unique<LoggingSink>(&forgotten));
    sink.Begin(Header());
    sink.Append(Row(0));
  }  // neither committed nor abandoned
  for (const Log* log : {&abandoned, &forgotten}) {
    EXPECT_EQ(log->commits, 0);
    EXPECT_EQ(log->abandons, 1);
  }
}

TEST(BackgroundTrajectorySinkTest, ARowOfTheWrongWidthIsRefused) {
  Log log;
  BackgroundTrajectorySink sink(std::make_unique<LoggingSink>(&log));
  sink.Begin(Header());
  EXPECT_THROW(sink.Append(std::vector<double>{1.0}), Error);
  sink.Abandon();
}

}  // namespace
}  // namespace gesim::output
