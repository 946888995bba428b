#include "gesim/linalg/sparsity_pattern.h"

#include <algorithm>
#include <string>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

int SparsityPattern::Find(int row, int col) const {
  if (col < 0 || col >= cols || row < 0 || row >= rows) return -1;
  const auto begin = row_indices.begin() + column_starts[col];
  const auto end = row_indices.begin() + column_starts[col + 1];
  const auto it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) return -1;
  return static_cast<int>(it - row_indices.begin());
}

SparsityPattern SparsityPattern::Dense(int n) {
  SparsityPattern p;
  p.rows = n;
  p.cols = n;
  p.column_starts.resize(n + 1);
  p.row_indices.resize(static_cast<size_t>(n) * n);
  for (int j = 0; j <= n; ++j) p.column_starts[j] = j * n;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) p.row_indices[static_cast<size_t>(j) * n + i] = i;
  }
  return p;
}

std::vector<int> SparsityPattern::DenseOffsets(const std::string& backend) const {
  if (rows != cols) {
    throw DimensionError(backend + ": the matrix must be square, got " + std::to_string(rows) +
                         " x " + std::to_string(cols));
  }
  if (static_cast<int>(column_starts.size()) != cols + 1) {
    throw DimensionError(backend + ": the pattern needs cols + 1 column starts");
  }
  std::vector<int> offsets(static_cast<size_t>(nonzeros()), 0);
  for (int j = 0; j < cols; ++j) {
    for (int k = column_starts[j]; k < column_starts[j + 1]; ++k) {
      const int i = row_indices[k];
      if (i < 0 || i >= rows) throw DimensionError(backend + ": row index out of range");
      offsets[k] = j * rows + i;
    }
  }
  return offsets;
}

}  // namespace gesim::linalg
