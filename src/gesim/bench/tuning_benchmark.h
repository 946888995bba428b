// The autotuner-quality benchmark (issue #4, the source paper's Table 5 scaled to this machine):
// train the cost model on one grid of synthetic scenarios (dimT = dimSG, sparsity, numSG), then
// for every scenario of a disjoint validation grid run the normal-mode sweep over the
// configuration space, ask the autotuner for its predicted best (predict only), and read the
// time of that configuration, of the sweep's best and of the baseline rule "spread the groups
// over the cores" the same way: the lowest time over the sweep's repetitions. The summary says
// how far the autotuned choice is from the best, how often it is the best, and how long the
// training took against the sweeps it replaces.
//
// Everything is done by the library's modes (training_mode.h, normal_mode.h, autotuner.h), not
// re-implemented here: this file plans the grids, calls them and does the arithmetic.
#ifndef GESIM_BENCH_TUNING_BENCHMARK_H_
#define GESIM_BENCH_TUNING_BENCHMARK_H_

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "gesim/exec/configuration.h"
#include "gesim/model/model.h"
#include "gesim/tuning/table.h"

namespace gesim::bench {

struct BenchmarkScenario {
  int size = 0;  // dimT = dimSG
  int sparsity = 0;
  int groups = 0;  // numSG
  bool operator==(const BenchmarkScenario&) const = default;
};

struct TuningBenchmarkOptions {
  std::vector<int> train_sizes = {100, 200, 400, 800};
  std::vector<int> train_sparsities = {50, 70, 85};
  std::vector<int> train_groups = {2, 4, 8};
  std::vector<int> validate_sizes = {150, 300, 600};
  std::vector<int> validate_sparsities = {60, 80};
  std::vector<int> validate_groups = {3, 6};
  // Backend choices of the space (--backend syntax); empty: DefaultBenchmarkBackends().
  std::vector<std::string> backends;
  int max_threads = 0;  // E * I limit; 0: the logical cores
  // The defaults run the grid in 10 to 15 minutes on this machine's 2 cores.
  int steps = 10;                // time steps of every validation run
  int repetitions = 3;           // normal-mode runs per configuration (the lowest counts)
  int training_repetitions = 3;  // timed calls per training job, at least
  int training_passes = 2;       // times the training grid is timed (TrainingOptions::passes)
  // Per training job: more calls until it lasts this long. Longer than the training mode's
  // default (0.02 s) so that one moment of a shared machine's load cannot set a job's median.
  double training_min_seconds = 0.3;
  std::string database;                       // "": a fresh temporary file, removed afterwards
  const std::atomic<bool>* cancel = nullptr;  // checked between runs and jobs
  std::function<void(const std::string& line)> progress;  // one line per phase step
};

struct ValidationRow {
  BenchmarkScenario scenario;
  int configurations = 0;  // of the space
  exec::Configuration best;
  double best_seconds = 0.0;
  // How far apart the best configuration's repetitions are, 100 (slowest / fastest - 1): the
  // measurement noise that slowdowns and hits should be read against.
  double best_spread_percent = 0.0;
  exec::Configuration autotuned;
  double autotuned_predicted_seconds = 0.0;
  double autotuned_seconds = 0.0;
  double autotuned_slowdown_percent = 0.0;  // 100 (autotuned / best - 1)
  bool hit = false;                         // autotuned == best
  exec::Configuration baseline;
  double baseline_seconds = 0.0;
  double baseline_slowdown_percent = 0.0;
  bool baseline_in_space = true;  // else measured apart, as the sweep measures
  double sweep_seconds = 0.0;     // wall time of this scenario's normal sweep
  double predict_seconds = 0.0;   // wall time of the autotuner's prediction
};

struct TuningBenchmarkSummary {
  int scenarios = 0;
  double mean_slowdown_percent = 0.0;
  double worst_slowdown_percent = 0.0;
  int hits = 0;
  double hit_rate_percent = 0.0;
  double baseline_mean_slowdown_percent = 0.0;
  double baseline_worst_slowdown_percent = 0.0;
  double mean_best_spread_percent = 0.0;  // the rows' best_spread_percent
  double training_seconds = 0.0;          // the whole training grid
  double sweep_seconds = 0.0;             // every validation scenario's normal sweep
  double ratio_percent = 0.0;             // 100 training / sweeps
  // The steps per run at which the ratio would be the 25 % target (the sweeps grow with the
  // steps, the training does not).
  double break_even_steps = 0.0;
  bool mean_target_met = false;   // mean <= 5 %
  bool worst_target_met = false;  // worst <= 15 %
  bool ratio_target_met = false;  // ratio <= 25 %
};

struct TuningBenchmarkReport {
  std::vector<BenchmarkScenario> training;
  int training_jobs_planned = 0;
  int training_jobs_ran = 0;
  int training_jobs_too_slow = 0;
  int training_samples = 0;
  std::vector<ValidationRow> rows;
  TuningBenchmarkSummary summary;
  std::vector<std::string> backends;
  int max_threads = 1;
  int steps = 0;
  int repetitions = 0;
  bool cancelled = false;
  std::vector<std::string> notes;
};

// Every (size, sparsity, groups) of the lists, size outermost.
std::vector<BenchmarkScenario> ScenarioGrid(const std::vector<int>& sizes,
                                            const std::vector<int>& sparsities,
                                            const std::vector<int>& groups);

// The synthetic model of one scenario: dimT = dimSG = size, `steps` steps, the space's scripts.
model::Model BenchmarkModel(const BenchmarkScenario& scenario, int steps,
                            const std::vector<std::string>& backends, int max_threads);

// The registered CPU backends among dense-small, dense-blis, sparse-klu (the ones worth trying
// at n = 100 ... 800 on this machine; docs/performance.md, "Linear-algebra backends").
std::vector<std::string> DefaultBenchmarkBackends();

// The baseline rule: E = min(cores, numSG), I = cores / E, the backend docs/linalg.md's "How
// to choose" gives dense groups of that size on this machine (dense-small up to n = 60, else
// dense-blis when built, else dense-lapack, else dense-small).
exec::Configuration BaselineConfiguration(const BenchmarkScenario& scenario, int cores);

// The summary of `rows` (no timing: the arithmetic only), with the training and sweep wall
// times and the steps per run.
TuningBenchmarkSummary Summarise(const std::vector<ValidationRow>& rows, double training_seconds,
                                 int steps);

// Throws ArgumentError when a validation size, sparsity or group count is also a training one (the
// autotuner must be judged on points it never saw), a list is empty, or a value is out of range.
void CheckBenchmarkOptions(const TuningBenchmarkOptions& options);

TuningBenchmarkReport RunTuningBenchmark(const TuningBenchmarkOptions& options);

// The per-scenario table and the summary table.
std::vector<tuning::Table> TuningBenchmarkTables(const TuningBenchmarkReport& report);

}  // namespace gesim::bench

#endif  // GESIM_BENCH_TUNING_BENCHMARK_H_
