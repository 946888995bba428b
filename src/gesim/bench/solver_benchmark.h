// The solver benchmark behind `gesim bench solvers`: the best-library map of this machine (the
// analog of the source paper's Table 2), the overhead of each backend against its library
// called directly, dense LU against the machine's dgemm rate, and E explicit x I implicit
// threads. It measures and returns numbers; formatting is the caller's.
#ifndef GESIM_BENCH_SOLVER_BENCHMARK_H_
#define GESIM_BENCH_SOLVER_BENCHMARK_H_

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "gesim/linalg/sparsity_pattern.h"

namespace gesim::bench {

struct SolverBenchOptions {
  std::vector<int> sizes = {12, 36, 60, 400, 1000};
  std::vector<int> sparsity = {10, 30, 50, 85};  // percentage of zeros in the whole matrix
  std::vector<int> threads = {1, 2};             // implicit threads per call
  std::vector<std::string> backends;             // empty: every registered backend
  int repeat = 5;                                // median of this many repeats
  double min_time = 0.02;   // seconds of back-to-back calls in one repeat (short calls loop)
  double max_call = 1.0;    // skip a backend whose call is predicted to take longer (seconds)
  int overhead_size = 400;  // 0: no overhead table
  int peak_size = 4000;     // 0: no dgemm-rate table (calls over 1 s are timed once)
  // The E x I table (dense-blis): for each size, every E and I in {1, 2, 4, ..., cores} with
  // E x I <= cores, plus one oversubscribed row E = cores, I = 2. Empty: no table.
  std::vector<int> nested_sizes = {400, 600, 1000};
  int nested_size = -1;      // > 0: the table at this one size instead; 0: no table (the CLI's
                             // --nested-size); -1: nested_sizes
  int nested_cores = 0;      // cores the table is laid out for; 0: this machine's
  double nested_work = 1.0;  // seconds of one-thread work per row and repeat (calls per thread
                             // = this / (E x one call), at least 3)
  unsigned seed = 1;
};

// One backend on one case: factorise + solve (one right-hand side), seconds per call.
struct SolverTiming {
  int size = 0;
  int sparsity = 0;
  int nonzeros = 0;
  int threads = 1;       // requested
  int threads_used = 1;  // what the call ran with (1 for a backend without thread control)
  std::string backend;
  double seconds = 0.0;  // median over the repeats
  double min = 0.0;
  double max = 0.0;
  int repeats = 0;
  bool fastest = false;  // the fastest timed backend of this (size, sparsity, threads)
  std::string skipped;   // why it was not timed (then seconds is 0)
};

// A backend against the same library called directly on the same matrix (interleaved repeats).
struct OverheadResult {
  std::string backend;
  std::string direct;  // what was called: "klu_refactor + klu_solve"
  int size = 0;
  int sparsity = 0;
  double backend_seconds = 0.0;
  double direct_seconds = 0.0;
  double overhead() const {
    return direct_seconds > 0.0 ? backend_seconds / direct_seconds - 1 : 0;
  }
};

// Dense LU (factorisation only, 2n^3/3 flops) against BLIS's dgemm (2n^3 flops) at one size.
struct PeakResult {
  int size = 0;
  int threads = 1;
  int blis_lu_threads_used = 0;   // dense-blis's team (BlisLu::threads_used)
  int repeats = 0;                // median of this many (1 when a call takes over a second)
  double dgemm_gflops = 0.0;      // bli_dgemm_ex, n x n x n
  double blis_lu_gflops = 0.0;    // dense-blis Factorise
  double lapack_lu_gflops = 0.0;  // dense-lapack Factorise (its BLAS threads: process setting)
  double dgemm_seconds = 0.0;
  double blis_lu_seconds = 0.0;
  double lapack_lu_seconds = 0.0;
  double ratio() const { return dgemm_gflops > 0.0 ? blis_lu_gflops / dgemm_gflops : 0.0; }
};

// E explicit OpenMP threads, each running `calls` factorise + solve of its own dense matrix
// with dense-blis set to I implicit threads; the thread counts actually used beside the timing.
struct NestedResult {
  int size = 0;
  int explicit_threads = 1;       // requested
  int implicit_threads = 1;       // requested
  int explicit_threads_used = 0;  // the explicit team OpenMP gave
  int implicit_threads_used = 0;  // the smallest team of any explicit thread's last call
  bool oversubscribed = false;    // E x I > the cores the table is laid out for
  int calls = 0;                  // per explicit thread
  int repeats = 0;
  double wall_seconds = 0.0;  // for all calls of all threads, median over the repeats
  double cpu_seconds = 0.0;   // CPU time of the whole process in that repeat (all threads)
  double speedup = 0.0;       // calls per second against E = 1, I = 1 at this size
  double calls_per_second() const {
    return wall_seconds > 0.0 ? explicit_threads * calls / wall_seconds : 0.0;
  }
  // Cores kept busy on average: near E x I when every implicit thread works (and the machine
  // has the cores), near E when only the callers do.
  double busy_cores() const { return wall_seconds > 0.0 ? cpu_seconds / wall_seconds : 0.0; }
};

struct SolverBenchReport {
  SolverBenchOptions options;
  std::vector<SolverTiming> timings;
  std::vector<OverheadResult> overheads;
  std::vector<PeakResult> peaks;
  std::vector<NestedResult> nested;
  std::vector<std::string> notes;  // what was not measured and why
};

// The paper's random pattern: diagonal always present, the off-diagonal entries present at
// random so that `sparsity_percent` of all n^2 entries are zero (fewer when the diagonal alone
// exceeds the budget).
linalg::SparsityPattern BenchPattern(int n, int sparsity_percent, std::mt19937& rng);
// Values on `pattern` with a dominant diagonal: |a_ii| = 1 + sum of the row's other |a_ij|.
std::vector<double> DominantDiagonalValues(const linalg::SparsityPattern& pattern,
                                           std::mt19937& rng);

// One row of the E x I table.
struct ThreadCell {
  int explicit_threads = 1;
  int implicit_threads = 1;
  bool oversubscribed = false;
};
// The rows for a machine of `cores` cores: E and I in {1, 2, 4, ...} below `cores` and `cores`
// itself, every pair with E x I <= cores (E = 1, I = 1 first), then E = cores, I = 2.
std::vector<ThreadCell> NestedCells(int cores);

// Runs every table the options ask for; `progress` (may be empty) hears one line per case.
SolverBenchReport RunSolverBenchmark(const SolverBenchOptions& options,
                                     const std::function<void(const std::string&)>& progress = {});

}  // namespace gesim::bench

#endif  // GESIM_BENCH_SOLVER_BENCHMARK_H_
