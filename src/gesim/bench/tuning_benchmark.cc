#include "gesim/bench/tuning_benchmark.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>

#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/exec/executor.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/store/database.h"
#include "gesim/synthetic/synthetic_system.h"
#include "gesim/tuning/autotuner.h"
#include "gesim/tuning/configuration_space.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/normal_mode.h"
#include "gesim/tuning/runnable_model.h"
#include "gesim/tuning/training_mode.h"

namespace gesim::bench {

// The tuning module's modes and tables, which this benchmark drives.
using tuning::Autotune;
using tuning::AutotuneOptions;
using tuning::AutotuneOutcome;
using tuning::BackendNames;
using tuning::ConfigurationSpace;
using tuning::EnumerateConfigurations;
using tuning::FormatPercent;
using tuning::FormatSeconds;
using tuning::MachineSpaceContext;
using tuning::RunnableModel;
using tuning::RunNormalSweep;
using tuning::RunTraining;
using tuning::SpaceContext;
using tuning::SweepOptions;
using tuning::SweepOutcome;
using tuning::SweepProgress;
using tuning::Table;
using tuning::ThisMachineFingerprint;
using tuning::TrainingJob;
using tuning::TrainingOptions;
using tuning::TrainingOutcome;

namespace {

constexpr double kMeanTargetPercent = 5.0;
constexpr double kWorstTargetPercent = 15.0;
constexpr double kRatioTargetPercent = 25.0;

std::string ScenarioName(const BenchmarkScenario& s) {
  return "bench-n" + std::to_string(s.size) + "-s" + std::to_string(s.sparsity) + "-g" +
         std::to_string(s.groups);
}

std::string ScenarioLabel(const BenchmarkScenario& s) {
  return "n=" + std::to_string(s.size) + " sparsity=" + std::to_string(s.sparsity) +
         " numSG=" + std::to_string(s.groups);
}

bool Registered(const std::string& name) {
  return linalg::BackendRegistry::Instance().Find(name) != nullptr;
}

// The lowest ok time of `configuration` among the sweep's runs.
std::optional<double> LowestTime(const std::vector<store::RunRecord>& runs,
                                 const exec::Configuration& configuration) {
  const std::string key = configuration.Key();
  std::optional<double> lowest;
  for (const auto& r : runs) {
    if (!r.ok || r.key.configuration != key) continue;
    if (!lowest || r.wall_seconds < *lowest) lowest = r.wall_seconds;
  }
  return lowest;
}

// A configuration outside the space, measured as the sweep measures: `repetitions` runs of
// `steps` steps, the lowest counts. NaN when every run fails.
double MeasureApart(const RunnableModel& model, const exec::Configuration& configuration, int steps,
                    int repetitions, const std::atomic<bool>* cancel) {
  double lowest = std::numeric_limits<double>::quiet_NaN();
  for (int r = 0; r < repetitions; ++r) {
    const auto workload = model.MakeWorkload();
    exec::ExecutionOptions run;
    run.configuration = configuration;
    run.steps = steps;
    run.cancel = cancel;
    const exec::ExecutionResult result = exec::Execute(*workload, run);
    if (!result.ok || result.cancelled) continue;
    if (std::isnan(lowest) || result.wall_seconds < lowest) lowest = result.wall_seconds;
  }
  return lowest;
}

// 100 (slowest / fastest - 1) over the ok runs of `configuration`; 0 with fewer than two.
double SpreadPercent(const std::vector<store::RunRecord>& runs,
                     const exec::Configuration& configuration) {
  const std::string key = configuration.Key();
  double lo = 0.0, hi = 0.0;
  int count = 0;
  for (const auto& r : runs) {
    if (!r.ok || r.key.configuration != key) continue;
    lo = count == 0 ? r.wall_seconds : std::min(lo, r.wall_seconds);
    hi = count == 0 ? r.wall_seconds : std::max(hi, r.wall_seconds);
    ++count;
  }
  return count >= 2 && lo > 0.0 ? 100.0 * (hi / lo - 1.0) : 0.0;
}

double SlowdownPercent(double seconds, double best) { return 100.0 * (seconds / best - 1.0); }

// A temporary database removed (with its WAL files) when the benchmark ends.
class TemporaryFile {
 public:
  TemporaryFile() {
    const auto stamp = SteadyClock::now().time_since_epoch().count();
    path_ =
        (std::filesystem::temp_directory_path() /
         ("gesim-bench-tuning-" + std::to_string(::getpid()) + "-" + std::to_string(stamp) + ".db"))
            .string();
  }
  ~TemporaryFile() {
    std::error_code ignored;
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::filesystem::remove(path_ + suffix, ignored);
    }
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The options' errors name the quantity; the CLI words them as its flags by this reason
// (apps/gesim/cli_messages.cc).
const char* const kWhat = "tuning benchmark: ";
const char* const kReason = "tuning-benchmark";

void CheckList(const std::vector<int>& values, const std::string& what, int min, int max) {
  if (values.empty()) {
    throw ArgumentError(std::string(kWhat) + what + " must list at least one value", kReason);
  }
  for (int v : values) {
    if (v < min || v > max) {
      throw ArgumentError(std::string(kWhat) + what + " must be " + std::to_string(min) + " to " +
                              std::to_string(max) + ", not " + std::to_string(v),
                          kReason);
    }
  }
}

void CheckDisjoint(const std::vector<int>& train, const std::vector<int>& validate,
                   const std::string& what) {
  for (int v : validate) {
    if (std::find(train.begin(), train.end(), v) != train.end()) {
      throw ArgumentError(std::string(kWhat) + "the validation " + what + " " + std::to_string(v) +
                              " is also a training " + what +
                              "; the autotuner must be judged on points it was never trained on "
                              "(choose disjoint lists)",
                          kReason);
    }
  }
}

}  // namespace

std::vector<BenchmarkScenario> ScenarioGrid(const std::vector<int>& sizes,
                                            const std::vector<int>& sparsities,
                                            const std::vector<int>& groups) {
  std::vector<BenchmarkScenario> grid;
  for (int n : sizes) {
    for (int s : sparsities) {
      for (int g : groups) grid.push_back({n, s, g});
    }
  }
  return grid;
}

model::Model BenchmarkModel(const BenchmarkScenario& scenario, int steps,
                            const std::vector<std::string>& backends, int max_threads) {
  synthetic::ScenarioParameters p;
  p.scenario.num_sg = scenario.groups;
  p.scenario.dim_t = scenario.size;
  p.scenario.dim_sg = scenario.size;
  p.scenario.sparsity = scenario.sparsity;
  p.t_incr = 0.001;
  p.t_end = 0.001 * steps;
  p.name = ScenarioName(scenario);
  model::Model m = synthetic::MakeScenarioModel(p);
  m.scripts.max_threads = max_threads;
  m.scripts.threads.clear();  // every E x I pair within max_threads
  m.scripts.gpus = {0};
  m.scripts.backends = backends;
  return m;
}

std::vector<std::string> DefaultBenchmarkBackends() {
  std::vector<std::string> backends;
  for (const char* name : {"dense-small", "dense-blis", "sparse-klu"}) {
    if (Registered(name)) backends.push_back(name);
  }
  return backends;
}

exec::Configuration BaselineConfiguration(const BenchmarkScenario& scenario, int cores) {
  exec::Configuration c;
  c.explicit_threads = std::max(1, std::min(cores, scenario.groups));
  c.implicit_threads = std::max(1, cores / c.explicit_threads);
  c.backend = "dense-small";
  if (scenario.size > 60) {
    if (Registered("dense-blis")) {
      c.backend = "dense-blis";
    } else if (Registered("dense-lapack")) {
      c.backend = "dense-lapack";
    }
  }
  // A backend without thread control runs the same calls at any I (configuration_space.h):
  // the space holds it at I = 1 only, and so does the rule.
  const linalg::BackendInfo* info = linalg::BackendRegistry::Instance().Find(c.backend);
  if (info != nullptr && !info->thread_control) c.implicit_threads = 1;
  return c;
}

TuningBenchmarkSummary Summarise(const std::vector<ValidationRow>& rows, double training_seconds,
                                 int steps) {
  TuningBenchmarkSummary s;
  s.scenarios = static_cast<int>(rows.size());
  s.training_seconds = training_seconds;
  double sum = 0.0, baseline_sum = 0.0, spread_sum = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ValidationRow& r = rows[i];
    sum += r.autotuned_slowdown_percent;
    baseline_sum += r.baseline_slowdown_percent;
    spread_sum += r.best_spread_percent;
    if (i == 0 || r.autotuned_slowdown_percent > s.worst_slowdown_percent) {
      s.worst_slowdown_percent = r.autotuned_slowdown_percent;
    }
    if (i == 0 || r.baseline_slowdown_percent > s.baseline_worst_slowdown_percent) {
      s.baseline_worst_slowdown_percent = r.baseline_slowdown_percent;
    }
    if (r.hit) ++s.hits;
    s.sweep_seconds += r.sweep_seconds;
  }
  if (!rows.empty()) {
    const double n = static_cast<double>(rows.size());
    s.mean_slowdown_percent = sum / n;
    s.baseline_mean_slowdown_percent = baseline_sum / n;
    s.mean_best_spread_percent = spread_sum / n;
    s.hit_rate_percent = 100.0 * s.hits / n;
  }
  if (s.sweep_seconds > 0.0) {
    s.ratio_percent = 100.0 * training_seconds / s.sweep_seconds;
    s.break_even_steps = steps * s.ratio_percent / kRatioTargetPercent;
  }
  s.mean_target_met = !rows.empty() && s.mean_slowdown_percent <= kMeanTargetPercent;
  s.worst_target_met = !rows.empty() && s.worst_slowdown_percent <= kWorstTargetPercent;
  s.ratio_target_met = s.sweep_seconds > 0.0 && s.ratio_percent <= kRatioTargetPercent;
  return s;
}

void CheckBenchmarkOptions(const TuningBenchmarkOptions& o) {
  CheckList(o.train_sizes, "the training sizes", 1, 20000);
  CheckList(o.validate_sizes, "the validation sizes", 1, 20000);
  CheckList(o.train_sparsities, "the training sparsities", 0, 99);
  CheckList(o.validate_sparsities, "the validation sparsities", 0, 99);
  CheckList(o.train_groups, "the training group counts", 1, 1000);
  CheckList(o.validate_groups, "the validation group counts", 1, 1000);
  CheckDisjoint(o.train_sizes, o.validate_sizes, "size");
  CheckDisjoint(o.train_sparsities, o.validate_sparsities, "sparsity");
  CheckDisjoint(o.train_groups, o.validate_groups, "group count");
  if (o.steps < 1)
    throw ArgumentError(std::string(kWhat) + "the step count must be at least 1", kReason);
  if (o.repetitions < 1)
    throw ArgumentError(std::string(kWhat) + "the repetition count must be at least 1", kReason);
  if (o.training_repetitions < 1) {
    throw ArgumentError(std::string(kWhat) + "the training repetition count must be at least 1",
                        kReason);
  }
  if (o.training_passes < 1) {
    throw ArgumentError(std::string(kWhat) + "the training pass count must be at least 1", kReason);
  }
  for (const auto& b : o.backends) {
    for (const auto& name : BackendNames(b)) linalg::BackendRegistry::Instance().Get(name);
  }
}

TuningBenchmarkReport RunTuningBenchmark(const TuningBenchmarkOptions& options) {
  CheckBenchmarkOptions(options);
  TuningBenchmarkReport report;
  report.backends = options.backends.empty() ? DefaultBenchmarkBackends() : options.backends;
  report.steps = options.steps;
  report.repetitions = options.repetitions;
  const int cores = std::max(1, ThisMachine().logical_cores);
  report.max_threads = options.max_threads > 0 ? options.max_threads : cores;
  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  const auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };

