#include "gesim/output/trajectory_positions.h"

#include <algorithm>
#include <string>

namespace gesim::output {
namespace {

constexpr const char* kAxes[3] = {".x", ".y", ".z"};

template <typename Elements>
std::vector<std::array<int, 3>> Columns(const Elements& elements, const TrajectoryTable& table,
                                        int dimension) {
  std::vector<std::array<int, 3>> out;
  out.reserve(elements.size());
  for (const auto& e : elements) {
    std::array<int, 3> c = {-1, -1, -1};
    if (!e.fixed) {
      for (int k = 0; k < dimension && k < 3; ++k) c[k] = table.Find("q:" + e.name + kAxes[k]);
    }
    out.push_back(c);
  }
  return out;
}

// a + (b - a) * w, column by column, where `columns` names one.
void Blend(const TrajectoryTable& table, const std::vector<std::array<int, 3>>& columns,
           std::size_t row0, std::size_t row1, double w, std::vector<model::Vec3>* values) {
  for (std::size_t i = 0; i < columns.size() && i < values->size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const int c = columns[i][k];
      if (c < 0) continue;
      const double a = table.columns[c][row0];
      const double b = table.columns[c][row1];
      (*values)[i][k] = a + (b - a) * w;
    }
  }
}

model::MechanismPositions Interpolate(const model::Model& model, const TrajectoryTable& table,
                                      const TrajectoryPositionColumns& columns, std::size_t row0,
                                      std::size_t row1, double w) {
  model::MechanismPositions p = model::InitialPositions(model);
  if (table.rows() == 0) return p;
  Blend(table, columns.points, row0, row1, w, &p.points);
  Blend(table, columns.vectors, row0, row1, w, &p.vectors);
  return p;
}

}  // namespace

TrajectoryPositionColumns FindPositionColumns(const model::Model& model,
                                              const TrajectoryTable& table) {
  TrajectoryPositionColumns c;
  c.points = Columns(model.points, table, model.dimension);
  c.vectors = Columns(model.vectors, table, model.dimension);
  c.time = table.Find("t");
  return c;
}

model::MechanismPositions PositionsAtRow(const model::Model& model, const TrajectoryTable& table,
                                         const TrajectoryPositionColumns& columns, int row) {
  const std::size_t rows = table.rows();
  const std::size_t r =
      rows == 0 ? 0 : static_cast<std::size_t>(std::clamp<long>(row, 0, long(rows) - 1));
  return Interpolate(model, table, columns, r, r, 0.0);
}

model::MechanismPositions PositionsAtTime(const model::Model& model, const TrajectoryTable& table,
                                          const TrajectoryPositionColumns& columns, double t) {
  const std::size_t rows = table.rows();
  if (rows == 0 || columns.time < 0) return Interpolate(model, table, columns, 0, 0, 0.0);
  const std::vector<double>& time = table.columns[columns.time];
  if (t <= time.front()) return Interpolate(model, table, columns, 0, 0, 0.0);
  if (t >= time.back()) return Interpolate(model, table, columns, rows - 1, rows - 1, 0.0);
  // The first row after t; the recorded times increase.
  const std::size_t hi =
      static_cast<std::size_t>(std::upper_bound(time.begin(), time.end(), t) - time.begin());
  const std::size_t lo = hi - 1;
  const double span = time[hi] - time[lo];
  const double w = span > 0.0 ? (t - time[lo]) / span : 0.0;
  return Interpolate(model, table, columns, lo, hi, w);
}

}  // namespace gesim::output
