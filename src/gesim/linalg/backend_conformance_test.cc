// The conformance suite: every registered backend (dense-small included) must solve the same
// systems to the same standard and fail in the same typed way.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gesim/linalg/backend_registry.h"
#include "gesim/linalg/linalg_test_support.h"
#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {
namespace {

using testing::FromColumns;
using testing::Multiply;
using testing::ToDense;

struct Matrix {
  SparsityPattern pattern;
  std::vector<double> values;
};

// Random values on `pattern` with row i dominated by its entry in column (i + shift) % n, which
// must be in the pattern: |a_dominant| = 1 + sum of the row's other |a_ij|, of random sign. Such
// a matrix is a row permutation of a strictly diagonally dominant one: ||A^-1||_inf <= 1.
std::vector<double> DominantValues(const SparsityPattern& p, std::mt19937& rng, int shift = 0,
                                   double others = 1.0) {
  const int n = p.rows;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(p.nonzeros());
  std::vector<double> row_sum(n, 0.0);
  std::vector<int> dominant(n, -1);
  for (int j = 0; j < n; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      const int i = p.row_indices[k];
      if (j == (i + shift) % n) {
        dominant[i] = k;
      } else {
        v[k] = others * u(rng);
        row_sum[i] += std::abs(v[k]);
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (dominant[i] < 0) ADD_FAILURE() << "dominant entry of row " << i << " not in the pattern";
    v[dominant[i]] = (u(rng) < 0.0 ? -1.0 : 1.0) * (1.0 + row_sum[i] + 0.5 * std::abs(u(rng)));
  }
  return v;
}

// Off-diagonal entries present with probability `density`; the diagonal always.
SparsityPattern RandomPattern(int n, double density, std::mt19937& rng) {
  std::bernoulli_distribution keep(density);
  std::vector<std::set<int>> columns(n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == j || keep(rng)) columns[j].insert(i);
    }
  }
  return FromColumns(n, columns);
}

SparsityPattern BandedPattern(int n, int half_bandwidth) {
  std::vector<std::set<int>> columns(n);
  for (int j = 0; j < n; ++j) {
    for (int i = std::max(0, j - half_bandwidth); i <= std::min(n - 1, j + half_bandwidth); ++i) {
      columns[j].insert(i);
    }
  }
  return FromColumns(n, columns);
}

// A multibody Jacobian in block form: dense diagonal blocks of 2 to 6 rows (a body's
// constraints on its own coordinates), each block coupled to one or two earlier blocks by
// sparse off-diagonal blocks (the joints to bodies already solved): block lower triangular.
SparsityPattern MbsBlockPattern(int n, std::mt19937& rng) {
  std::uniform_int_distribution<int> block_size(2, 6);
  std::bernoulli_distribution keep(0.4);
  std::vector<int> starts{0};
  while (starts.back() < n) starts.push_back(std::min(n, starts.back() + block_size(rng)));
  const int blocks = static_cast<int>(starts.size()) - 1;
  std::vector<std::set<int>> columns(n);
  for (int b = 0; b < blocks; ++b) {
    for (int j = starts[b]; j < starts[b + 1]; ++j) {
      for (int i = starts[b]; i < starts[b + 1]; ++i) columns[j].insert(i);
    }
    for (int c = 0; c < 2 && b > 0; ++c) {
      const int earlier = std::uniform_int_distribution<int>(0, b - 1)(rng);
      for (int j = starts[earlier]; j < starts[earlier + 1]; ++j) {
        for (int i = starts[b]; i < starts[b + 1]; ++i) {
          if (keep(rng)) columns[j].insert(i);
        }
      }
    }
  }
  return FromColumns(n, columns);
}

// Adds the entries (i, (i + shift) % n) to a pattern.
SparsityPattern WithShiftedDiagonal(const SparsityPattern& p, int shift) {
  const int n = p.rows;
  std::vector<std::set<int>> columns(n);
  for (int j = 0; j < n; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      columns[j].insert(p.row_indices[k]);
    }
  }
  for (int i = 0; i < n; ++i) columns[(i + shift) % n].insert(i);
  return FromColumns(n, columns);
}

double NormInf(const SparsityPattern& p, const std::vector<double>& v) {
  std::vector<double> row(p.rows, 0.0);
  for (int j = 0; j < p.cols; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      row[p.row_indices[k]] += std::abs(v[k]);
    }
  }
  return *std::max_element(row.begin(), row.end());
}

constexpr double kResidualTolerance = 1e-12;

