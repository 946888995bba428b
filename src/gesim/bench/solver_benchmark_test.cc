#include "gesim/bench/solver_benchmark.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "gesim/linalg/backend_registry.h"

namespace gesim::bench {
namespace {

using linalg::BackendInfo;
using linalg::BackendKind;
using linalg::BackendRegistry;
using linalg::SparsityPattern;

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
        // A backend that cannot run here (a GPU backend without a device) is skipped, with why.
        if (!BackendRegistry::Instance().Get(s.backend).WhyUnavailable().empty()) continue;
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
  // The sparse backends' rows first (85 % zeros), then the dense ones (a full matrix).
  bool dense_seen = false;
  for (const auto& h : r.overheads) {
    EXPECT_GT(h.backend_seconds, 0.0) << h.backend;
    EXPECT_GT(h.direct_seconds, 0.0) << h.backend;
    EXPECT_FALSE(h.direct.empty()) << h.backend;
    const bool dense = BackendRegistry::Instance().Get(h.backend).kind == BackendKind::kDense;
    EXPECT_FALSE(dense_seen && !dense) << h.backend << " after a dense backend";
    dense_seen = dense_seen || dense;
    EXPECT_EQ(h.sparsity, dense ? 0 : 85) << h.backend;
  }
  // Every backend built on a library has one row against that library.
  for (const char* name : {"sparse-klu", "sparse-umfpack", "sparse-mumps", "dense-lapack"}) {
    if (BackendRegistry::Instance().Find(name) == nullptr) continue;
    EXPECT_EQ(std::count_if(r.overheads.begin(), r.overheads.end(),
                            [&](const OverheadResult& h) { return h.backend == name; }),
              1)
        << name;
  }
}

// The E x I rows: powers of two and the core count, E x I within the cores, E = 1, I = 1 first,
// one oversubscribed row last.
TEST(NestedCells, CoverThePowersOfTwoUpToTheCoresAndOneOversubscribedRow) {
  auto pairs = [](int cores) {
    std::vector<std::tuple<int, int, bool>> v;
    for (const ThreadCell& c : NestedCells(cores)) {
      v.emplace_back(c.explicit_threads, c.implicit_threads, c.oversubscribed);
    }
    return v;
  };
  using T = std::tuple<int, int, bool>;
  EXPECT_EQ(pairs(1), (std::vector<T>{{1, 1, false}, {1, 2, true}}));
  EXPECT_EQ(pairs(2), (std::vector<T>{{1, 1, false}, {1, 2, false}, {2, 1, false}, {2, 2, true}}));
  EXPECT_EQ(pairs(6), (std::vector<T>{{1, 1, false},
                                      {1, 2, false},
                                      {1, 4, false},
                                      {1, 6, false},
                                      {2, 1, false},
                                      {2, 2, false},
                                      {4, 1, false},
                                      {6, 1, false},
                                      {6, 2, true}}));
  const std::vector<ThreadCell> sixteen = NestedCells(16);
  ASSERT_EQ(sixteen.size(), 16u);  // 15 pairs of {1, 2, 4, 8, 16} with E x I <= 16, and 16 x 2
  for (size_t k = 0; k + 1 < sixteen.size(); ++k) {
    EXPECT_LE(sixteen[k].explicit_threads * sixteen[k].implicit_threads, 16);
    EXPECT_FALSE(sixteen[k].oversubscribed);
  }
  EXPECT_TRUE(sixteen.back().oversubscribed);
  EXPECT_EQ(sixteen.back().explicit_threads * sixteen.back().implicit_threads, 32);
}

// A tiny E x I table: one row per cell and size, the thread counts it ran with recorded beside
// each timing, speed-up 1 for E = 1, I = 1 and every other speed-up the ratio of the rates.
TEST(SolverBenchmark, NestedTableRecordsThreadsUsedAndSpeedUps) {
  if (BackendRegistry::Instance().Find("dense-blis") == nullptr) {
    GTEST_SKIP() << "dense-blis is not in this build";
  }
  SolverBenchOptions o;
  o.sizes = {};
  o.sparsity = {};
  o.overhead_size = 0;
  o.peak_size = 0;
  o.nested_sizes = {200, 300};  // 4 and 5 blocks of 64
  o.nested_cores = 2;
  o.nested_work = 0.01;
  const SolverBenchReport r = RunSolverBenchmark(o);
  const std::vector<ThreadCell> cells = NestedCells(2);
  ASSERT_EQ(r.nested.size(), 2 * cells.size());
  for (size_t k = 0; k < r.nested.size(); ++k) {
    const NestedResult& e = r.nested[k];
    const ThreadCell& cell = cells[k % cells.size()];
    EXPECT_EQ(e.size, k < cells.size() ? 200 : 300);
    EXPECT_EQ(e.explicit_threads, cell.explicit_threads);
    EXPECT_EQ(e.implicit_threads, cell.implicit_threads);
    EXPECT_EQ(e.oversubscribed, cell.oversubscribed);
    EXPECT_EQ(e.explicit_threads_used, cell.explicit_threads);
    EXPECT_EQ(e.implicit_threads_used, cell.implicit_threads);
    EXPECT_GE(e.calls, 3);
    EXPECT_EQ(e.repeats, 3);
    EXPECT_GT(e.wall_seconds, 0.0);
    EXPECT_GT(e.cpu_seconds, 0.0);
    const NestedResult& base = r.nested[k - k % cells.size()];
    EXPECT_DOUBLE_EQ(e.speedup, e.calls_per_second() / base.calls_per_second());
  }
  EXPECT_DOUBLE_EQ(r.nested[0].speedup, 1.0);
  // the CLI's single size replaces the list; 0 means no table
  o.nested_size = 0;
  EXPECT_TRUE(RunSolverBenchmark(o).nested.empty());
  o.nested_size = 150;
  o.nested_cores = 1;
  const SolverBenchReport one = RunSolverBenchmark(o);
  ASSERT_EQ(one.nested.size(), 2u);
  EXPECT_EQ(one.nested[0].size, 150);
}

// The dgemm-rate table at a small size: three repeats (a call far under a second), rates
// measured for both. How the two rates compare is a benchmark's question, not a test's: on a
// shared machine the ratio at 2 threads ranged past any fixed bound.
TEST(SolverBenchmark, PeakTableComparesLuWithDgemm) {
  if (BackendRegistry::Instance().Find("dense-blis") == nullptr) {
    GTEST_SKIP() << "dense-blis is not in this build";
  }
  SolverBenchOptions o;
  o.sizes = {};
  o.sparsity = {};
  o.threads = {1, 2};
  o.overhead_size = 0;
  o.peak_size = 300;
  o.nested_size = 0;
  const SolverBenchReport r = RunSolverBenchmark(o);
  ASSERT_EQ(r.peaks.size(), 2u);
  for (const PeakResult& p : r.peaks) {
    EXPECT_EQ(p.repeats, 3);
    EXPECT_GT(p.dgemm_gflops, 0.0);
    EXPECT_GT(p.ratio(), 0.0);
    EXPECT_TRUE(std::isfinite(p.ratio()));
    EXPECT_EQ(p.blis_lu_threads_used, p.threads);
  }
}

}  // namespace
}  // namespace gesim::bench
