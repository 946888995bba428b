// dense-blis specifics; the conformance suite covers what every backend must do.
#include "gesim/linalg/blis_lu.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#ifdef GESIM_HAVE_LAPACK
#include "gesim/linalg/lapack_lu.h"
#endif

namespace gesim::linalg {
namespace {

SparsityPattern Full(int n) {
  SparsityPattern p;
  p.rows = p.cols = n;
  for (int j = 0; j <= n; ++j) p.column_starts.push_back(j * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) p.row_indices.push_back(i);
  }
  return p;
}

Eigen::MatrixXd RandomMatrix(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) a(i, j) = u(rng);
  }
  return a;
}

std::vector<double> Values(const Eigen::MatrixXd& a) {
  return std::vector<double>(a.data(), a.data() + a.size());
}

// Sizes around the block edges (one panel, the base width, several blocks and the wide blocks of
// n >= 1500 are left to the benchmark): the solution matches Eigen's partial-pivoting LU, and the
// determinant sign its determinant's.
TEST(BlisLu, MatchesEigenAcrossBlockEdges) {
  for (int n : {1, 2, 7, 8, 9, 127, 128, 129, 300}) {
    const Eigen::MatrixXd a = RandomMatrix(n, static_cast<unsigned>(n));
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    const Eigen::PartialPivLU<Eigen::MatrixXd> eigen(a);
    const Eigen::VectorXd expected = eigen.solve(b);
    BlisLu lu;
    lu.Analyse(Full(n));
    lu.Factorise(Values(a));
    std::vector<double> x(b.data(), b.data() + n);
    lu.Solve(x);
    const double cond = 1.0 / eigen.rcond();
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(x[i], expected[i], 1e-13 * cond * (1.0 + expected.lpNorm<Eigen::Infinity>()))
          << "n = " << n << ", i = " << i;
    }
    EXPECT_EQ(lu.DeterminantSign(), eigen.determinant() > 0.0 ? 1 : -1) << "n = " << n;
  }
}

// Two threads inside the call give the same factors up to rounding (the gemm splits work, it
// does not change the pivot choice on a well-separated matrix).
TEST(BlisLu, TwoThreadsSolveLikeOne) {
  const int n = 400;
  const Eigen::MatrixXd a = RandomMatrix(n, 11) + n * Eigen::MatrixXd::Identity(n, n);
  BlisLu one, two;
  two.SetThreads(2);
  EXPECT_EQ(two.threads(), 2);
  for (BlisLu* lu : {&one, &two}) {
    lu->Analyse(Full(n));
    lu->Factorise(Values(a));
  }
  std::vector<double> x1(2 * n, 1.0), x2(2 * n, 1.0);
  for (int i = 0; i < n; ++i) x1[n + i] = x2[n + i] = i;
  one.Solve(x1, 2);
  two.Solve(x2, 2);
  for (int i = 0; i < 2 * n; ++i) EXPECT_NEAR(x1[i], x2[i], 1e-12 * (1.0 + std::abs(x1[i])));
  // and both solve the system
  const Eigen::VectorXd r =
      a * Eigen::Map<Eigen::VectorXd>(x2.data(), n) - Eigen::VectorXd::Ones(n);
  EXPECT_LT(r.lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(BlisLu, ThreadsBelowOneMeanOne) {
  BlisLu lu;
  lu.SetThreads(0);
  EXPECT_EQ(lu.threads(), 1);
  lu.SetThreads(-3);
  EXPECT_EQ(lu.threads(), 1);
}

// An upper-triangular matrix (no interchanges): I with a(n-1,n-1) = 1e-20 and a(0,n-1) = 1.
// ||A||_1 = 1 + 1e-20, ||A^-1||_1 = 2e20 exactly (its last column is (-1e20, 0..., 1e20)),
// so rcond = 1 / (2e20 (1 + 1e-20)); Hager's estimate is exact on this matrix.
TEST(BlisLu, SingularErrorCarriesPivotAndRcond) {
  const int n = 50;
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n);
  a(n - 1, n - 1) = 1e-20;
  a(0, n - 1) = 1.0;
  BlisLu lu;
  lu.Analyse(Full(n));
  try {
    lu.Factorise(Values(a));
    FAIL() << "no SingularMatrixError";
  } catch (const SingularMatrixError& e) {
    EXPECT_EQ(e.pivot(), n - 1);
    EXPECT_NEAR(e.rcond(), 0.5e-20, 0.05e-20);
  }
  EXPECT_THROW(
      {
        std::vector<double> x(n, 1.0);
        lu.Solve(x);
      },
      DimensionError);
}

#ifdef GESIM_HAVE_LAPACK
// Cross-check of the rcond estimate against LAPACK's dgecon (an independent implementation)
// on a matrix singular to working precision: rank n - 1 plus a perturbation of 1e-18.
TEST(BlisLu, RcondAgreesWithLapack) {
  const int n = 80;
  Eigen::MatrixXd a = RandomMatrix(n, 5);
  a.col(n - 1) = a.col(0) - 0.5 * a.col(3) + 1e-18 * RandomMatrix(n, 6).col(0);
  double rcond_blis = -1.0, rcond_lapack = -1.0;
  BlisLu blis;
  LapackLu lapack;
  blis.Analyse(Full(n));
  lapack.Analyse(Full(n));
  try {
    blis.Factorise(Values(a));
  } catch (const SingularMatrixError& e) {
    rcond_blis = e.rcond();
  }
  try {
    lapack.Factorise(Values(a));
  } catch (const SingularMatrixError& e) {
    rcond_lapack = e.rcond();
  }
  ASSERT_GE(rcond_blis, 0.0) << "dense-blis did not report the matrix singular";
  ASSERT_GE(rcond_lapack, 0.0) << "dense-lapack did not report the matrix singular";
  EXPECT_LT(rcond_blis, 1e-14);
  if (rcond_lapack > 0.0 && rcond_blis > 0.0) {
    EXPECT_LT(std::abs(std::log10(rcond_blis / rcond_lapack)), 1.0)
        << "blis " << rcond_blis << " lapack " << rcond_lapack;
  }
}
#endif

TEST(BlisLu, VersionNamesBlisAndItsThreading) {
  const std::string v = BlisLu::LibraryVersion();
  EXPECT_EQ(v.rfind("BLIS ", 0), 0u) << v;
  EXPECT_NE(v.find("(OpenMP)"), std::string::npos) << v;
}

}  // namespace
}  // namespace gesim::linalg