class BackendConformance : public ::testing::TestWithParam<std::string> {
 protected:
  // A backend that cannot run on this machine (a GPU backend without a device) is skipped, with
  // its reason.
  void SetUp() override {
    const std::string why = BackendRegistry::Instance().Get(GetParam()).WhyUnavailable();
    if (!why.empty()) GTEST_SKIP() << why;
  }

  std::unique_ptr<LinearSolver> NewSolver() const {
    auto solver = BackendRegistry::Instance().Create(GetParam());
    EXPECT_EQ(solver->name(), GetParam());
    return solver;
  }

  // Factorises `values` (already analysed), solves `count` random right-hand sides of a known
  // solution and checks the scaled residual ||Ax - b|| / (||A|| ||x||) and the forward error
  // (the matrices are well conditioned: ||A^-1||_inf <= 1).
  static void CheckSolves(LinearSolver& solver, const SparsityPattern& p,
                          const std::vector<double>& values, std::mt19937& rng, int count = 1) {
    const int n = p.rows;
    solver.Factorise(values);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> x_true(static_cast<size_t>(n) * count), rhs;
    for (double& x : x_true) x = u(rng);
    for (int r = 0; r < count; ++r) {
      const auto b = Multiply(p, values, x_true.data() + static_cast<size_t>(r) * n);
      rhs.insert(rhs.end(), b.begin(), b.end());
    }
    const std::vector<double> b_all = rhs;
    solver.Solve(rhs, count);
    const double norm_a = NormInf(p, values);
    for (int r = 0; r < count; ++r) {
      const double* x = rhs.data() + static_cast<size_t>(r) * n;
      const auto ax = Multiply(p, values, x);
      double residual = 0.0, norm_x = 0.0, error = 0.0;
      for (int i = 0; i < n; ++i) {
        residual = std::max(residual, std::abs(ax[i] - b_all[static_cast<size_t>(r) * n + i]));
        norm_x = std::max(norm_x, std::abs(x[i]));
        error = std::max(error, std::abs(x[i] - x_true[static_cast<size_t>(r) * n + i]));
      }
      ASSERT_GT(norm_x, 0.0);
      EXPECT_LE(residual / (norm_a * norm_x), kResidualTolerance) << "right-hand side " << r;
      EXPECT_LE(error / norm_x, 1e-10) << "right-hand side " << r;
    }
  }
};

TEST_P(BackendConformance, SolvesRandomPatternsOfEverySizeAndDensity) {
  std::mt19937 rng(11);
  for (int n : {1, 2, 3, 7, 12, 36, 60, 150, 500}) {
    for (double density : {0.05, 0.3, 1.0}) {
      if (n == 500 && density > 0.05) continue;  // one large case per pattern family
      SCOPED_TRACE("n = " + std::to_string(n) + ", density " + std::to_string(density));
      const auto p = RandomPattern(n, density, rng);
      auto solver = NewSolver();
      solver->Analyse(p);
      CheckSolves(*solver, p, DominantValues(p, rng), rng);
    }
  }
}

TEST_P(BackendConformance, SolvesADenseMatrixOf300) {
  std::mt19937 rng(12);
  const auto p = SparsityPattern::Dense(300);
  auto solver = NewSolver();
  solver->Analyse(p);
  CheckSolves(*solver, p, DominantValues(p, rng), rng);
}

TEST_P(BackendConformance, SolvesBandedPatterns) {
  std::mt19937 rng(13);
  for (int n : {1, 4, 30, 200, 500}) {
    for (int half_bandwidth : {1, 3, 10}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", half bandwidth " +
                   std::to_string(half_bandwidth));
      const auto p = BandedPattern(n, half_bandwidth);
      auto solver = NewSolver();
      solver->Analyse(p);
      CheckSolves(*solver, p, DominantValues(p, rng), rng);
    }
  }
}

TEST_P(BackendConformance, SolvesMultibodyBlockPatterns) {
  std::mt19937 rng(14);
  for (int n : {2, 9, 45, 120, 500}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const auto p = MbsBlockPattern(n, rng);
    auto solver = NewSolver();
    solver->Analyse(p);
    CheckSolves(*solver, p, DominantValues(p, rng), rng);
  }
}

TEST_P(BackendConformance, RefactorisesChangingValuesOnOnePattern) {
  std::mt19937 rng(15);
  for (int n : {5, 60, 250}) {
    const SparsityPattern patterns[] = {RandomPattern(n, 0.1, rng), BandedPattern(n, 2),
                                        MbsBlockPattern(n, rng)};
    for (const auto& p : patterns) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", " + std::to_string(p.nonzeros()) + " nonzeros");
      auto solver = NewSolver();
      solver->Analyse(p);
      for (int step = 0; step < 6; ++step) {
        SCOPED_TRACE("factorisation " + std::to_string(step));
        CheckSolves(*solver, p, DominantValues(p, rng), rng);
      }
    }
  }
}

