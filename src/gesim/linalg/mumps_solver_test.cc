// MUMPS-specific behaviour; what every backend must do is in backend_conformance_test.cc.
#include "gesim/linalg/mumps_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <exception>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "gesim/linalg/linalg_test_support.h"

namespace gesim::linalg {
namespace {

using testing::FromColumns;
using testing::Multiply;
using testing::ToDense;

SparsityPattern Tridiagonal(int n) {
  std::vector<std::set<int>> columns(n);
  for (int j = 0; j < n; ++j) {
    for (int i = std::max(0, j - 1); i <= std::min(n - 1, j + 1); ++i) columns[j].insert(i);
  }
  return FromColumns(n, columns);
}

// Random values with a dominant diagonal (the pattern holds it).
std::vector<double> Dominant(const SparsityPattern& p, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(p.nonzeros());
  for (int j = 0; j < p.cols; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      v[k] = p.row_indices[k] == j ? (u(rng) < 0 ? -1.0 : 1.0) * (p.rows + 1.0) : u(rng);
    }
  }
  return v;
}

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

TEST(MumpsSolver, ReportsTheLibraryVersion) {
  const std::string version = MumpsSolver::LibraryVersion();
  EXPECT_EQ(version.rfind("MUMPS 5.", 0), 0u) << version;
  EXPECT_NE(version.find("(sequential)"), std::string::npos) << version;
}

TEST(MumpsSolver, SolvesAClosedFormSystem) {
  // A = [4 1 0; 1 3 1; 0 1 2], x = (1, 2, 3): b = (6, 10, 8).
  const auto p = Tridiagonal(3);
  const std::vector<double> values{4, 1, 1, 3, 1, 1, 2};
  MumpsSolver mumps;
  mumps.Analyse(p);
  mumps.Factorise(values);
  std::vector<double> b{6, 10, 8};
  mumps.Solve(b);
  EXPECT_NEAR(b[0], 1.0, 1e-14);
  EXPECT_NEAR(b[1], 2.0, 1e-14);
  EXPECT_NEAR(b[2], 3.0, 1e-14);
  // det = 4 (6 - 1) - 1 (2 - 0) = 18 > 0.
  EXPECT_EQ(mumps.DeterminantSign(), 1);
}

TEST(MumpsSolver, RefactorisesChangingValuesOnOneAnalysis) {
  // Tridiagonal [-1, d, -1]: for b = A * ones the solution is all ones, whatever d.
  const int n = 200;
  const auto p = Tridiagonal(n);
  MumpsSolver mumps;
  mumps.Analyse(p);
  for (double d : {4.0, 3.0, -2.5, 10.0, 2.0 + 1e-9}) {
    std::vector<double> values(p.nonzeros());
    for (int j = 0; j < n; ++j) {
      for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
        values[k] = p.row_indices[k] == j ? d : -1.0;
      }
    }
    const std::vector<double> ones(n, 1.0);
    auto b = Multiply(p, values, ones.data());
    mumps.Factorise(values);
    mumps.Solve(b);
    double error = 0.0;
    for (double x : b) error = std::max(error, std::abs(x - 1.0));
    // d = 2 + 1e-9 is nearly singular (condition about 1e9 for n = 200): a looser bound.
    EXPECT_LE(error, d < 2.1 ? 1e-4 : 1e-12) << "d = " << d;
  }
  EXPECT_EQ(mumps.analyses(), 1);
}

TEST(MumpsSolver, PivotsOnAPatternWithoutDiagonal) {
  // Anti-diagonal permutation matrices: no diagonal entry at all, so the analysis must permute
  // columns (ICNTL(6) = 1). det = -1 for n = 3 (one interchange), +1 for n = 4 (two).
  for (int n : {2, 3, 4, 5}) {
    std::vector<std::set<int>> columns(n);
    for (int j = 0; j < n; ++j) columns[j].insert(n - 1 - j);
    const auto p = FromColumns(n, columns);
    std::vector<double> values(n, 1.0);
    MumpsSolver mumps;
    mumps.Analyse(p);
    mumps.Factorise(values);
    std::vector<double> b(n);
    for (int i = 0; i < n; ++i) b[i] = i + 1.0;
    mumps.Solve(b);
    for (int j = 0; j < n; ++j) EXPECT_DOUBLE_EQ(b[j], n - j) << "n = " << n;
    const int interchanges = n / 2;
    EXPECT_EQ(mumps.DeterminantSign(), interchanges % 2 == 0 ? 1 : -1) << "n = " << n;
  }
}

