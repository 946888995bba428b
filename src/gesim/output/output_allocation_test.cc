// The recording done inside the time-step loop (TrajectoryRecorder::Record,
// RunStatistics::Observe, ProgressReporter::Update) must not allocate: this binary links
// gesim_allocation_counter and counts every allocation made while stepping.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "gesim/core/allocation_counter.h"
#include "gesim/output/background_trajectory_sink.h"
#include "gesim/output/progress.h"
#include "gesim/output/run_statistics.h"
#include "gesim/output/testing_models.h"
#include "gesim/output/trajectory_csv_writer.h"
#include "gesim/output/trajectory_hdf5.h"
#include "gesim/output/trajectory_recorder.h"

namespace gesim::output {
namespace {

TEST(OutputAllocationTest, CounterSeesAllocations) {
  const long before = gesim::testing::AllocationCount();
  std::vector<double> v(100);
  v.push_back(1.0);
  EXPECT_GE(gesim::testing::AllocationCount() - before, 2);
  EXPECT_EQ(v.size(), 101u);
}

TEST(OutputAllocationTest, RecordingInsideTheStepLoopDoesNotAllocate) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle(0.0, 0.5, 1.0, 1e-3));
  kinematics::Simulation sim(system);
  TrajectoryRecorder recorder(system, sim.step_count());
  RunStatistics statistics(system);
  std::FILE* sink = std::tmpfile();
  ASSERT_NE(sink, nullptr);
  ProgressOptions options;
  options.min_interval_s = 0.0;  // write on every clock check
  ProgressReporter progress(ProgressStyle::kJsonl, sink, options);
  progress.Start("circle", sim.step_count(), 1.0, 1e-3);  // also gives the FILE its buffer
  const auto initial = sim.Initialise();
  ASSERT_TRUE(initial.ok());
  statistics.Observe(sim, initial);
  recorder.Record(sim);

  bool ok = true;
  const long before = gesim::testing::AllocationCount();
  for (int k = 1; k <= sim.step_count(); ++k) {
    const auto status = sim.Step();
    ok = ok && status.ok();
    statistics.Observe(sim, status);
    recorder.Record(sim);
    progress.Update(k, sim.time());
  }
  const long after = gesim::testing::AllocationCount();
  EXPECT_TRUE(ok);
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(recorder.rows(), 1001);
  // Progress lines were written inside the measured loop.
  std::rewind(sink);
  char line[512];
  int progress_lines = 0;
  while (std::fgets(line, sizeof(line), sink) != nullptr) {
    progress_lines += std::string(line).find("\"event\":\"progress\"") != std::string::npos;
  }
  EXPECT_GE(progress_lines, 1);
  std::fclose(sink);
}

// Append copies the row into the chunk buffer sized in Begin and hands a full chunk to HDF5;
// nothing of gesim's allocates on the way. (HDF5 is C: what it mallocs for its bookkeeping
// once per chunk is not counted here, and is independent of the number of rows.)
TEST(OutputAllocationTest, Hdf5AppendDoesNotAllocate) {
  if (gesim::testing::AllocationCountIncludesMalloc()) {
    GTEST_SKIP()
        << "the sanitizer build counts every thread's malloc calls, the libraries' own "
           "included (HDF5's per chunk); gesim's allocations are counted in the build without "
           "sanitizers";
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("gesim_alloc_test." + std::to_string(::getpid()) + ".h5"))
                               .string();
  Hdf5TrajectoryWriter writer(path, 1);
  TrajectoryHeader header;
  header.names = {"t", "q:x", "v:x", "a:x"};
  writer.Begin(header);
  double row[4] = {0.0, 1.0, 2.0, 3.0};
  const long before = gesim::testing::AllocationCount();
  for (int k = 0; k < 10 * Hdf5TrajectoryWriter::kMaxChunkRows + 3; ++k) {
    row[0] = k * 1e-3;
    writer.Append(row);
  }
  const long after = gesim::testing::AllocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(writer.rows(), 10 * Hdf5TrajectoryWriter::kMaxChunkRows + 3);
  writer.Commit("{}");
  std::filesystem::remove(path);
}

// A streamed run's recording: the row assembled without keeping it, then formatted into the CSV
// writer's buffer and written out whenever it fills (several times here).
TEST(OutputAllocationTest, StreamingARunsRowsToItsCsvFileDoesNotAllocate) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle(0.0, 0.5, 1.0, 5e-5));
  kinematics::Simulation sim(system);
  TrajectoryRecorder recorder = TrajectoryRecorder::Keeping(system, 0);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_output_allocation_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "trajectory.csv").string();
  CsvTrajectoryWriter writer(path);
  writer.Begin(recorder.Header());
  ASSERT_TRUE(sim.Initialise().ok());
  writer.Append(recorder.Record(sim));

  bool ok = true;
  const long before = gesim::testing::AllocationCount();
  for (int k = 1; k <= sim.step_count(); ++k) {
    ok = ok && sim.Step().ok();
    writer.Append(recorder.Record(sim));
  }
  const long after = gesim::testing::AllocationCount();
  writer.Commit("");
  EXPECT_TRUE(ok);
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(std::filesystem::file_size(path), 2 * kCsvWriterBufferBytes);  // it flushed
  std::filesystem::remove_all(dir);
}

// The step loop's side of a background writer: the row copied into the ring, the writer thread
// woken now and then. (The inner sink here keeps nothing, so that the count is the loop's.)
TEST(OutputAllocationTest, HandingRowsToTheBackgroundWriterDoesNotAllocate) {
  if (gesim::testing::AllocationCountIncludesMalloc()) {
    GTEST_SKIP() << "the sanitizer build counts every thread's malloc calls, the libraries' own "
                    "included (the C++ runtime's on the writer thread); gesim's allocations are "
                    "counted in the build without "
                    "sanitizers";
  }
  class Discard : public TrajectorySink {
   public:
    void Begin(const TrajectoryHeader&) override {}
    void Append(std::span<const double>) override {}
    void Commit(const std::string&) override {}
    void Abandon() noexcept override {}
    const std::string& path() const override { return path_; }

   private:
    std::string path_;
  };
  BackgroundTrajectorySink sink(std::make_unique<Discard>(), 1024);
  TrajectoryHeader header;
  header.names = {"t", "q:x", "v:x", "a:x"};
  sink.Begin(header);
  double row[4] = {0.0, 1.0, 2.0, 3.0};
  const long before = gesim::testing::AllocationCount();
  for (int k = 0; k < 100000; ++k) {
    row[0] = k * 1e-3;
    sink.Append(row);
  }
  const long after = gesim::testing::AllocationCount();
  sink.Commit("");
  EXPECT_EQ(after - before, 0);
}

}  // namespace
}  // namespace gesim::output
