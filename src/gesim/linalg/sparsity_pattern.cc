#include "gesim/linalg/sparsity_pattern.h"

#include <algorithm>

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

}  // namespace gesim::linalg