TEST(MumpsSolver, DeterminantSignWithoutOverflow) {
  SparsityPattern p;
  p.rows = p.cols = 3;
  p.column_starts = {0, 1, 2, 3};
  p.row_indices = {0, 1, 2};
  MumpsSolver mumps;
  mumps.Analyse(p);
  mumps.Factorise(std::vector<double>{2.0, -3.0, 1e-3});
  EXPECT_EQ(mumps.DeterminantSign(), -1);
  mumps.Factorise(std::vector<double>{-2.0, -3.0, 1e300});  // det = 6e300: MUMPS keeps 2^e
  EXPECT_EQ(mumps.DeterminantSign(), 1);
  mumps.Factorise(std::vector<double>{1e-300, 1e-300, -1e-300});  // det = -1e-900
  EXPECT_EQ(mumps.DeterminantSign(), -1);
}

TEST(MumpsSolver, SingularMatricesRaiseAndTheSolverRecovers) {
  std::mt19937 rng(3);
  const auto p = RandomPattern(40, 0.15, rng);
  const auto good = Dominant(p, rng);
  MumpsSolver mumps;
  mumps.Analyse(p);
  mumps.Factorise(good);
  // A row of zeros (its pattern entries set to 0): exactly singular.
  auto zero_row = good;
  for (size_t k = 0; k < zero_row.size(); ++k) {
    if (p.row_indices[k] == 17) zero_row[k] = 0.0;
  }
  try {
    mumps.Factorise(zero_row);
    ADD_FAILURE() << "no SingularMatrixError";
  } catch (const SingularMatrixError& e) {
    EXPECT_GE(e.pivot(), 0);
    EXPECT_LT(e.pivot(), 40);
    EXPECT_LT(e.rcond(), 1e-10);
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos);
  }
  std::vector<double> b(40, 1.0);
  EXPECT_THROW(mumps.Solve(b), DimensionError);
  // The same analysis serves the regular values again.
  mumps.Factorise(good);
  const auto x_ref = ToDense(p, good).partialPivLu().solve(Eigen::VectorXd::Ones(40)).eval();
  mumps.Solve(b);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(b[i], x_ref(i), 1e-12);
  EXPECT_EQ(mumps.analyses(), 1);
}

TEST(MumpsSolver, RepeatedSolvesLeaveTheFactorsUnchanged) {
  std::mt19937 rng(4);
  const auto p = RandomPattern(60, 0.1, rng);
  const auto values = Dominant(p, rng);
  const Eigen::MatrixXd a = ToDense(p, values);
  MumpsSolver mumps;
  mumps.Analyse(p);
  mumps.Factorise(values);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> first;
  for (int r = 0; r < 20; ++r) {
    std::vector<double> x(60);
    for (double& v : x) v = u(rng);
    auto b = Multiply(p, values, x.data());
    if (r == 0) first = b;
    mumps.Solve(b);
    for (int i = 0; i < 60; ++i) EXPECT_NEAR(b[i], x[i], 1e-13) << "solve " << r;
  }
  // The first right-hand side again, after 19 other solves: the same answer to the last bit.
  auto again = first;
  auto once = first;
  mumps.Solve(again);
  MumpsSolver fresh;
  fresh.Analyse(p);
  fresh.Factorise(values);
  fresh.Solve(once);
  EXPECT_EQ(again, once);
}

