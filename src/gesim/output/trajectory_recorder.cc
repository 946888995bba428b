#include "gesim/output/trajectory_recorder.h"

#include <algorithm>
#include <cstddef>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {

TrajectoryRecorder::TrajectoryRecorder(const kinematics::System& system, int steps)
    : TrajectoryRecorder(system, steps < 0 ? -1 : steps + 1, KeepTag{}) {}

TrajectoryRecorder TrajectoryRecorder::Keeping(const kinematics::System& system, int kept_rows) {
  return TrajectoryRecorder(system, kept_rows, KeepTag{});
}

TrajectoryRecorder::TrajectoryRecorder(const kinematics::System& system, int kept_rows, KeepTag) {
  if (kept_rows < 0) throw Error("TrajectoryRecorder: negative step count");
  const auto& coordinates = system.coordinates();
  const model::Settings& settings = system.settings();
  if (settings.write_coordinates) {
    for (std::size_t i = 0; i < coordinates.size(); ++i) {
      if (!coordinates[i].fixed) unknowns_.push_back(static_cast<int>(i));
    }
  }
  outputs_ = system.output_count();
  per_block_ = static_cast<int>(unknowns_.size()) + outputs_;
  const model::TrajectoryLevels& levels = settings.trajectory_levels;
  if (levels.q) levels_.push_back(0);
  if (levels.v) levels_.push_back(1);
  if (levels.a) levels_.push_back(2);
  if (levels_.empty()) levels_ = {0, 1, 2};  // the reader refuses none; all rather than only t

  std::vector<std::string> block;
  block.reserve(per_block_);
  for (int i : unknowns_) block.push_back(coordinates[i].name);
  for (int i = 0; i < outputs_; ++i) block.push_back(system.output_name(i));
  names_.reserve(1 + levels_.size() * block.size());
  names_.push_back("t");
  static const char* const kPrefixes[] = {"q:", "v:", "a:"};
  for (int level : levels_) {
    for (const auto& name : block) names_.push_back(kPrefixes[level] + name);
  }
  full_.assign(1 + 3 * static_cast<std::size_t>(per_block_), 0.0);
  capacity_ = kept_rows;
  data_.assign(static_cast<std::size_t>(std::max(1, capacity_)) * names_.size(), 0.0);
}

std::span<const double> TrajectoryRecorder::Record(const kinematics::Simulation& simulation) {
  const bool keep = capacity_ > 0;
  if (keep && rows_ >= capacity_) {
    throw Error("TrajectoryRecorder: more than " + std::to_string(capacity_) + " rows recorded");
  }
  double* full = full_.data();
  full[0] = simulation.time();
  const auto q = simulation.positions();
  const auto v = simulation.velocities();
  const auto a = simulation.accelerations();
  const std::size_t n = unknowns_.size();
  const auto block = static_cast<std::size_t>(per_block_);
  double* rq = full + 1;
  double* rv = rq + block;
  double* ra = rv + block;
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
  const std::size_t cols = names_.size();
  double* row = data_.data() + (keep ? static_cast<std::size_t>(rows_) * cols : 0);
  row[0] = full[0];
  double* out = row + 1;
  for (int level : levels_) {
    const double* from = full + 1 + static_cast<std::size_t>(level) * block;
    out = std::copy(from, from + block, out);
  }
  if (keep) ++rows_;
  return std::span<const double>(row, cols);
}

std::span<const double> TrajectoryRecorder::row(int i) const {
  const std::size_t cols = names_.size();
  return std::span<const double>(data_.data() + static_cast<std::size_t>(i) * cols, cols);
}

TrajectoryHeader TrajectoryRecorder::Header() const {
  TrajectoryHeader header;
  header.names = names_;
  header.units.assign(names_.size(), "");
  header.units[0] = "s";
  return header;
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
