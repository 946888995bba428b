#include "gesim/linalg/dense_lu.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace gesim::linalg {
namespace {

using Matrix = Eigen::MatrixXd;
using VectorX = Eigen::VectorXd;

std::span<const double> Values(const Matrix& a) {
  return {a.data(), static_cast<size_t>(a.size())};
}

double RelativeResidual(const Matrix& a, const VectorX& x, const VectorX& b) {
  return (a * x - b).lpNorm<Eigen::Infinity>() /
         (a.lpNorm<Eigen::Infinity>() * x.lpNorm<Eigen::Infinity>());
}

TEST(DenseLu, SolvesRandomSystemsLikeEigen) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 1; n <= 30; ++n) {
    for (int trial = 0; trial < 5; ++trial) {
      Matrix a(n, n);
      for (int i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
      VectorX b(n);
      for (int i = 0; i < n; ++i) b[i] = u(rng);
      DenseLu lu;
      lu.Analyse(SparsityPattern::Dense(n));
      lu.Factorise(Values(a));
      VectorX x = b;
      lu.Solve({x.data(), static_cast<size_t>(n)});
      EXPECT_LE(RelativeResidual(a, x, b), 1e-12) << "n = " << n;
      const VectorX xe = Eigen::PartialPivLU<Matrix>(a).solve(b);
      const double cond = a.norm() * a.inverse().norm();
      EXPECT_LE((x - xe).lpNorm<Eigen::Infinity>(), 1e-13 * cond * xe.lpNorm<Eigen::Infinity>())
          << "n = " << n;
      const double det = a.determinant();
      EXPECT_EQ(lu.DeterminantSign(), det > 0 ? 1 : -1) << "n = " << n << " det " << det;
    }
  }
}

TEST(DenseLu, NeedsPivotingWhereTheLeadingEntryIsZero) {
  Matrix a(2, 2);
  a << 0, 1, 1, 0;  // det = -1
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(2));
  lu.Factorise(Values(a));
  std::vector<double> x = {3.0, 5.0};
  lu.Solve(x);
  EXPECT_DOUBLE_EQ(x[0], 5.0);
  EXPECT_DOUBLE_EQ(x[1], 3.0);
  EXPECT_EQ(lu.DeterminantSign(), -1);
}

TEST(DenseLu, SolvesSeveralRightHandSidesAtOnce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 12, count = 4;
  Matrix a(n, n);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
  Matrix b(n, count);
  for (int i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(n));
  lu.Factorise(Values(a));
  Matrix x = b;
  lu.Solve({x.data(), static_cast<size_t>(x.size())}, count);
  for (int r = 0; r < count; ++r) {
    EXPECT_LE(RelativeResidual(a, x.col(r), b.col(r)), 1e-12) << "rhs " << r;
  }
}

TEST(DenseLu, RefactorisesWithChangingValues) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 9;
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(n));
  for (int round = 0; round < 20; ++round) {
    Matrix a(n, n);
    for (int i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
    VectorX b = VectorX::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
    lu.Factorise(Values(a));
    VectorX x = b;
    lu.Solve({x.data(), static_cast<size_t>(n)});
    EXPECT_LE(RelativeResidual(a, x, b), 1e-12) << "round " << round;
    EXPECT_EQ(lu.DeterminantSign(), a.determinant() > 0 ? 1 : -1) << "round " << round;
  }
}

TEST(DenseLu, ScattersASparsePattern) {
  // A 5 x 5 arrow matrix given in CSC order.
  const int n = 5;
  Matrix a = Matrix::Zero(n, n);
  SparsityPattern p;
  p.rows = p.cols = n;
  std::vector<double> values;
  p.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == j || i == 0 || j == 0) {
        const double v = (i == j) ? 4.0 + i : 1.0 + 0.1 * (i + j);
        a(i, j) = v;
        p.row_indices.push_back(i);
        values.push_back(v);
      }
    }
    p.column_starts.push_back(static_cast<int>(p.row_indices.size()));
  }
  DenseLu lu;
  lu.Analyse(p);
  lu.Factorise(values);
  VectorX b = VectorX::LinSpaced(n, 1.0, 2.0);
  VectorX x = b;
  lu.Solve({x.data(), static_cast<size_t>(n)});
  EXPECT_LE(RelativeResidual(a, x, b), 1e-12);
  EXPECT_EQ(lu.DeterminantSign(), a.determinant() > 0 ? 1 : -1);
}

TEST(DenseLu, DetectsASingularMatrix) {
  const int n = 6;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix a(n, n);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
  a.col(4) = 2.0 * a.col(1) - a.col(2);  // rank n - 1
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(n));
  try {
    lu.Factorise(Values(a));
    FAIL() << "a rank-deficient matrix was factorised";
  } catch (const SingularMatrixError& e) {
    EXPECT_GE(e.pivot(), 0);
    EXPECT_LT(e.pivot(), n);
    EXPECT_LE(e.rcond(), 1e-12);
  }
  // The failed factorisation cannot be used.
  std::vector<double> x(n, 1.0);
  EXPECT_THROW(lu.Solve(x), DimensionError);
}

