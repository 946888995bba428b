#include "gesim/output/trajectory_positions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gesim/kinematics/simulation.h"
#include "gesim/output/testing_models.h"
#include "gesim/output/trajectory_recorder.h"

namespace gesim::output {
namespace {

// The sliding circle solved step by step and recorded, as a run writes trajectory.csv.
TrajectoryTable RecordedCircle(const model::Model& m) {
  const auto system = kinematics::System::Compile(m);
  kinematics::Simulation sim(system);
  TrajectoryRecorder recorder(system, sim.step_count());
  EXPECT_TRUE(sim.Initialise().ok());
  recorder.Record(sim);
  for (int k = 0; k < sim.step_count(); ++k) {
    EXPECT_TRUE(sim.Step().ok());
    recorder.Record(sim);
  }
  return recorder.ToTable();
}

TEST(TrajectoryPositionsTest, ARowGivesTheSolvedPointOnTheCircle) {
  const model::Model m = testing::SlidingCircle();
  const TrajectoryTable table = RecordedCircle(m);
  const TrajectoryPositionColumns columns = FindPositionColumns(m, table);
  EXPECT_EQ(columns.points[0], (std::array<int, 3>{-1, -1, -1}));  // A is fixed
  EXPECT_GE(columns.points[1][0], 0);
  EXPECT_EQ(columns.points[1][2], -1);  // planar: no z column
  for (int row : {0, 4, 10}) {
    const double t = 0.01 * row;
    const double x = 0.6 + 0.1 * t;
    const model::MechanismPositions p = PositionsAtRow(m, table, columns, row);
    EXPECT_EQ(p.points[0], (model::Vec3{0, 0, 0}));
    EXPECT_NEAR(p.points[1][0], x, 1e-12);
    EXPECT_NEAR(p.points[1][1], std::sqrt(1 - x * x), 1e-12);
    EXPECT_EQ(p.points[1][2], 0.0);
  }
  // Rows past the end are the last row.
  EXPECT_EQ(PositionsAtRow(m, table, columns, 99).points[1],
            PositionsAtRow(m, table, columns, 10).points[1]);
}

TEST(TrajectoryPositionsTest, BetweenRowsTheCoordinatesAreInterpolatedLinearly) {
  const model::Model m = testing::SlidingCircle();
  const TrajectoryTable table = RecordedCircle(m);
  const TrajectoryPositionColumns columns = FindPositionColumns(m, table);
  const model::Vec3 a = PositionsAtRow(m, table, columns, 3).points[1];
  const model::Vec3 b = PositionsAtRow(m, table, columns, 4).points[1];
  const model::Vec3 mid = PositionsAtTime(m, table, columns, 0.0325).points[1];
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(mid[k], a[k] + 0.25 * (b[k] - a[k]), 1e-14);
  // x is linear in t, so the interpolation is exact for it.
  EXPECT_NEAR(mid[0], 0.6 + 0.1 * 0.0325, 1e-12);
  // Outside the span: the first and last rows.
  EXPECT_EQ(PositionsAtTime(m, table, columns, -1.0).points[1],
            PositionsAtRow(m, table, columns, 0).points[1]);
  EXPECT_EQ(PositionsAtTime(m, table, columns, 5.0).points[1],
            PositionsAtRow(m, table, columns, 10).points[1]);
}

TEST(TrajectoryPositionsTest, WithoutCoordinateColumnsTheModelsValuesStay) {
  model::Model m = testing::SlidingCircle();
  m.settings.write_coordinates = false;  // outputs only
  const TrajectoryTable table = RecordedCircle(m);
  const TrajectoryPositionColumns columns = FindPositionColumns(m, table);
  const model::MechanismPositions p = PositionsAtTime(m, table, columns, 0.05);
  EXPECT_EQ(p.points[1], (model::Vec3{0.6, 0.9, 0}));  // the initial guess
  EXPECT_EQ(PositionsAtTime(m, TrajectoryTable{}, FindPositionColumns(m, {}), 0.0).points[1],
            (model::Vec3{0.6, 0.9, 0}));
}

}  // namespace
}  // namespace gesim::output