// The pivot order that suits the first values (dominant diagonal) is unstable for the second
// (tiny diagonal, dominant entries at (i, i + 1)): a backend that keeps old pivots must notice.
TEST_P(BackendConformance, StaysCorrectWhenThePivotOrderMustChange) {
  std::mt19937 rng(16);
  for (int n : {3, 40, 300}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const auto p = WithShiftedDiagonal(RandomPattern(n, n > 100 ? 0.02 : 0.1, rng), 1);
    auto solver = NewSolver();
    solver->Analyse(p);
    CheckSolves(*solver, p, DominantValues(p, rng, 0), rng);
    CheckSolves(*solver, p, DominantValues(p, rng, 0), rng);
    auto shifted = DominantValues(p, rng, 1, 1e-3);
    for (int j = 0; j < n; ++j) {
      const int k = p.Find(j, j);
      shifted[k] = 1e-10 * (shifted[k] < 0.0 ? -1.0 : 1.0);
    }
    CheckSolves(*solver, p, shifted, rng);
    CheckSolves(*solver, p, DominantValues(p, rng, 0), rng);
  }
}

TEST_P(BackendConformance, SolvesSeveralRightHandSidesAtOnce) {
  std::mt19937 rng(17);
  for (int n : {1, 8, 100}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const auto p = RandomPattern(n, 0.2, rng);
    auto solver = NewSolver();
    solver->Analyse(p);
    CheckSolves(*solver, p, DominantValues(p, rng), rng, 5);
    // No right-hand side at all is a valid, empty solve.
    std::vector<double> none;
    EXPECT_NO_THROW(solver->Solve(none, 0));
  }
}

TEST_P(BackendConformance, DeterminantSignAgreesWithEigen) {
  std::mt19937 rng(18);
  int negative = 0, positive = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 12;
    const auto p = WithShiftedDiagonal(RandomPattern(n, 0.4, rng), trial % n);
    // Dominant entries off the diagonal for some trials: the factorisation must permute rows.
    const auto values = DominantValues(p, rng, trial % n);
    auto solver = NewSolver();
    solver->Analyse(p);
    solver->Factorise(values);
    const double det = ToDense(p, values).fullPivLu().determinant();
    ASSERT_NE(det, 0.0);
    const int expected = det > 0.0 ? 1 : -1;
    (expected > 0 ? positive : negative) += 1;
    EXPECT_EQ(solver->DeterminantSign(), expected) << "trial " << trial << ", n = " << n;
  }
  // The trials cover both signs.
  EXPECT_GT(negative, 10);
  EXPECT_GT(positive, 10);
}

// Makes row `copy` equal to row `source` (pattern and values): exactly singular.
Matrix DuplicateRow(int n, double density, int source, int copy, std::mt19937& rng) {
  const auto base = RandomPattern(n, density, rng);
  std::vector<std::set<int>> columns(n);
  for (int j = 0; j < n; ++j) {
    for (int k = base.column_starts[j]; k < base.column_starts[j + 1]; ++k) {
      const int i = base.row_indices[k];
      if (i != copy) columns[j].insert(i);
      if (i == source) columns[j].insert(copy);
    }
  }
  columns[copy].insert(copy);
  columns[source].insert(source);
  Matrix m{FromColumns(n, columns), {}};
  m.values = DominantValues(m.pattern, rng);
  for (int j = 0; j < n; ++j) {
    const int ks = m.pattern.Find(source, j);
    const int kc = m.pattern.Find(copy, j);
    if (kc >= 0) m.values[kc] = ks >= 0 ? m.values[ks] : 0.0;
  }
  return m;
}

void ExpectSingular(LinearSolver& solver, const Matrix& m) {
  solver.Analyse(m.pattern);
  try {
    solver.Factorise(m.values);
    ADD_FAILURE() << "no SingularMatrixError";
  } catch (const SingularMatrixError& e) {
    EXPECT_GE(e.pivot(), 0);
    EXPECT_LT(e.pivot(), m.pattern.rows);
    EXPECT_GE(e.rcond(), 0.0);
    EXPECT_LT(e.rcond(), 1e-10);
  }
  // A failed factorisation leaves nothing to solve with.
  std::vector<double> b(m.pattern.rows, 1.0);
  EXPECT_THROW(solver.Solve(b), Error);
}

