// UMFPACK-specific behaviour; what every backend must do is in backend_conformance_test.cc.
#include "gesim/linalg/umfpack_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace gesim::linalg {
namespace {

TEST(UmfpackSolver, ReportsTheLibraryVersion) {
  const std::string version = UmfpackSolver::LibraryVersion();
  EXPECT_EQ(version.rfind("UMFPACK ", 0), 0u) << version;
  EXPECT_NE(version.find("SuiteSparse "), std::string::npos) << version;
}

TEST(UmfpackSolver, ReusesTheSymbolicAnalysisAcrossFactorisations) {
  // Tridiagonal [-1, d, -1]: for b = A * ones the solution is all ones.
  const int n = 50;
  SparsityPattern p;
  p.rows = p.cols = n;
  p.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = std::max(0, j - 1); i <= std::min(n - 1, j + 1); ++i) p.row_indices.push_back(i);
    p.column_starts.push_back(static_cast<int>(p.row_indices.size()));
  }
  UmfpackSolver umfpack;
  umfpack.Analyse(p);
  for (double d : {4.0, 3.0, -2.5, 10.0}) {
    std::vector<double> values(p.nonzeros());
    std::vector<double> b(n, 0.0);
    for (int j = 0; j < n; ++j) {
      for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
        values[k] = p.row_indices[k] == j ? d : -1.0;
        b[p.row_indices[k]] += values[k];
      }
    }
    umfpack.Factorise(values);
    umfpack.Solve(b);
    for (double x : b) EXPECT_NEAR(x, 1.0, 1e-13) << "d = " << d;
  }
  EXPECT_EQ(umfpack.symbolic_analyses(), 1);
}

TEST(UmfpackSolver, DeterminantSignOfDiagonalMatrices) {
  UmfpackSolver umfpack;
  SparsityPattern p;
  p.rows = p.cols = 3;
  p.column_starts = {0, 1, 2, 3};
  p.row_indices = {0, 1, 2};
  umfpack.Analyse(p);
  umfpack.Factorise(std::vector<double>{2.0, -3.0, 1e-3});
  EXPECT_EQ(umfpack.DeterminantSign(), -1);
  umfpack.Factorise(std::vector<double>{-2.0, -3.0, 1e200});  // det = 6e200: no overflow trouble
  EXPECT_EQ(umfpack.DeterminantSign(), 1);
}

}  // namespace
}  // namespace gesim::linalg
