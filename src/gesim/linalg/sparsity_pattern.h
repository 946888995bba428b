// The fixed sparsity pattern of a square matrix, compressed by columns (CSC). A group's Jacobian
// keeps its pattern for the whole run, so solvers analyse it once.
#ifndef GESIM_LINALG_SPARSITY_PATTERN_H_
#define GESIM_LINALG_SPARSITY_PATTERN_H_

#include <string>
#include <vector>

namespace gesim::linalg {

struct SparsityPattern {
  int rows = 0;
  int cols = 0;
  std::vector<int> column_starts;  // cols + 1 entries
  std::vector<int> row_indices;    // sorted within each column, no duplicates

  int nonzeros() const { return column_starts.empty() ? 0 : column_starts.back(); }
  // Position of entry (row, col) in the values array, or -1 when it is not in the pattern.
  int Find(int row, int col) const;
  // A full n x n pattern.
  static SparsityPattern Dense(int n);

  // For a dense backend: checks that the pattern is square and well formed and returns, for
  // each entry, its offset j * rows + i in a column-major dense matrix. Throws DimensionError
  // whose message starts with `backend`.
  std::vector<int> DenseOffsets(const std::string& backend) const;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_SPARSITY_PATTERN_H_
