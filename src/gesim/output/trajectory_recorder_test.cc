#include "gesim/output/trajectory_recorder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/output/testing_models.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {
namespace {

TEST(TrajectoryRecorderTest, ColumnsAreTimeThenPositionsVelocitiesAccelerations) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle());
  TrajectoryRecorder recorder(system, 10);
  EXPECT_EQ(
      recorder.column_names(),
      (std::vector<std::string>{"t", "q:B.x", "q:B.y", "q:radius", "q:height", "v:B.x", "v:B.y",
                                "v:radius", "v:height", "a:B.x", "a:B.y", "a:radius", "a:height"}));
  EXPECT_EQ(recorder.capacity(), 11);
}

TEST(TrajectoryRecorderTest, WithoutCoordinatesOnlyOutputs) {
  model::Model m = testing::SlidingCircle();
  m.settings.write_coordinates = false;
  const auto system = kinematics::System::Compile(m);
  TrajectoryRecorder recorder(system, 10);
  EXPECT_EQ(recorder.column_names(),
            (std::vector<std::string>{"t", "q:radius", "q:height", "v:radius", "v:height",
                                      "a:radius", "a:height"}));
}

TEST(TrajectoryRecorderTest, RecordsTheClosedFormOfTheCircle) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle());
  kinematics::Simulation sim(system);
  TrajectoryRecorder recorder(system, sim.step_count());
  ASSERT_TRUE(sim.Initialise().ok());
  recorder.Record(sim);
  for (int k = 0; k < sim.step_count(); ++k) {
    ASSERT_TRUE(sim.Step().ok());
    recorder.Record(sim);
  }
  ASSERT_EQ(recorder.rows(), 11);
  const TrajectoryTable table = recorder.ToTable();
  auto col = [&](const std::string& name) {
    const int i = table.Find(name);
    EXPECT_GE(i, 0) << name;
    return table.columns[static_cast<std::size_t>(i)];
  };
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const double t = 0.01 * static_cast<double>(r);
    const double x = 0.6 + 0.1 * t, xd = 0.1;
    const double y = std::sqrt(1.0 - x * x);
    const double yd = -x * xd / y;
    const double ydd = -(xd * xd + yd * yd) / y;  // d2/dt2 of x^2 + y^2 = 1, with x'' = 0
    EXPECT_NEAR(col("t")[r], t, 1e-15);
    EXPECT_NEAR(col("q:B.x")[r], x, 1e-12);
    EXPECT_NEAR(col("q:B.y")[r], y, 1e-12);
    EXPECT_NEAR(col("v:B.x")[r], xd, 1e-12);
    EXPECT_NEAR(col("v:B.y")[r], yd, 1e-10);
    EXPECT_NEAR(col("a:B.y")[r], ydd, 1e-9);
    EXPECT_NEAR(col("q:radius")[r], 1.0, 1e-12);
    EXPECT_NEAR(col("v:radius")[r], 0.0, 1e-10);
    EXPECT_EQ(col("q:height")[r], col("q:B.y")[r]);  // the output is the coordinate itself
    EXPECT_EQ(col("a:height")[r], col("a:B.y")[r]);
  }
}

TEST(TrajectoryRecorderTest, CsvHoldsEveryRecordedRow) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle());
  kinematics::Simulation sim(system);
  TrajectoryRecorder recorder(system, 3);
  ASSERT_TRUE(sim.Initialise().ok());
  recorder.Record(sim);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(sim.Step().ok());
    recorder.Record(sim);
  }
  EXPECT_THROW(recorder.Record(sim), Error);  // full
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_trajectory_recorder_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "trajectory.csv").string();
  recorder.WriteCsv(path);
  const TrajectoryTable back = ReadTrajectoryCsv(path);
  EXPECT_EQ(back.names, recorder.column_names());
  ASSERT_EQ(back.rows(), 4u);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < recorder.columns(); ++c) {
      EXPECT_EQ(back.columns[c][r], recorder.row(r)[c]);  // bit-exact through the text
    }
  }
  recorder.Clear();
  EXPECT_EQ(recorder.rows(), 0);
  std::filesystem::remove_all(dir);
}

// trajectoryLevels keeps some blocks: the same numbers as the full recording's columns of those
// names, q before a whatever order the setting lists them in.
TEST(TrajectoryRecorderTest, LevelsKeepTheirColumnsOfTheFullRow) {
  model::Model m = testing::SlidingCircle();
  const auto full_system = kinematics::System::Compile(m);
  m.settings.trajectory_levels = {true, false, true};
  const auto system = kinematics::System::Compile(m);
  kinematics::Simulation sim(system), full_sim(full_system);
  TrajectoryRecorder recorder(system, 1), full(full_system, 1);
  EXPECT_EQ(recorder.column_names(),
            (std::vector<std::string>{"t", "q:B.x", "q:B.y", "q:radius", "q:height", "a:B.x",
                                      "a:B.y", "a:radius", "a:height"}));
  ASSERT_TRUE(sim.Initialise().ok());
  ASSERT_TRUE(full_sim.Initialise().ok());
  ASSERT_TRUE(sim.Step().ok());
  ASSERT_TRUE(full_sim.Step().ok());
  const auto row = recorder.Record(sim);
  const auto full_row = full.Record(full_sim);
  ASSERT_EQ(row.size(), 9u);
  for (std::size_t c = 0; c < row.size(); ++c) {
    const auto& names = full.column_names();
    const auto at = std::find(names.begin(), names.end(), recorder.column_names()[c]);
    ASSERT_NE(at, names.end());
    EXPECT_EQ(row[c], full_row[static_cast<std::size_t>(at - names.begin())])
        << recorder.column_names()[c];
  }
  EXPECT_EQ(recorder.Header().names, recorder.column_names());
  EXPECT_EQ(recorder.Header().units.front(), "s");
}

// Keeping no rows (a streamed run): Record returns each row as a kept recording holds it, and
// keeps nothing, however many rows it assembles.
TEST(TrajectoryRecorderTest, KeepingNoRowsReturnsTheRowsAKeptRecordingHolds) {
  const auto system = kinematics::System::Compile(testing::SlidingCircle());
  kinematics::Simulation sim(system);
  TrajectoryRecorder kept(system, sim.step_count());
  TrajectoryRecorder streamed = TrajectoryRecorder::Keeping(system, 0);
  ASSERT_TRUE(sim.Initialise().ok());
  std::vector<std::vector<double>> rows;
  auto record = [&] {
    kept.Record(sim);
    const auto row = streamed.Record(sim);
    rows.emplace_back(row.begin(), row.end());
  };
  record();
  for (int k = 0; k < sim.step_count(); ++k) {
    ASSERT_TRUE(sim.Step().ok());
    record();
  }
  EXPECT_EQ(streamed.rows(), 0);
  EXPECT_EQ(streamed.capacity(), 0);
  ASSERT_EQ(kept.rows(), static_cast<int>(rows.size()));
  for (int r = 0; r < kept.rows(); ++r) {
    EXPECT_EQ(std::vector<double>(kept.row(r).begin(), kept.row(r).end()), rows[r]) << r;
  }
}

}  // namespace
}  // namespace gesim::output
