#include "gesim/linalg/direct_solve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gesim/linalg/backend_registry.h"

namespace gesim::linalg {
namespace {

// An n x n pattern: the diagonal, both neighbours and one entry far off it per column (full
// when `dense`), with random values and a dominant diagonal.
struct Matrix {
  SparsityPattern pattern;
  std::vector<double> values;
};

Matrix MakeMatrix(int n, bool dense) {
  std::mt19937 rng(17u + static_cast<unsigned>(n));
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Matrix m;
  m.pattern.rows = m.pattern.cols = n;
  m.pattern.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const bool in = dense || std::abs(i - j) <= 1 || i == (j * 7 + 3) % n;
      if (!in) continue;
      m.pattern.row_indices.push_back(i);
      m.values.push_back(i == j ? 4.0 * n : value(rng));
    }
    m.pattern.column_starts.push_back(static_cast<int>(m.pattern.row_indices.size()));
  }
  return m;
}

std::vector<double> Rhs(int n) {
  std::vector<double> b(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] = 1.0 + 0.25 * i;
  return b;
}

// The libraries called directly solve the same system as their backends: the same solution to
// rounding, call after call (each call factorises again).
TEST(DirectSolve, EachDirectFormSolvesWhatItsBackendSolves) {
  int checked = 0;
  for (const BackendInfo& b : BackendRegistry::Instance().backends()) {
    if (!b.direct) continue;
    SCOPED_TRACE(b.name);
    const int n = 60;
    const Matrix m = MakeMatrix(n, b.kind == BackendKind::kDense);
    auto solver = b.factory();
    solver->Analyse(m.pattern);
    solver->Factorise(m.values);
    std::vector<double> expected = Rhs(n);
    solver->Solve(expected);
    const std::unique_ptr<DirectSolve> direct = b.direct(m.pattern, m.values);
    EXPECT_FALSE(direct->calls().empty());
    for (int call = 0; call < 2; ++call) {
      std::vector<double> x = Rhs(n);
      direct->FactoriseAndSolve(x);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(x[i], expected[i], 1e-12 * (1.0 + std::abs(expected[i]))) << "x" << i;
      }
    }
    ++checked;
  }
  // dense-small has none, so this counts exactly the library backends built.
  int libraries = 0;
  for (const char* name : {"sparse-klu", "sparse-umfpack", "sparse-mumps", "dense-lapack"}) {
    if (const BackendInfo* b = BackendRegistry::Instance().Find(name)) {
      EXPECT_TRUE(static_cast<bool>(b->direct)) << name << " lost its direct form";
      ++libraries;
    }
  }
  EXPECT_EQ(checked, libraries);
}

}  // namespace
}  // namespace gesim::linalg
