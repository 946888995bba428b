#include "gesim/bench/solver_benchmark.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/linalg/linear_solver.h"

#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef GESIM_HAVE_BLIS
#include <blis.h>

#include "gesim/linalg/blis_lu.h"
#endif
namespace gesim::bench {

using linalg::BackendInfo;
using linalg::BackendKind;
using linalg::BackendRegistry;
using linalg::DirectSolve;
using linalg::LinearSolver;
using linalg::SparsityPattern;
#ifdef GESIM_HAVE_BLIS
using linalg::BlisLu;
#endif

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Seconds per call of `call`, looping until `min_time` has passed (at least once).
template <class F>
double TimePerCall(F&& call, double min_time) {
  long calls = 0;
  const auto start = SteadyClock::now();
  double elapsed = 0.0;
  do {
    call();
    ++calls;
    elapsed = Seconds(start, SteadyClock::now());
  } while (elapsed < min_time);
  return elapsed / static_cast<double>(calls);
}

struct Case {
  SparsityPattern pattern;
  std::vector<double> values;
  std::vector<double> rhs;
};

Case MakeCase(int n, int sparsity, unsigned seed) {
  std::mt19937 rng(seed + 7919u * static_cast<unsigned>(n) +
                   104729u * static_cast<unsigned>(sparsity));
  Case c;
  c.pattern = BenchPattern(n, sparsity, rng);
  c.values = DominantDiagonalValues(c.pattern, rng);
  c.rhs.assign(n, 1.0);
  return c;
}

// One repeat of factorise + solve with `solver` (already analysed and factorised once).
double TimeSolver(LinearSolver& solver, const Case& c, std::vector<double>& x, double min_time) {
  return TimePerCall(
      [&] {
        solver.Factorise(c.values);
        std::copy(c.rhs.begin(), c.rhs.end(), x.begin());
        solver.Solve(x);
      },
      min_time);
}

// The full-pattern case of size n (sparsity 0), for the dense tables.
Case DenseCase(int n, unsigned seed) { return MakeCase(n, 0, seed); }

void Timings(const SolverBenchOptions& o, SolverBenchReport& report,
             const std::function<void(const std::string&)>& progress) {
  const BackendRegistry& registry = BackendRegistry::Instance();
  std::vector<const BackendInfo*> backends;
  if (o.backends.empty()) {
    for (const auto& b : registry.backends()) backends.push_back(&b);
  } else {
    for (const auto& name : o.backends) backends.push_back(&registry.Get(name));
  }
  const bool has_one = std::find(o.threads.begin(), o.threads.end(), 1) != o.threads.end();
  // Last time per (backend, sparsity, threads) and its size: predicts the next size (n^3).
  std::map<std::tuple<std::string, int, int>, std::pair<int, double>> last;
  for (int sparsity : o.sparsity) {
    for (int n : o.sizes) {
      const Case c = MakeCase(n, sparsity, o.seed);
      std::vector<double> x(n);
      for (int threads : o.threads) {
        const std::size_t first = report.timings.size();
        for (const BackendInfo* b : backends) {
          SolverTiming t;
          t.size = n;
          t.sparsity = sparsity;
          t.nonzeros = c.pattern.nonzeros();
          t.threads = threads;
          t.threads_used = b->thread_control ? threads : 1;
          t.backend = b->name;
          if (!b->thread_control && threads != 1 && has_one) {
            // Same call as with one thread: reuse that measurement rather than time it again.
            for (std::size_t k = 0; k < first; ++k) {
              const SolverTiming& prev = report.timings[k];
              if (prev.backend == t.backend && prev.size == n && prev.sparsity == sparsity &&
                  prev.threads == 1) {
                t.seconds = prev.seconds;
                t.min = prev.min;
                t.max = prev.max;
                t.repeats = prev.repeats;
                t.skipped = prev.skipped;
              }
            }
            report.timings.push_back(t);
            continue;
          }
          const auto key = std::make_tuple(b->name, sparsity, threads);
          if (const auto it = last.find(key); it != last.end()) {
            const double ratio = static_cast<double>(n) / it->second.first;
            const double predicted = it->second.second * ratio * ratio * ratio;
            if (predicted > o.max_call) {
              t.skipped = "predicted " + std::to_string(predicted).substr(0, 5) + " s per call";
              report.timings.push_back(t);
              continue;
            }
          }
          try {
            auto solver = b->factory();
            solver->SetThreads(threads);
            solver->Analyse(c.pattern);
            const auto start = SteadyClock::now();
            solver->Factorise(c.values);  // first, full factorisation: not timed
            std::copy(c.rhs.begin(), c.rhs.end(), x.begin());
            solver->Solve(x);
            const double first_call = Seconds(start, SteadyClock::now());
            const int repeats = first_call > 0.2 ? std::min(o.repeat, 3) : o.repeat;
            std::vector<double> per_call;
            for (int r = 0; r < repeats; ++r)
              per_call.push_back(TimeSolver(*solver, c, x, o.min_time));
            t.seconds = Median(per_call);
            t.min = *std::min_element(per_call.begin(), per_call.end());
            t.max = *std::max_element(per_call.begin(), per_call.end());
            t.repeats = repeats;
            last[key] = {n, t.seconds};
          } catch (const Error& e) {
            t.skipped = std::string("error: ") + e.what();
          }
          report.timings.push_back(t);
        }
        // Mark the fastest of this case.
        std::size_t best = report.timings.size();
        for (std::size_t k = first; k < report.timings.size(); ++k) {
          const SolverTiming& t = report.timings[k];
          if (!t.skipped.empty() || t.seconds <= 0.0) continue;
          if (best == report.timings.size() || t.seconds < report.timings[best].seconds) best = k;
        }
        if (best < report.timings.size()) {
          report.timings[best].fastest = true;
          if (progress) {
            progress("n " + std::to_string(n) + ", " + std::to_string(sparsity) + " % zeros, " +
                     std::to_string(threads) + " thread(s): fastest " +
                     report.timings[best].backend);
          }
        }
      }
    }
  }
}

// Interleaved repeats of a backend and the direct calls, so that load changes hit both alike.
template <class F, class G>
void Interleave(F&& backend, G&& direct, const SolverBenchOptions& o, OverheadResult& r) {
  std::vector<double> a, b;
  const int repeats = std::max(o.repeat, 5);
  for (int k = 0; k < repeats; ++k) {
    a.push_back(TimePerCall(backend, o.min_time));
    b.push_back(TimePerCall(direct, o.min_time));
  }
  r.backend_seconds = Median(a);
  r.direct_seconds = Median(b);
}

// Each backend with a direct form in its registry entry against that form, on the same matrix:
// the sparse ones at 85 % zeros, then the dense ones on a full matrix.
void Overheads(const SolverBenchOptions& o, SolverBenchReport& report,
               const std::function<void(const std::string&)>& progress) {
  const int n = o.overhead_size;
  std::vector<const BackendInfo*> backends;
  for (const BackendKind kind : {BackendKind::kSparse, BackendKind::kDense}) {
    for (const BackendInfo& b : BackendRegistry::Instance().backends()) {
      if (b.direct && b.kind == kind) backends.push_back(&b);
    }
  }
  for (const BackendInfo* b : backends) {
    const int sparsity = b->kind == BackendKind::kSparse ? 85 : 0;
    const Case c = MakeCase(n, sparsity, o.seed);
    auto solver = b->factory();
    solver->Analyse(c.pattern);
    solver->Factorise(c.values);
    std::unique_ptr<DirectSolve> direct;
    try {
      direct = b->direct(c.pattern, c.values);
    } catch (const NumericalError& e) {
      report.notes.push_back("overhead: " + b->name + ": " + e.what());
    }
    if (direct) {
      OverheadResult r{b->name, direct->calls(), n, sparsity, 0.0, 0.0};
      std::vector<double> x(n);
      Interleave(
          [&] {
            solver->Factorise(c.values);
            std::copy(c.rhs.begin(), c.rhs.end(), x.begin());
            solver->Solve(x);
          },
          [&] {
            std::copy(c.rhs.begin(), c.rhs.end(), x.begin());
            direct->FactoriseAndSolve(x);
          },
          o, r);
      report.overheads.push_back(r);
    }
    if (progress) progress("overhead: " + b->name);
  }
}

// Seconds of one run of `call`: that run alone when it takes over a second (a call that long is
// its own average, and the n = 4000 dgemm takes seconds here), else the median of three.
template <class F>
double TimeLongCall(F&& call, int& repeats) {
  auto once = [&] {
    const auto start = SteadyClock::now();
    call();
    return Seconds(start, SteadyClock::now());
  };
  const double first = once();
  if (first > 1.0) {
    repeats = 1;
    return first;
  }
  std::vector<double> t = {first, once(), once()};
  repeats = 3;
  return Median(t);
}

#ifdef GESIM_HAVE_BLIS
int BlisThreadsUsed(const LinearSolver& solver) {
  const auto* blis = dynamic_cast<const BlisLu*>(&solver);
  return blis != nullptr ? blis->threads_used() : 1;
}
#endif

void Peaks(const SolverBenchOptions& o, SolverBenchReport& report,
           const std::function<void(const std::string&)>& progress) {
#ifdef GESIM_HAVE_BLIS
  const int n = o.peak_size;
  const Case c = DenseCase(n, o.seed);
  const double nd = static_cast<double>(n);
  std::vector<double> a(c.values), b(c.values), cm(c.values.size(), 0.0);
  for (int threads : o.threads) {
    PeakResult p;
    p.size = n;
    p.threads = threads;
    rntm_t rntm;
    bli_rntm_init(&rntm);
    bli_rntm_set_num_threads(threads, &rntm);
    double one = 1.0, zero = 0.0;
    int repeats = 0;
    p.dgemm_seconds = TimeLongCall(
        [&] {
          bli_dgemm_ex(BLIS_NO_TRANSPOSE, BLIS_NO_TRANSPOSE, n, n, n, &one, a.data(), 1, n,
                       b.data(), 1, n, &zero, cm.data(), 1, n, nullptr, &rntm);
        },
        repeats);
    p.repeats = repeats;
    p.dgemm_gflops = 2.0 * nd * nd * nd / p.dgemm_seconds * 1e-9;
    auto lu_seconds = [&](const std::string& name, int lu_threads, int* used) {
      auto solver = BackendRegistry::Instance().Create(name);
      solver->SetThreads(lu_threads);
      solver->Analyse(c.pattern);
      int lu_repeats = 0;
      const double seconds = TimeLongCall([&] { solver->Factorise(c.values); }, lu_repeats);
      p.repeats = std::min(p.repeats, lu_repeats);
      if (used != nullptr) *used = BlisThreadsUsed(*solver);
      return seconds;
    };
    p.blis_lu_seconds = lu_seconds("dense-blis", threads, &p.blis_lu_threads_used);
    p.blis_lu_gflops = 2.0 / 3.0 * nd * nd * nd / p.blis_lu_seconds * 1e-9;
    if (threads == 1 && BackendRegistry::Instance().Find("dense-lapack") != nullptr) {
      p.lapack_lu_seconds = lu_seconds("dense-lapack", 1, nullptr);
      p.lapack_lu_gflops = 2.0 / 3.0 * nd * nd * nd / p.lapack_lu_seconds * 1e-9;
    }
    report.peaks.push_back(p);
    if (progress)
      progress("dgemm rate: n " + std::to_string(n) + ", " + std::to_string(threads) +
               " thread(s)");
  }
#else
  (void)progress;
  report.notes.push_back("dense LU against the dgemm rate: not measured (no BLIS in this build)");
  (void)o;
#endif
}

#ifdef GESIM_HAVE_BLIS
double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One timed run of an E x I cell: E explicit threads, each with its own solver and matrix copy,
// start together after a warm-up call and run `calls` factorise + solve.
NestedResult RunNestedCell(const Case& c, int e, int i, int calls) {
  NestedResult r;
  const int n = c.pattern.rows;
  std::vector<int> used(static_cast<std::size_t>(e), 0);
  SteadyClock::time_point start;
  double cpu_start = 0.0;
#ifdef _OPENMP
#pragma omp parallel num_threads(e)
#endif
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
#else
    const int t = 0;
#endif
    auto solver = BackendRegistry::Instance().Create("dense-blis");
    solver->SetThreads(i);
    solver->Analyse(c.pattern);
    std::vector<double> x(n);
    solver->Factorise(c.values);  // warm-up: BLIS's buffers, the first nested team
#ifdef _OPENMP
#pragma omp barrier
#pragma omp master
#endif
    {
#ifdef _OPENMP
      r.explicit_threads_used = omp_get_num_threads();
#else
      r.explicit_threads_used = 1;
#endif
      cpu_start = ProcessCpuSeconds();
      start = SteadyClock::now();
    }
#ifdef _OPENMP
#pragma omp barrier
#endif
    for (int k = 0; k < calls; ++k) {
      solver->Factorise(c.values);
      std::copy(c.rhs.begin(), c.rhs.end(), x.begin());
      solver->Solve(x);
    }
    used[static_cast<std::size_t>(t)] = BlisThreadsUsed(*solver);
#ifdef _OPENMP
#pragma omp barrier
#pragma omp master
#endif
    {
      r.wall_seconds = Seconds(start, SteadyClock::now());
      r.cpu_seconds = ProcessCpuSeconds() - cpu_start;
    }
  }
  r.implicit_threads_used = *std::min_element(used.begin(), used.begin() + r.explicit_threads_used);
  return r;
}
#endif

}  // namespace