  std::optional<TemporaryFile> temporary;
  if (options.database.empty()) temporary.emplace();
  const std::string db_path = options.database.empty() ? temporary->path() : options.database;
  store::Database db = store::Database::Open(db_path, ThisMachineFingerprint());
  const SpaceContext context = MachineSpaceContext();

  // Training: every scenario of the grid; jobs shared between scenarios are timed once.
  report.training =
      ScenarioGrid(options.train_sizes, options.train_sparsities, options.train_groups);
  const auto training_start = SteadyClock::now();
  // Pass p times the grid's pass-p jobs only (the earlier passes are stored), so the passes of
  // one job lie a whole grid apart in time.
  const int passes = std::max(1, options.training_passes);
  for (int pass = 1; pass <= passes; ++pass) {
    int index = 0;
    for (const auto& scenario : report.training) {
      ++index;
      if (cancelled()) {
        report.cancelled = true;
        return report;
      }
      const model::Model m =
          BenchmarkModel(scenario, options.steps, report.backends, report.max_threads);
      const RunnableModel model = RunnableModel::Compile(m, ScenarioName(scenario) + ".yaml");
      const ConfigurationSpace space = EnumerateConfigurations(m.scripts, context);
      TrainingOptions t;
      t.repetitions = options.training_repetitions;
      t.min_seconds = options.training_min_seconds;
      t.passes = pass;
      t.cancel = options.cancel;
      const std::string prefix =
          "training pass " + std::to_string(pass) + " " + std::to_string(index) + "/" +
          std::to_string(report.training.size()) + " " + ScenarioLabel(scenario);
      t.progress = [&](int done, int planned, const TrainingJob& job, bool skipped) {
        if (!skipped) {
          say(prefix + ": job " + std::to_string(done) + "/" + std::to_string(planned) + " " +
              job.key);
        }
      };
      const TrainingOutcome outcome = RunTraining(model, space, db, t);
      report.training_jobs_planned += outcome.planned;
      report.training_jobs_ran += outcome.ran;
      report.training_jobs_too_slow += outcome.too_slow;
      report.training_samples += outcome.samples;
      // A job's note names its kernel; scenarios sharing the job would repeat it.
      for (const auto& note : outcome.notes) {
        if (std::find(report.notes.begin(), report.notes.end(), note) == report.notes.end()) {
          report.notes.push_back(note);
        }
      }
      if (outcome.cancelled) {
        report.cancelled = true;
        return report;
      }
      say(prefix + ": " + std::to_string(outcome.ran) + " jobs timed, " +
          std::to_string(outcome.skipped) + " shared or stored already");
    }
  }
  const double training_seconds = SecondsSince(training_start);
  // A --db used before may hold samples the grid did not time: say so when they touch the
  // validation points (the autotuner would then have been trained on them).
  {
    std::set<int> seen;
    for (const auto& sample : db.TrainingSamples(false)) {
      const bool size =
          std::count(options.validate_sizes.begin(), options.validate_sizes.end(), sample.size) > 0;
      if (size && seen.insert(sample.size).second) {
        report.notes.push_back(db_path + " holds training samples at the validation size " +
                               std::to_string(sample.size) +
                               " from an earlier use: the autotuner was trained on it; use a "
                               "fresh database");
      }
    }
  }
  say("training: " + std::to_string(report.training_jobs_ran) + " jobs, " +
      FormatSeconds(training_seconds) + " s");