TEST_P(BackendConformance, RaisesSingularMatrixError) {
  std::mt19937 rng(19);
  auto solver = NewSolver();
  {
    SCOPED_TRACE("duplicate rows, dense");
    ExpectSingular(*solver, DuplicateRow(6, 1.0, 1, 4, rng));
  }
  {
    SCOPED_TRACE("duplicate rows, sparse");
    ExpectSingular(*solver, DuplicateRow(120, 0.05, 7, 90, rng));
  }
  {
    SCOPED_TRACE("the zero matrix");
    const auto p = RandomPattern(10, 0.3, rng);
    ExpectSingular(*solver, Matrix{p, std::vector<double>(p.nonzeros(), 0.0)});
  }
  {
    // Column 3 = column 0 + column 1 (rounded): singular to working precision, not exactly.
    SCOPED_TRACE("dependent columns");
    const int n = 8;
    const auto p = SparsityPattern::Dense(n);
    auto v = DominantValues(p, rng);
    for (int i = 0; i < n; ++i) v[3 * n + i] = 0.1 * v[i] + 0.7 * v[n + i];
    ExpectSingular(*solver, Matrix{p, v});
  }
  {
    SCOPED_TRACE("1 x 1 zero");
    ExpectSingular(*solver, Matrix{SparsityPattern::Dense(1), {0.0}});
  }
  // The solver recovers: a regular matrix on a new pattern factorises again.
  const auto p = RandomPattern(30, 0.2, rng);
  solver->Analyse(p);
  CheckSolves(*solver, p, DominantValues(p, rng), rng);
}

TEST_P(BackendConformance, RaisesSingularMatrixErrorAfterGoodFactorisations) {
  std::mt19937 rng(20);
  const Matrix m = DuplicateRow(50, 0.1, 3, 30, rng);
  auto solver = NewSolver();
  solver->Analyse(m.pattern);
  // The same pattern with regular values first (a backend keeping pivots then refactorises).
  auto regular = DominantValues(m.pattern, rng);
  CheckSolves(*solver, m.pattern, regular, rng);
  CheckSolves(*solver, m.pattern, regular, rng);
  EXPECT_THROW(solver->Factorise(m.values), SingularMatrixError);
  std::vector<double> b(50, 1.0);
  EXPECT_THROW(solver->Solve(b), Error);
  CheckSolves(*solver, m.pattern, regular, rng);
}

TEST_P(BackendConformance, RejectsNaNAndInfinity) {
  std::mt19937 rng(21);
  for (int n : {1, 20}) {
    const auto p = RandomPattern(n, 0.3, rng);
    const auto good = DominantValues(p, rng);
    auto solver = NewSolver();
    solver->Analyse(p);
    for (double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()}) {
      auto values = good;
      values[values.size() / 2] = bad;
      EXPECT_THROW(solver->Factorise(values), NonFiniteInputError);
      std::vector<double> b(n, 1.0);
      EXPECT_THROW(solver->Solve(b), Error);  // nothing left to solve with
      solver->Factorise(good);
      b[n - 1] = bad;
      EXPECT_THROW(solver->Solve(b), NonFiniteInputError);
      CheckSolves(*solver, p, good, rng);
    }
  }
}

TEST_P(BackendConformance, RaisesDimensionError) {
  std::mt19937 rng(22);
  auto solver = NewSolver();
  SparsityPattern rectangular;
  rectangular.rows = 3;
  rectangular.cols = 2;
  rectangular.column_starts = {0, 1, 2};
  rectangular.row_indices = {0, 1};
  EXPECT_THROW(solver->Analyse(rectangular), DimensionError);
  const auto p = RandomPattern(10, 0.3, rng);
  solver->Analyse(p);
  auto values = DominantValues(p, rng);
  std::vector<double> too_few(values.begin(), values.end() - 1);
  EXPECT_THROW(solver->Factorise(too_few), DimensionError);
  solver->Factorise(values);
  std::vector<double> short_rhs(9, 1.0);
  EXPECT_THROW(solver->Solve(short_rhs), DimensionError);
  std::vector<double> two(20, 1.0);
  EXPECT_THROW(solver->Solve(two, 3), DimensionError);
  EXPECT_NO_THROW(solver->Solve(two, 2));
}

std::vector<std::string> RegisteredNames() {
  std::vector<std::string> names;
  for (const auto& b : BackendRegistry::Instance().backends()) names.push_back(b.name);
  return names;
}

// "sparse-klu" -> "sparse_klu": test names allow letters, digits and underscores only.
std::string TestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Registered, BackendConformance, ::testing::ValuesIn(RegisteredNames()),
                         TestName);

}  // namespace
}  // namespace gesim::linalg
