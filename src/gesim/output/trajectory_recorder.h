// Records a simulation's trajectory step by step into a buffer allocated up front, so that
// Record() can run inside the time-step loop without allocating; then writes trajectory.csv.
//
// Columns: t; q:NAME for every unknown coordinate (when settings.write_coordinates) and then
// every output; the same names again as v:NAME (first time derivative) and a:NAME (second).
#ifndef GESIM_OUTPUT_TRAJECTORY_RECORDER_H_
#define GESIM_OUTPUT_TRAJECTORY_RECORDER_H_

#include <span>
#include <string>
#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/output/trajectory_table.h"

namespace gesim::output {

class TrajectoryRecorder {
 public:
  // Room for `steps` + 1 rows: the initial configuration and `steps` time steps.
  TrajectoryRecorder(const kinematics::System& system, int steps);

  // Appends the simulation's current time, coordinates and outputs as one row. Never allocates;
  // throws gesim::Error when the buffer is full (a caller's bug).
  void Record(const kinematics::Simulation& simulation);

  // Forgets every row (keeps the buffer).
  void Clear() { rows_ = 0; }

  const std::vector<std::string>& column_names() const { return names_; }
  int columns() const { return static_cast<int>(names_.size()); }
  int rows() const { return rows_; }
  int capacity() const { return capacity_; }
  std::span<const double> row(int i) const;

  TrajectoryTable ToTable() const;

  // Writes the rows recorded so far as CSV (%.17g), atomically. Throws InputError.
  void WriteCsv(const std::string& path) const;

 private:
  std::vector<int> unknowns_;  // coordinate indices of the unknown coordinates
  int outputs_ = 0;
  int per_block_ = 0;  // unknowns_.size() + outputs_
  std::vector<std::string> names_;
  std::vector<double> data_;  // capacity_ rows of names_.size() numbers
  int capacity_ = 0;
  int rows_ = 0;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_RECORDER_H_
