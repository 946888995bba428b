// Assembles a simulation's trajectory rows step by step, inside the time-step loop and without
// allocating: the row goes to a TrajectorySink (a file written while the run goes) and, for a
// front end that wants the rows in memory (the Python module, a run.h on_end user), into a
// buffer allocated up front.
//
// Columns: t; then, for each level the settings keep (trajectoryLevels, q v a by default, in
// that order), LEVEL:NAME for every unknown coordinate (when settings.write_coordinates) and
// every output: q (position), v (first time derivative), a (second).
#ifndef GESIM_OUTPUT_TRAJECTORY_RECORDER_H_
#define GESIM_OUTPUT_TRAJECTORY_RECORDER_H_

#include <span>
#include <string>
#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/output/trajectory_sink.h"
#include "gesim/output/trajectory_table.h"

namespace gesim::output {

class TrajectoryRecorder {
 public:
  // Keeps every row of a whole run in memory: room for `steps` + 1 rows, the initial
  // configuration and `steps` time steps.
  TrajectoryRecorder(const kinematics::System& system, int steps);

  // Keeps at most `kept_rows` rows in memory; 0 keeps none (a streamed run: Record only
  // assembles the row it returns).
  static TrajectoryRecorder Keeping(const kinematics::System& system, int kept_rows);

  // Assembles the simulation's current time, coordinates and outputs as one row, keeps it when
  // rows are kept, and returns it (valid until the next Record). Never allocates; throws
  // gesim::Error when the kept rows' buffer is full (a caller's bug).
  std::span<const double> Record(const kinematics::Simulation& simulation);

  // Forgets every kept row (keeps the buffer).
  void Clear() { rows_ = 0; }

  const std::vector<std::string>& column_names() const { return names_; }
  int columns() const { return static_cast<int>(names_.size()); }
  // The rows kept (0 when none are).
  int rows() const { return rows_; }
  int capacity() const { return capacity_; }
  std::span<const double> row(int i) const;

  // The names, and a unit per name ("" where the model gives none), for a sink's Begin.
  TrajectoryHeader Header() const;

  TrajectoryTable ToTable() const;

  // Writes the rows kept so far as CSV (FormatCsv), atomically. Throws InputError.
  void WriteCsv(const std::string& path) const;

 private:
  struct KeepTag {};
  TrajectoryRecorder(const kinematics::System& system, int kept_rows, KeepTag);

  std::vector<int> unknowns_;  // coordinate indices of the unknown coordinates
  int outputs_ = 0;
  int per_block_ = 0;        // unknowns_.size() + outputs_
  std::vector<int> levels_;  // the blocks kept: 0 q, 1 v, 2 a
  std::vector<std::string> names_;
  std::vector<double> full_;  // t and the three blocks, assembled before the kept ones are copied
  std::vector<double> data_;  // capacity_ rows of names_.size() numbers (one when none are kept)
  int capacity_ = 0;
  int rows_ = 0;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_RECORDER_H_