  // Validation: the sweep's best, the autotuner's choice, the baseline rule.
  const std::vector<BenchmarkScenario> validation =
      ScenarioGrid(options.validate_sizes, options.validate_sparsities, options.validate_groups);
  int index = 0;
  for (const auto& scenario : validation) {
    ++index;
    const std::string prefix = "validation " + std::to_string(index) + "/" +
                               std::to_string(validation.size()) + " " + ScenarioLabel(scenario);
    const model::Model m =
        BenchmarkModel(scenario, options.steps, report.backends, report.max_threads);
    const RunnableModel model = RunnableModel::Compile(m, ScenarioName(scenario) + ".yaml");
    const ConfigurationSpace space = EnumerateConfigurations(m.scripts, context);

    SweepOptions sweep;
    sweep.repetitions = options.repetitions;
    sweep.steps = options.steps;
    sweep.cancel = options.cancel;
    sweep.progress = [&](const SweepProgress& p) {
      if (p.run == nullptr) return;
      say(prefix + ": normal " + std::to_string(p.done) + "/" + std::to_string(p.planned) + " " +
          p.configuration->Label() + ": " +
          (p.run->ok ? FormatSeconds(p.run->wall_seconds) + " s" : "failed: " + p.run->failure));
    };
    const SweepOutcome outcome = RunNormalSweep(model, space, db, sweep);
    if (outcome.skipped > 0) {
      report.notes.push_back(ScenarioLabel(scenario) + ": " + std::to_string(outcome.skipped) +
                             " runs were in " + db_path +
                             " already (not timed now: the sweeps' wall time is too low)");
    }
    if (outcome.cancelled) {
      report.cancelled = true;
      break;
    }
    if (!outcome.best) {
      report.notes.push_back(ScenarioLabel(scenario) + ": every run of the sweep failed; left out");
      continue;
    }
    ValidationRow row;
    row.scenario = scenario;
    row.configurations = static_cast<int>(space.configurations.size());
    row.sweep_seconds = outcome.seconds;
    row.best = exec::Configuration::FromKey(outcome.best->key.configuration);
    row.best_seconds = outcome.best->wall_seconds;
    row.best_spread_percent = SpreadPercent(outcome.runs, row.best);

    AutotuneOptions a;
    a.run = false;  // measured from the sweep's runs, the same way as the best
    a.steps = options.steps;
    const auto predict_start = SteadyClock::now();
    const AutotuneOutcome tuned = Autotune(model, space, db, ThisMachineFingerprint(), a);
    row.predict_seconds = SecondsSince(predict_start);
    row.autotuned = tuned.chosen.configuration;
    row.autotuned_predicted_seconds = tuned.chosen.seconds;
    const std::optional<double> tuned_time = LowestTime(outcome.runs, row.autotuned);
    row.autotuned_seconds = tuned_time ? *tuned_time
                                       : MeasureApart(model, row.autotuned, options.steps,
                                                      options.repetitions, options.cancel);
    row.hit = row.autotuned == row.best;

    row.baseline = BaselineConfiguration(scenario, report.max_threads);
    const std::optional<double> baseline_time = LowestTime(outcome.runs, row.baseline);
    row.baseline_in_space = baseline_time.has_value();
    row.baseline_seconds = baseline_time ? *baseline_time
                                         : MeasureApart(model, row.baseline, options.steps,
                                                        options.repetitions, options.cancel);
    row.autotuned_slowdown_percent = SlowdownPercent(row.autotuned_seconds, row.best_seconds);
    row.baseline_slowdown_percent = SlowdownPercent(row.baseline_seconds, row.best_seconds);
    say(prefix + ": best " + row.best.Label() + " " + FormatSeconds(row.best_seconds) +
        " s; autotuned " + row.autotuned.Label() + " " + FormatSeconds(row.autotuned_seconds) +
        " s (" + FormatPercent(row.autotuned_slowdown_percent) + " %); baseline " +
        row.baseline.Label() + " (" + FormatPercent(row.baseline_slowdown_percent) + " %)");
    report.rows.push_back(row);
  }
  report.summary = Summarise(report.rows, training_seconds, options.steps);
  return report;
}

