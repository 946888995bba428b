// The mechanism's positions at a time of a recorded run: the unknown points' and vectors'
// coordinates read from a trajectory's q:NAME.x, q:NAME.y (, q:NAME.z) columns, the fixed
// ones (and any the trajectory lacks) from the model. What a view animates.
#ifndef GESIM_OUTPUT_TRAJECTORY_POSITIONS_H_
#define GESIM_OUTPUT_TRAJECTORY_POSITIONS_H_

#include <vector>

#include "gesim/model/mechanism_positions.h"
#include "gesim/model/model.h"
#include "gesim/output/trajectory_table.h"

namespace gesim::output {

// Which column holds each coordinate of each point and vector (-1: none; the model's value
// is used). Found once per trajectory, so that a frame only reads numbers.
struct TrajectoryPositionColumns {
  std::vector<std::array<int, 3>> points;
  std::vector<std::array<int, 3>> vectors;
  int time = -1;  // the t column
};
TrajectoryPositionColumns FindPositionColumns(const model::Model& model,
                                              const TrajectoryTable& table);

// The positions at row `row` (clamped to the table's rows).
model::MechanismPositions PositionsAtRow(const model::Model& model, const TrajectoryTable& table,
                                         const TrajectoryPositionColumns& columns, int row);

// The positions at time `t`: linear between the two recorded rows around t, the first or last
// row outside the recorded span. A table without rows gives the model's InitialPositions.
model::MechanismPositions PositionsAtTime(const model::Model& model, const TrajectoryTable& table,
                                          const TrajectoryPositionColumns& columns, double t);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_POSITIONS_H_
