#include "gesim/linalg/dense_qr.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace gesim::linalg {
namespace {

using Matrix = Eigen::MatrixXd;
using VectorX = Eigen::VectorXd;

// The full m x n pattern, column-major like Eigen's storage.
SparsityPattern Full(int m, int n) {
  SparsityPattern p;
  p.rows = m;
  p.cols = n;
  p.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) p.row_indices.push_back(i);
    p.column_starts.push_back(static_cast<int>(p.row_indices.size()));
  }
  return p;
}

std::span<const double> Values(const Matrix& a) {
  return {a.data(), static_cast<size_t>(a.size())};
}

Matrix Random(int m, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix a(m, n);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
  return a;
}

TEST(DenseQr, SquareSystemsAndDeterminantSignsMatchEigensLu) {
  std::mt19937 rng(1);
  for (int n = 1; n <= 20; ++n) {
    const Matrix a = Random(n, n, rng);
    const VectorX b = Random(n, 1, rng);
    DenseQr qr;
    qr.Analyse(Full(n, n));
    qr.Factorise(Values(a));
    VectorX x = b;
    qr.Solve({x.data(), static_cast<size_t>(n)});
    const VectorX expected = a.partialPivLu().solve(b);
    const double cond = a.norm() * a.inverse().norm();
    EXPECT_LE((x - expected).norm(), 1e-14 * cond * expected.norm()) << "n = " << n;
    EXPECT_EQ(qr.DeterminantSign(), a.determinant() > 0 ? 1 : -1) << "n = " << n;
  }
}

// Redundant equations: rows that are combinations of others. A consistent right-hand side is
// solved exactly, as the velocity and acceleration of a redundant mechanism must be.
TEST(DenseQr, ConsistentOverdeterminedSystemsAreSolvedExactly) {
  std::mt19937 rng(2);
  for (int n = 1; n <= 12; ++n) {
    const Matrix base = Random(n, n, rng);
    const Matrix mix = Random(3, n, rng);
    Matrix a(n + 3, n);
    a << base, mix * base;  // three dependent rows
    const VectorX x_true = Random(n, 1, rng);
    VectorX b = a * x_true;
    DenseQr qr;
    qr.Analyse(Full(n + 3, n));
    qr.Factorise(Values(a));
    EXPECT_EQ(qr.DeterminantSign(), 0);
    qr.Solve({b.data(), static_cast<size_t>(n + 3)});
    const double cond = base.norm() * base.inverse().norm();
    EXPECT_LE((b.head(n) - x_true).norm(), 1e-14 * cond * x_true.norm()) << "n = " << n;
    EXPECT_LE(b.tail(3).norm(), 1e-13 * cond * x_true.norm()) << "consistent: no residual";
  }
}

// An inconsistent right-hand side gives the least-squares solution (the normal equations'),
// and the tail of the solved vector is its residual.
TEST(DenseQr, InconsistentSystemsGiveTheLeastSquaresSolutionAndItsResidual) {
  std::mt19937 rng(3);
  const Matrix a = Random(9, 5, rng);
  const VectorX b = Random(9, 1, rng);
  DenseQr qr;
  qr.Analyse(Full(9, 5));
  qr.Factorise(Values(a));
  VectorX x = b;
  qr.Solve({x.data(), 9});
  const VectorX expected = (a.transpose() * a).ldlt().solve(a.transpose() * b);
  EXPECT_LE((x.head(5) - expected).norm(), 1e-12 * expected.norm());
  EXPECT_NEAR(x.tail(4).norm(), (a * expected - b).norm(), 1e-12);
}

TEST(DenseQr, ColumnRankBelowTheUnknownsIsSingular) {
  std::mt19937 rng(4);
  Matrix a = Random(6, 4, rng);
  a.col(2) = 0.5 * a.col(0) - 2.0 * a.col(3);  // column rank 3
  DenseQr qr;
  qr.Analyse(Full(6, 4));
  EXPECT_THROW(qr.Factorise(Values(a)), SingularMatrixError);
  Matrix nan = Random(6, 4, rng);
  nan(1, 1) = std::nan("");
  EXPECT_THROW(qr.Factorise(Values(nan)), NonFiniteInputError);
}

TEST(DenseQr, RefusesMoreColumnsThanRowsAndWrongSizes) {
  DenseQr qr;
  EXPECT_THROW(qr.Analyse(Full(3, 4)), DimensionError);
  qr.Analyse(Full(4, 3));
  std::vector<double> short_values(5, 1.0);
  EXPECT_THROW(qr.Factorise(short_values), DimensionError);
}

}  // namespace
}  // namespace gesim::linalg