TEST(DenseLu, DetectsTheZeroMatrix) {
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(3));
  const std::vector<double> zero(9, 0.0);
  try {
    lu.Factorise(zero);
    FAIL() << "the zero matrix was factorised";
  } catch (const SingularMatrixError& e) {
    EXPECT_EQ(e.pivot(), 0);
    EXPECT_EQ(e.rcond(), 0.0);
  }
}

TEST(DenseLu, AcceptsAWellConditionedMatrixOfTinyScale) {
  // Singularity is relative to ||A||: a scaled identity is fine at any scale.
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(3));
  std::vector<double> a = {1e-200, 0, 0, 0, 1e-200, 0, 0, 0, 1e-200};
  lu.Factorise(a);
  std::vector<double> x = {1e-200, 2e-200, 3e-200};
  lu.Solve(x);
  EXPECT_DOUBLE_EQ(x[0], 1.0);
  EXPECT_DOUBLE_EQ(x[1], 2.0);
  EXPECT_DOUBLE_EQ(x[2], 3.0);
}

TEST(DenseLu, RejectsNaNAndInfinity) {
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(2));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> with_nan = {1.0, nan, 0.0, 1.0};
  const std::vector<double> with_inf = {1.0, 0.0, -inf, 1.0};
  EXPECT_THROW(lu.Factorise(with_nan), NonFiniteInputError);
  EXPECT_THROW(lu.Factorise(with_inf), NonFiniteInputError);
  const std::vector<double> ok = {2.0, 0.0, 0.0, 4.0};
  lu.Factorise(ok);
  std::vector<double> b = {1.0, nan};
  EXPECT_THROW(lu.Solve(b), NonFiniteInputError);
  std::vector<double> c = {2.0, 4.0};
  lu.Solve(c);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  EXPECT_DOUBLE_EQ(c[1], 1.0);
}

TEST(DenseLu, RejectsWrongSizes) {
  DenseLu lu;
  SparsityPattern rect;
  rect.rows = 2;
  rect.cols = 3;
  rect.column_starts = {0, 0, 0, 0};
  EXPECT_THROW(lu.Analyse(rect), DimensionError);
  lu.Analyse(SparsityPattern::Dense(3));
  const std::vector<double> short_values(8, 1.0);
  EXPECT_THROW(lu.Factorise(short_values), DimensionError);
  const std::vector<double> id = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  lu.Factorise(id);
  std::vector<double> rhs(5, 1.0);
  EXPECT_THROW(lu.Solve(rhs, 2), DimensionError);
}

// A random sparse pattern with a full diagonal (so that it is structurally nonsingular).
SparsityPattern RandomPattern(int n, double density, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SparsityPattern p;
  p.rows = p.cols = n;
  p.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == j || u(rng) < density) p.row_indices.push_back(i);
    }
    p.column_starts.push_back(static_cast<int>(p.row_indices.size()));
  }
  return p;
}

Matrix ToDense(const SparsityPattern& p, const std::vector<double>& values) {
  Matrix a = Matrix::Zero(p.rows, p.cols);
  for (int j = 0; j < p.cols; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      a(p.row_indices[k], j) = values[k];
    }
  }
  return a;
}

// Sparse patterns take the replay path after the first factorisation: same accuracy, same
// determinant sign as Eigen, over values that drift as a Jacobian does along a trajectory.
TEST(DenseLu, ReplaysTheRecordedPivotSequenceOnSparsePatterns) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {3, 8, 15, 30}) {
    const SparsityPattern p = RandomPattern(n, 0.25, rng);
    std::vector<double> base(p.nonzeros()), drift(p.nonzeros());
    for (auto& v : base) v = u(rng);
    for (auto& v : drift) v = u(rng);
    DenseLu lu;
    lu.Analyse(p);
    for (int step = 0; step < 50; ++step) {
      std::vector<double> values(p.nonzeros());
      for (int k = 0; k < p.nonzeros(); ++k) values[k] = base[k] + 0.002 * step * drift[k];
      const Matrix a = ToDense(p, values);
      VectorX b = VectorX::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
      lu.Factorise(values);
      VectorX x = b;
      lu.Solve({x.data(), static_cast<size_t>(n)});
      EXPECT_LE(RelativeResidual(a, x, b), 1e-12) << "n = " << n << " step " << step;
      const VectorX xe = Eigen::PartialPivLU<Matrix>(a).solve(b);
      const double cond = a.norm() * a.inverse().norm();
      EXPECT_LE((x - xe).lpNorm<Eigen::Infinity>(), 1e-13 * cond * xe.lpNorm<Eigen::Infinity>());
      EXPECT_EQ(lu.DeterminantSign(), a.determinant() > 0 ? 1 : -1) << "n = " << n;
    }
    // Small drifts keep the pivot order: nearly every factorisation was a replay.
    EXPECT_GE(lu.replayed_factorisations(), 40) << "n = " << n;
    EXPECT_EQ(lu.replayed_factorisations() + lu.dense_factorisations(), 50);
  }
}

