// KLU-specific behaviour; what every backend must do is in backend_conformance_test.cc.
#include "gesim/linalg/klu_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace gesim::linalg {
namespace {

// [[a, b], [c, d]] as a full 2 x 2 pattern (column-major values).
std::vector<double> TwoByTwo(double a, double b, double c, double d) { return {a, c, b, d}; }

double MaxResidual(const std::vector<double>& v, const std::vector<double>& x,
                   const std::vector<double>& b) {
  const double r0 = v[0] * x[0] + v[2] * x[1] - b[0];
  const double r1 = v[1] * x[0] + v[3] * x[1] - b[1];
  return std::max(std::abs(r0), std::abs(r1));
}

TEST(KluSolver, ReportsTheLibraryVersion) {
  const std::string version = KluSolver::LibraryVersion();
  EXPECT_EQ(version.rfind("KLU ", 0), 0u) << version;
  EXPECT_NE(version.find("SuiteSparse "), std::string::npos) << version;
}

TEST(KluSolver, RefactorisesInTheOldPivotOrderWhileItIsStable) {
  KluSolver klu;
  klu.Analyse(SparsityPattern::Dense(2));
  klu.Factorise(TwoByTwo(4, 1, 1, 3));
  EXPECT_EQ(klu.full_factorisations(), 1);
  for (double s : {1.0, 1.5, 2.0}) {
    const auto v = TwoByTwo(4 * s, 1, 1 + s, 3);
    klu.Factorise(v);
    std::vector<double> x{1.0, 2.0};
    const std::vector<double> b = x;
    klu.Solve(x);
    EXPECT_LE(MaxResidual(v, x, b), 1e-14);
  }
  EXPECT_EQ(klu.refactorisations(), 3);
  EXPECT_EQ(klu.full_factorisations(), 1);
  EXPECT_EQ(klu.refactor_fallbacks(), 0);
}

// With the diagonal pivot order of [[4, 1], [1, 3]], the matrix [[1e-12, 1], [1, 1]] has pivot
// growth 1e12 (u_22 = 1 - 1e12): the refactorisation must be rejected and the values factorised
// again with row pivoting, which gives x = (0, 1) + O(1e-12) for b = (1, 1).
TEST(KluSolver, FallsBackToAFullFactorisationWhenTheOldOrderIsUnstable) {
  KluSolver klu;
  klu.Analyse(SparsityPattern::Dense(2));
  klu.Factorise(TwoByTwo(4, 1, 1, 3));
  const auto v = TwoByTwo(1e-12, 1, 1, 1);
  klu.Factorise(v);
  EXPECT_EQ(klu.refactor_fallbacks(), 1);
  EXPECT_EQ(klu.full_factorisations(), 2);
  EXPECT_EQ(klu.refactorisations(), 0);
  std::vector<double> x{1.0, 1.0};
  klu.Solve(x);
  // Exact solution: x0 = 0 / (1e-12 - 1) = 0, x1 = 1.
  EXPECT_NEAR(x[0], 0.0, 1e-15);
  EXPECT_NEAR(x[1], 1.0, 1e-15);
  // det = 1e-12 - 1 < 0.
  EXPECT_EQ(klu.DeterminantSign(), -1);
  // And the next, stable change refactorises in the new order.
  klu.Factorise(TwoByTwo(1e-12, 1, 2, 1));
  EXPECT_EQ(klu.refactorisations(), 1);
}

TEST(KluSolver, FallsBackWhenTheOldPivotBecomesZero) {
  KluSolver klu;
  klu.Analyse(SparsityPattern::Dense(2));
  klu.Factorise(TwoByTwo(4, 1, 1, 3));
  klu.Factorise(TwoByTwo(0, 1, 1, 1));  // regular, but the old first pivot is exactly zero
  EXPECT_EQ(klu.refactor_fallbacks(), 1);
  std::vector<double> x{2.0, 3.0};
  klu.Solve(x);
  // [[0, 1], [1, 1]] x = (2, 3): x = (1, 2).
  EXPECT_NEAR(x[0], 1.0, 1e-15);
  EXPECT_NEAR(x[1], 2.0, 1e-15);
}

TEST(KluSolver, ReportsTheSingularColumnOfAStructurallySingularMatrix) {
  // Column 1 is empty: no pivot can be found there.
  SparsityPattern p;
  p.rows = p.cols = 3;
  p.column_starts = {0, 2, 2, 4};
  p.row_indices = {0, 1, 1, 2};
  KluSolver klu;
  klu.Analyse(p);
  try {
    klu.Factorise(std::vector<double>{1, 2, 3, 4});
    FAIL() << "no SingularMatrixError";
  } catch (const SingularMatrixError& e) {
    EXPECT_EQ(e.rcond(), 0.0);
    EXPECT_GE(e.pivot(), 0);
    EXPECT_LT(e.pivot(), 3);
  }
}

TEST(KluSolver, HandlesTheEmptyMatrix) {
  KluSolver klu;
  klu.Analyse(SparsityPattern::Dense(0));
  klu.Factorise(std::vector<double>{});
  std::vector<double> none;
  klu.Solve(none, 1);
  EXPECT_EQ(klu.DeterminantSign(), 1);
}

}  // namespace
}  // namespace gesim::linalg