std::vector<ThreadCell> NestedCells(int cores) {
  cores = std::max(cores, 1);
  std::vector<int> counts;
  for (int k = 1; k < cores; k *= 2) counts.push_back(k);
  counts.push_back(cores);
  std::vector<ThreadCell> cells;
  for (int e : counts) {
    for (int i : counts) {
      if (e * i <= cores) cells.push_back({e, i, false});
    }
  }
  cells.push_back({cores, 2, true});
  return cells;
}

namespace {

void Nested(const SolverBenchOptions& o, SolverBenchReport& report,
            const std::function<void(const std::string&)>& progress) {
  const std::vector<int> sizes = o.nested_size > 0    ? std::vector<int>{o.nested_size}
                                 : o.nested_size == 0 ? std::vector<int>{}
                                                      : o.nested_sizes;
  if (sizes.empty()) return;
#ifndef GESIM_HAVE_BLIS
  (void)progress;
  report.notes.push_back("E x I table: not measured (dense-blis is not in this build)");
#else
  const int cores = o.nested_cores > 0 ? o.nested_cores : std::max(1, ThisMachine().logical_cores);
#ifdef _OPENMP
  const std::vector<ThreadCell> cells = NestedCells(cores);
#else
  const std::vector<ThreadCell> cells = {{1, 1, false}, {1, 2, cores < 2}};
  report.notes.push_back("E x I table: built without OpenMP, one explicit thread only");
#endif
  for (int n : sizes) {
    const Case c = DenseCase(n, o.seed);
    // One-thread seconds per call, the best of three short runs: sets the calls per cell.
    double one_call = 0.0;
    {
      auto solver = BackendRegistry::Instance().Create("dense-blis");
      solver->Analyse(c.pattern);
      std::vector<double> x(n);
      solver->Factorise(c.values);
      std::vector<double> t;
      for (int r = 0; r < 3; ++r) t.push_back(TimeSolver(*solver, c, x, 0.05));
      one_call = *std::min_element(t.begin(), t.end());
    }
    // Repeats interleaved (every cell once, then every cell again), so that a change of the
    // machine's load during the table hits every cell alike and the speed-ups stay comparable.
    auto calls_of = [&](const ThreadCell& cell) {
      return std::max(3, static_cast<int>(std::lround(
                             o.nested_work / (std::max(one_call, 1e-6) * cell.explicit_threads))));
    };
    std::vector<std::vector<NestedResult>> cell_runs(cells.size());
    for (int rep = 0; rep < 3; ++rep) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        cell_runs[k].push_back(RunNestedCell(c, cells[k].explicit_threads,
                                             cells[k].implicit_threads, calls_of(cells[k])));
      }
    }
    double base = 0.0;  // calls per second at E = 1, I = 1 (the first cell)
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const ThreadCell& cell = cells[k];
      const int e = cell.explicit_threads, i = cell.implicit_threads;
      const int calls = calls_of(cell);
      std::vector<NestedResult>& runs = cell_runs[k];
      std::sort(runs.begin(), runs.end(), [](const NestedResult& a, const NestedResult& b) {
        return a.wall_seconds < b.wall_seconds;
      });
      NestedResult r = runs[runs.size() / 2];  // the median run, with its own CPU time
      r.size = n;
      r.explicit_threads = e;
      r.implicit_threads = i;
      r.oversubscribed = cell.oversubscribed;
      r.calls = calls;
      r.repeats = static_cast<int>(runs.size());
      if (e == 1 && i == 1) base = r.calls_per_second();
      r.speedup = base > 0.0 ? r.calls_per_second() / base : 0.0;
      report.nested.push_back(r);
      if (progress) {
        progress("E x I: n " + std::to_string(n) + ", " + std::to_string(e) + " x " +
                 std::to_string(i) + (cell.oversubscribed ? " (oversubscribed)" : ""));
      }
    }
  }
