#include "gesim/output/trajectory_recorder.h"

#include <cstddef>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {

TrajectoryRecorder::TrajectoryRecorder(const kinematics::System& system, int steps) {
  if (steps < 0) throw Error("TrajectoryRecorder: negative step count");
  const auto& coordinates = system.coordinates();
  if (system.settings().write_coordinates) {
    for (std::size_t i = 0; i < coordinates.size(); ++i) {
      if (!coordinates[i].fixed) unknowns_.push_back(static_cast<int>(i));
    }
  }
  outputs_ = system.output_count();
  per_block_ = static_cast<int>(unknowns_.size()) + outputs_;

  std::vector<std::string> block;
  block.reserve(per_block_);
  for (int i : unknowns_) block.push_back(coordinates[i].name);
  for (int i = 0; i < outputs_; ++i) block.push_back(system.output_name(i));
  names_.reserve(1 + 3 * block.size());
  names_.push_back("t");
  for (const char* prefix : {"q:", "v:", "a:"}) {
    for (const auto& name : block) names_.push_back(prefix + name);
  }
  capacity_ = steps + 1;
  data_.assign(static_cast<std::size_t>(capacity_) * names_.size(), 0.0);
}

void TrajectoryRecorder::Record(const kinematics::Simulation& simulation) {
  if (rows_ >= capacity_) {
    throw Error("TrajectoryRecorder: more than " + std::to_string(capacity_) + " rows recorded");
  }
  const std::size_t cols = names_.size();
  double* row = data_.data() + static_cast<std::size_t>(rows_) * cols;
  row[0] = simulation.time();
  const auto q = simulation.positions();
  const auto v = simulation.velocities();
  const auto a = simulation.accelerations();
  const std::size_t n = unknowns_.size();
  double* rq = row + 1;
  double* rv = rq + per_block_;
  double* ra = rv + per_block_;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = static_cast<std::size_t>(unknowns_[k]);
    rq[k] = q[i];
    rv[k] = v[i];
    ra[k] = a[i];
  }
  if (outputs_ > 0) {
    const auto m = static_cast<std::size_t>(outputs_);
    simulation.EvaluateOutputs(std::span<double>(rq + n, m), std::span<double>(rv + n, m),
                               std::span<double>(ra + n, m));
  }
  ++rows_;
}

std::span<const double> TrajectoryRecorder::row(int i) const {
  const std::size_t cols = names_.size();
  return std::span<const double>(data_.data() + static_cast<std::size_t>(i) * cols, cols);
}

TrajectoryTable TrajectoryRecorder::ToTable() const {
  TrajectoryTable table;
  table.names = names_;
  const std::size_t cols = names_.size();
  table.columns.assign(cols, std::vector<double>(static_cast<std::size_t>(rows_)));
  for (int r = 0; r < rows_; ++r) {
    const auto values = row(r);
    for (std::size_t c = 0; c < cols; ++c)
      table.columns[c][static_cast<std::size_t>(r)] = values[c];
  }
  return table;
}

void TrajectoryRecorder::WriteCsv(const std::string& path) const {
  const std::size_t used = static_cast<std::size_t>(rows_) * names_.size();
  WriteFileAtomically(path, FormatCsv(names_, std::span<const double>(data_.data(), used)));
}

}  // namespace gesim::output