TEST(DenseLu, FallsBackToTheDensePathWhenThePivotOrderChanges) {
  // [[a, 1, 0], [b, 0, 1], [0, 1, 1]] in CSC; the pivot of column 0 is the larger of a and b.
  SparsityPattern p;
  p.rows = p.cols = 3;
  p.column_starts = {0, 2, 4, 6};
  p.row_indices = {0, 1, 0, 2, 1, 2};
  DenseLu lu;
  lu.Analyse(p);
  auto check = [&](double a, double b) {
    const std::vector<double> values = {a, b, 1.0, 1.0, 1.0, 1.0};
    lu.Factorise(values);
    std::vector<double> x = {1.0, 2.0, 3.0};
    lu.Solve(x);
    const Matrix m = ToDense(p, values);
    const Eigen::Vector3d xv(x[0], x[1], x[2]);
    EXPECT_LE((m * xv - Eigen::Vector3d(1, 2, 3)).norm(), 1e-14);
    EXPECT_EQ(lu.DeterminantSign(), m.determinant() > 0 ? 1 : -1);
  };
  check(2.0, 1.0);  // dense, records "row 0 first"
  check(2.1, 1.0);  // replay
  EXPECT_EQ(lu.replayed_factorisations(), 1);
  check(0.1, 3.0);  // |a| < 0.5 |b|: the recorded pivot is rejected, dense again
  EXPECT_EQ(lu.dense_factorisations(), 2);
  check(0.2, 3.0);  // replay of the new order
  EXPECT_EQ(lu.replayed_factorisations(), 2);
}

TEST(DenseLu, ReplayDetectsASingularMatrix) {
  SparsityPattern p;
  p.rows = p.cols = 3;
  p.column_starts = {0, 2, 4, 6};
  p.row_indices = {0, 1, 0, 2, 1, 2};
  DenseLu lu;
  lu.Analyse(p);
  lu.Factorise(std::vector<double>{2.0, 1.0, 1.0, 1.0, 1.0, 1.0});
  // det [[a,1,0],[b,0,1],[0,1,1]] = -a - b: singular for b = -a.
  EXPECT_THROW(lu.Factorise(std::vector<double>{2.0, -2.0, 1.0, 1.0, 1.0, 1.0}),
               SingularMatrixError);
  std::vector<double> x = {1.0, 1.0, 1.0};
  EXPECT_THROW(lu.Solve(x), DimensionError);
}

TEST(DenseLu, ReplayGivesTheSameSolutionAsTheDensePath) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SparsityPattern p = RandomPattern(15, 0.2, rng);
  std::vector<double> values(p.nonzeros());
  for (auto& v : values) v = u(rng);
  DenseLu replay, dense;
  replay.Analyse(p);
  dense.Analyse(p);
  dense.set_replay(false);
  replay.Factorise(values);
  replay.Factorise(values);  // the second one replays
  dense.Factorise(values);
  ASSERT_EQ(replay.replayed_factorisations(), 1);
  ASSERT_EQ(dense.replayed_factorisations(), 0);
  std::vector<double> x(30), y(30);
  for (size_t i = 0; i < x.size(); ++i) x[i] = y[i] = u(rng);
  replay.Solve(x, 2);
  dense.Solve(y, 2);
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], y[i], 1e-12 * (1 + std::abs(y[i])));
  EXPECT_EQ(replay.DeterminantSign(), dense.DeterminantSign());
}

}  // namespace
}  // namespace gesim::linalg

namespace gesim::linalg {
namespace {

// A full 40 x 40 pattern has no elimination program worth replaying: after at most
// kMaxFailedRecordings recordings every factorisation takes the dense path alone, instead of
// paying for a pivot-order search (more costly than the LU itself) at every call.
TEST(DenseLu, StopsRecordingWhenThePatternIsTooDenseToReplay) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 40;
  Matrix a(n, n);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = u(rng);
  DenseLu lu;
  lu.Analyse(SparsityPattern::Dense(n));
  for (int call = 0; call < 10; ++call) {
    lu.Factorise(Values(a));
    VectorX x = VectorX::Ones(n);
    lu.Solve({x.data(), static_cast<size_t>(n)});
    EXPECT_LE(RelativeResidual(a, x, VectorX::Ones(n)), 1e-12);
  }
  EXPECT_EQ(lu.dense_factorisations(), 10);
  EXPECT_LE(lu.recordings(), 2);
}

}  // namespace
}  // namespace gesim::linalg
