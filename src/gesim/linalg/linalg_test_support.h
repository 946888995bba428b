// Test matrices shared by the backend suites (header only, tests only): patterns built from
// their columns, and the products and dense copies the suites check solutions against.
#ifndef GESIM_LINALG_LINALG_TEST_SUPPORT_H_
#define GESIM_LINALG_LINALG_TEST_SUPPORT_H_

#include <Eigen/Dense>
#include <set>
#include <vector>

#include "gesim/linalg/sparsity_pattern.h"

namespace gesim::linalg::testing {

// A square pattern from the row indices of each column.
inline SparsityPattern FromColumns(int n, const std::vector<std::set<int>>& columns) {
  SparsityPattern p;
  p.rows = p.cols = n;
  p.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i : columns[j]) p.row_indices.push_back(i);
    p.column_starts.push_back(static_cast<int>(p.row_indices.size()));
  }
  return p;
}

// y = A x for A = (p, v) in CSC order.
inline std::vector<double> Multiply(const SparsityPattern& p, const std::vector<double>& v,
                                    const double* x) {
  std::vector<double> y(p.rows, 0.0);
  for (int j = 0; j < p.cols; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      y[p.row_indices[k]] += v[k] * x[j];
    }
  }
  return y;
}

inline Eigen::MatrixXd ToDense(const SparsityPattern& p, const std::vector<double>& v) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(p.rows, p.cols);
  for (int j = 0; j < p.cols; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) a(p.row_indices[k], j) = v[k];
  }
  return a;
}

}  // namespace gesim::linalg::testing

#endif  // GESIM_LINALG_LINALG_TEST_SUPPORT_H_