std::vector<Table> TuningBenchmarkTables(const TuningBenchmarkReport& report) {
  Table rows;
  rows.name = "validation";
  rows.title = "Autotuned configuration against the normal mode's best, per validation scenario (" +
               std::to_string(report.steps) + " steps, lowest of " +
               std::to_string(report.repetitions) + " runs)";
  rows.columns = {"n",
                  "sparsity",
                  "numSG",
                  "configurations",
                  "best",
                  "best_s",
                  "best_spread_%",
                  "autotuned",
                  "predicted_s",
                  "prediction_error_%",
                  "autotuned_s",
                  "slowdown_%",
                  "hit",
                  "baseline",
                  "baseline_s",
                  "baseline_slowdown_%"};
  for (const auto& r : report.rows) {
    rows.rows.push_back(
        {std::to_string(r.scenario.size), std::to_string(r.scenario.sparsity),
         std::to_string(r.scenario.groups), std::to_string(r.configurations), r.best.Label(),
         FormatSeconds(r.best_seconds), FormatPercent(r.best_spread_percent), r.autotuned.Label(),
         FormatSeconds(r.autotuned_predicted_seconds),
         FormatPercent(SlowdownPercent(r.autotuned_predicted_seconds, r.autotuned_seconds)),
         FormatSeconds(r.autotuned_seconds), FormatPercent(r.autotuned_slowdown_percent),
         r.hit ? "yes" : "no", r.baseline.Label() + (r.baseline_in_space ? "" : " *"),
         FormatSeconds(r.baseline_seconds), FormatPercent(r.baseline_slowdown_percent)});
  }
  rows.notes.push_back("backends tried: " + [&] {
    std::string b;
    for (const auto& name : report.backends) b += (b.empty() ? "" : ", ") + name;
    return b;
  }() + "; E x I <= " + std::to_string(report.max_threads));
  bool apart = false;
  for (const auto& r : report.rows) apart = apart || !r.baseline_in_space;
  if (apart) rows.notes.push_back("* baseline outside the space, measured apart the same way");
  for (const auto& note : report.notes) rows.notes.push_back(note);

  const TuningBenchmarkSummary& s = report.summary;
  Table summary;
  summary.name = "summary";
  summary.title = "Summary (" + std::to_string(s.scenarios) + " validation scenarios, " +
                  std::to_string(report.training.size()) + " training scenarios)";
  summary.columns = {"metric", "value", "target", "met"};
  const auto met = [](bool b) { return std::string(b ? "yes" : "no"); };
  summary.rows = {
      {"mean slowdown of the autotuned configuration, %", FormatPercent(s.mean_slowdown_percent),
       "<= 5", met(s.mean_target_met)},
      {"worst slowdown of the autotuned configuration, %", FormatPercent(s.worst_slowdown_percent),
       "<= 15", met(s.worst_target_met)},
      {"hit rate (autotuned = best), %",
       FormatPercent(s.hit_rate_percent) + " (" + std::to_string(s.hits) + "/" +
           std::to_string(s.scenarios) + ")",
       "", ""},
      {"baseline 'spread groups over the cores' mean slowdown, %",
       FormatPercent(s.baseline_mean_slowdown_percent), "", ""},
      {"baseline worst slowdown, %", FormatPercent(s.baseline_worst_slowdown_percent), "", ""},
      {"mean spread of the best configuration's repetitions, % (noise)",
       FormatPercent(s.mean_best_spread_percent), "", ""},
      {"training wall time, s", FormatSeconds(s.training_seconds), "", ""},
      {"normal-mode sweeps wall time, s", FormatSeconds(s.sweep_seconds), "", ""},
      {"training / sweeps, %", FormatPercent(s.ratio_percent), "<= 25", met(s.ratio_target_met)},
      {"steps per run at which training / sweeps = 25 %", FormatSeconds(s.break_even_steps), "",
       ""},
  };
  summary.notes.push_back("training: " + std::to_string(report.training_jobs_ran) +
                          " jobs timed (" + std::to_string(report.training_samples) +
                          " samples), " + std::to_string(report.training_jobs_too_slow) +
                          " left out as too slow");
  return {rows, summary};
}

}  // namespace gesim::bench
