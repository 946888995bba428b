#include "gesim/linalg/solver_benchmark.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>

#include "gesim/linalg/backend_registry.h"

namespace gesim::linalg {
namespace {

TEST(BenchPattern, HasTheRequestedShareOfZerosAndTheDiagonal) {
  std::mt19937 rng(3);
  const int n = 300;
  for (int sparsity : {0, 10, 50, 85, 99}) {
    const SparsityPattern p = BenchPattern(n, sparsity, rng);
    ASSERT_EQ(p.rows, n);
    for (int j = 0; j < n; ++j) EXPECT_GE(p.Find(j, j), 0) << "diagonal " << j;
    const double zeros = 100.0 * (1.0 - p.nonzeros() / (static_cast<double>(n) * n));
    EXPECT_NEAR(zeros, sparsity, 0.5) << "sparsity " << sparsity;
  }
  // n = 20 at 99 % zeros asks for 4 nonzeros, fewer than the diagonal: the diagonal alone.
  const SparsityPattern diagonal = BenchPattern(20, 99, rng);
  EXPECT_EQ(diagonal.nonzeros(), 20);
}

TEST(BenchPattern, ValuesHaveADominantDiagonal) {
  std::mt19937 rng(4);
  const SparsityPattern p = BenchPattern(50, 30, rng);
  const std::vector<double> v = DominantDiagonalValues(p, rng);
  std::vector<double> off(50, 0.0), diag(50, 0.0);
  for (int j = 0; j < 50; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      const int i = p.row_indices[k];
      (i == j ? diag[i] : off[i]) += std::abs(v[k]);
    }
  }
  for (int i = 0; i < 50; ++i) EXPECT_DOUBLE_EQ(diag[i], 1.0 + off[i]);
}

// A tiny run: one timing per registered backend, exactly one fastest, and it is the smallest.
TEST(SolverBenchmark, MarksTheFastestBackendOfEachCase) {
  SolverBenchOptions o;
  o.sizes = {12, 40};
  o.sparsity = {50};
  o.threads = {1, 2};
  o.repeat = 1;
  o.min_time = 0.001;
  o.overhead_size = 30;
  o.peak_size = 0;
  o.nested_size = 0;
  // Never skip on a predicted time: on a loaded machine a first call can look slow, and this
  // test checks the table's bookkeeping, not speed.
  o.max_call = 60.0;
  const SolverBenchReport r = RunSolverBenchmark(o);
  const std::size_t backends = BackendRegistry::Instance().backends().size();
  ASSERT_EQ(r.timings.size(), 2 * 2 * backends);
  for (int n : o.sizes) {
    for (int t : o.threads) {
      int fastest = 0;
      double best = 1e30, marked = 0.0;
      for (const auto& s : r.timings) {
        if (s.size != n || s.threads != t) continue;
        EXPECT_TRUE(s.skipped.empty()) << s.backend << ": " << s.skipped;
        EXPECT_GT(s.seconds, 0.0) << s.backend;
        EXPECT_LE(s.min, s.seconds);
        EXPECT_GE(s.max, s.seconds);
        best = std::min(best, s.seconds);
        if (s.fastest) {
          ++fastest;
          marked = s.seconds;
        }
        const BackendInfo& info = BackendRegistry::Instance().Get(s.backend);
        EXPECT_EQ(s.threads_used, info.thread_control ? t : 1) << s.backend;
      }
      EXPECT_EQ(fastest, 1) << "n " << n << ", threads " << t;
      EXPECT_EQ(marked, best);
    }
  }
  for (const auto& h : r.overheads) {
    EXPECT_GT(h.backend_seconds, 0.0) << h.backend;
    EXPECT_GT(h.direct_seconds, 0.0) << h.backend;
  }
}

}  // namespace
}  // namespace gesim::linalg