TEST(MumpsSolver, ManyRightHandSidesInOneCallAgreeWithOneByOne) {
  std::mt19937 rng(5);
  const int n = 80, count = 7;
  const auto p = RandomPattern(n, 0.08, rng);
  const auto values = Dominant(p, rng);
  MumpsSolver mumps;
  mumps.Analyse(p);
  mumps.Factorise(values);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> all(static_cast<size_t>(n) * count);
  for (double& v : all) v = u(rng);
  auto together = all;
  mumps.Solve(together, count);
  const Eigen::MatrixXd a = ToDense(p, values);
  for (int r = 0; r < count; ++r) {
    std::vector<double> one(all.begin() + r * n, all.begin() + (r + 1) * n);
    mumps.Solve(one);
    const Eigen::VectorXd ref =
        a.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(all.data() + r * n, n));
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(together[r * n + i], one[i], 1e-14) << "right-hand side " << r;
      EXPECT_NEAR(together[r * n + i], ref(i), 1e-12) << "right-hand side " << r;
    }
  }
}

// Values whose pivots MUMPS must delay (tiny diagonal, dominant neighbours), with no spare
// working space: the first factorisation runs out of room and is retried with more.
TEST(MumpsSolver, RetriesAFactorisationThatRunsOutOfWorkingSpace) {
  std::mt19937 rng(6);
  const int n = 400;
  std::vector<std::set<int>> columns(n);
  std::bernoulli_distribution keep(0.01);
  for (int j = 0; j < n; ++j) {
    columns[j].insert(j);
    columns[(j + 1) % n].insert(j);
    for (int i = 0; i < n; ++i) {
      if (keep(rng)) columns[j].insert(i);
    }
  }
  const auto p = FromColumns(n, columns);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> values(p.nonzeros());
  for (int j = 0; j < n; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      const int i = p.row_indices[k];
      values[k] = i == j ? 1e-12 : (j == (i + 1) % n ? 10.0 + u(rng) : 0.1 * u(rng));
    }
  }
  MumpsSolver mumps;
  mumps.set_workspace_percent(0);
  mumps.Analyse(p);
  mumps.Factorise(values);
  EXPECT_GE(mumps.workspace_retries(), 1);
  EXPECT_GT(mumps.workspace_percent(), 0);
  std::vector<double> x(n);
  for (double& v : x) v = u(rng);
  auto b = Multiply(p, values, x.data());
  mumps.Solve(b);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(b[i], x[i], 1e-10);
}

// Separate instances in separate threads (gesim's explicit parallelism over groups): each
// thread's results equal the same work done alone. Without the solver's process-wide lock MUMPS
// aborts here ("PB allocation in DMUMPS_LOAD_INIT"): its instances share module state.
TEST(MumpsSolver, IndependentInstancesRunInParallelThreads) {
  std::mt19937 rng(7);
  const int n = 150, threads = 4, rounds = 15;
  std::vector<SparsityPattern> patterns;
  std::vector<std::vector<double>> values, rhs;
  for (int t = 0; t < threads; ++t) {
    patterns.push_back(RandomPattern(n, 0.05, rng));
    values.push_back(Dominant(patterns.back(), rng));
    std::vector<double> b(n);
    for (double& v : b) v = std::uniform_real_distribution<double>(-1, 1)(rng);
    rhs.push_back(b);
  }
  auto work = [&](int t) {
    MumpsSolver mumps;
    mumps.Analyse(patterns[t]);
    std::vector<double> x;
    for (int r = 0; r < rounds; ++r) {
      mumps.Factorise(values[t]);
      x = rhs[t];
      mumps.Solve(x);
    }
    return x;
  };
  std::vector<std::vector<double>> alone(threads), together(threads);
  for (int t = 0; t < threads; ++t) alone[t] = work(t);
  std::vector<std::string> failures(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      try {
        together[t] = work(t);
      } catch (const std::exception& e) {
        failures[t] = e.what();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (int t = 0; t < threads; ++t) {
    EXPECT_EQ(failures[t], "") << "thread " << t;
    EXPECT_EQ(together[t], alone[t]) << "thread " << t;
  }
}

TEST(MumpsSolver, FactorStatisticsComeFromMumps) {
  std::mt19937 rng(8);
  const auto p = RandomPattern(100, 0.05, rng);
  MumpsSolver mumps;
  mumps.Analyse(p);
  mumps.Factorise(Dominant(p, rng));
  // L and U hold at least the matrix's entries.
  EXPECT_GE(mumps.factor_entries(), p.nonzeros());
  EXPECT_GE(mumps.factorisation_megabytes(), 0);
}

}  // namespace
}  // namespace gesim::linalg