#endif
}

}  // namespace

SparsityPattern BenchPattern(int n, int sparsity_percent, std::mt19937& rng) {
  const double total = static_cast<double>(n) * n;
  const double wanted = (1.0 - sparsity_percent / 100.0) * total;  // nonzeros
  const double off = total - n;
  const double p = off > 0.0 ? std::clamp((wanted - n) / off, 0.0, 1.0) : 0.0;
  std::bernoulli_distribution keep(p);
  SparsityPattern pattern;
  pattern.rows = pattern.cols = n;
  pattern.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == j || p >= 1.0 || keep(rng)) pattern.row_indices.push_back(i);
    }
    pattern.column_starts.push_back(static_cast<int>(pattern.row_indices.size()));
  }
  return pattern;
}

std::vector<double> DominantDiagonalValues(const SparsityPattern& pattern, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(pattern.nonzeros());
  std::vector<double> row_sum(pattern.rows, 0.0);
  std::vector<int> diagonal(pattern.rows, -1);
  for (int j = 0; j < pattern.cols; ++j) {
    for (int k = pattern.column_starts[j]; k < pattern.column_starts[j + 1]; ++k) {
      const int i = pattern.row_indices[k];
      if (i == j) {
        diagonal[i] = k;
      } else {
        v[k] = u(rng);
        row_sum[i] += std::abs(v[k]);
      }
    }
  }
  for (int i = 0; i < pattern.rows; ++i) {
    if (diagonal[i] >= 0) v[diagonal[i]] = (u(rng) < 0.0 ? -1.0 : 1.0) * (1.0 + row_sum[i]);
  }
  return v;
}

SolverBenchReport RunSolverBenchmark(const SolverBenchOptions& options,
                                     const std::function<void(const std::string&)>& progress) {
  SolverBenchReport report;
  report.options = options;
  if (options.threads.empty()) throw InputError("solver benchmark: no thread counts given");
  Timings(options, report, progress);
  if (options.overhead_size > 0) Overheads(options, report, progress);
  if (options.peak_size > 0) Peaks(options, report, progress);
  Nested(options, report, progress);
  return report;
}

}  // namespace gesim::bench
