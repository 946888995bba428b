// A run of a model, as both applications start one (docs/tuning.md): plan it from the model, its
// file and the caller's choices (the mode; the database and the results folder resolved beside
// the model file), prepare it on the compiled model (the configurations to run, refused before
// anything is allocated when they cannot fit this machine's memory or name groups the model
// lacks), then execute it with an observer that receives the progress and may cancel. `gesim
// run` and gesim-studio's Execute both go through here; each prints or shows the outcome in its
// own words.
#ifndef GESIM_RUN_RUN_H_
#define GESIM_RUN_RUN_H_

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gesim/exec/configuration.h"
#include "gesim/model/model.h"
#include "gesim/run/mode.h"
#include "gesim/run/run_memory.h"
#include "gesim/run/simple_run.h"
#include "gesim/tuning/autotuner.h"
#include "gesim/tuning/configuration_space.h"
#include "gesim/tuning/normal_mode.h"
#include "gesim/tuning/runnable_model.h"
#include "gesim/tuning/training_mode.h"

namespace gesim::run {

// What the caller chooses over the model's config section; unset or empty: the config's.
struct RunChoices {
  std::optional<Mode> mode;  // else config.mode, else simple
  std::string database;      // else config.database beside the model file, else see below
  // A simple run without a database chosen stores nothing unless this is set (then it goes to
  // gesim.db beside the model, as the sweeps always do).
  bool store_simple = false;
  std::string out_dir;  // the simple mode's results folder; else out/NAME beside the model
  // Simple mode: false writes no results folder (SimpleRunOptions::write_files).
  bool write_files = true;
  std::optional<int> repetitions;  // normal and training modes; else config.repetitions (>= 1)
  std::optional<int> training_passes;
  // Simple mode: the configuration's parts; the sweeps: threads and backends replace the
  // scripts' (each entry one choice to try).
  std::vector<std::pair<int, int>> threads;
  std::vector<std::string> backends;  // exec::BackendChoice texts
  std::optional<int> gpus;
  std::optional<exec::GpuInterface> gpu_interface;
  bool allow_oversubscription = false;
  bool allow_foreign = false;  // autotuning: other machines' training samples
  bool allow_large = false;    // run even when the memory estimate exceeds the machine's
};

// Where a run goes: resolved from the model and its file, before it is compiled.
struct RunPlan {
  Mode mode = Mode::kSimple;
  std::string file;
  std::string name;      // the model's name, else the file's stem
  std::string database;  // "" : nothing stored (a simple run only)
  std::string out_dir;   // the simple mode's results folder
  int repetitions = 3;
  int training_passes = 1;
  RunChoices choices;
};

// The model's name, else the stem of `file`.
std::string ModelName(const model::Model& model, const std::string& file);

// `path` as the config section means it: relative to the folder of the model `file`.
std::string BesideModel(const std::string& file, const std::string& path);

// Throws ArgumentError for an unknown mode in the config section ("unknown mode 'X' in the
// config section of FILE; modes: ..."; reason "unknown-mode").
RunPlan PlanRun(const model::Model& model, const std::string& file, const RunChoices& choices);

// A planned run on its compiled model, checked against this machine.
struct PreparedRun {
  RunPlan plan;
  exec::Configuration configuration;  // simple mode
  tuning::ConfigurationSpace space;   // the other modes
  // Recorded in a simple run's summary.json: the seconds the caller spent reading and checking,
  // and compiling.
  double check_seconds = 0.0;
  double compile_seconds = 0.0;
};

// The configurations of `plan` on `model`: the simple mode's one (SimpleConfiguration), else the
// scripts' space with the chosen threads and backends. Throws ArgumentError for a backend that
// names a group the model lacks or more than one thread pair in simple mode (reason
// "simple-threads"), MemoryRefusalError ("FILE: " and MemoryRefusal's text) when the largest of
// them cannot fit this machine's memory, unless allow_large. Nothing of the run is allocated.
PreparedRun PrepareRun(const tuning::RunnableModel& model, const RunPlan& plan);

// What the caller sees of a run while it goes; every callback is optional and runs on the
// executing thread (on_step inside the step loop: keep it cheap).
struct RunObserver {
  const std::atomic<bool>* cancel = nullptr;  // checked between steps, runs and jobs
  // Simple mode: once before the first step; after every step; every failed step.
  std::function<void(int steps, double t_end, double t_incr)> on_start;
  std::function<void(int step, double time)> on_step;
  std::function<void(const SimpleRunFailure&)> on_failure;
  // Simple mode, a mechanism: its recorded rows and statistics once after the steps
  // (SimpleRunOptions::on_end; setting it keeps the rows in memory besides the file).
  std::function<void(const output::TrajectoryRecorder&, const output::RunStatistics&)> on_end;
  // Normal mode: after each run (or skipped stored one).
  std::function<void(const tuning::SweepProgress&)> on_run;
  // Training mode: after each job.
  std::function<void(int done, int planned, const tuning::TrainingJob& job, bool skipped)> on_job;
  // Autotuning: the steps of the autotuned run.
  std::function<void(int step, int steps)> on_autotune_step;
  // Simple mode, a synthetic scenario: runs the steps instead of exec::Execute (distributed
  // levels, SimpleRunOptions::synthetic_executor).
  SyntheticExecutor synthetic_executor;
};

// The outcome of the executed mode (only the one of PreparedRun::plan.mode is filled).
struct RunOutcome {
  Mode mode = Mode::kSimple;
  SimpleRunOutcome simple;
  tuning::SweepOutcome normal;
  tuning::TrainingOutcome training;
  tuning::AutotuneOutcome autotuning;
  bool cancelled = false;
  // Finished and not failed: a simple run ok (or continued past failures), a sweep with a best
  // run, a training not cancelled, an autotuned run that succeeded.
  bool ok = false;
};

// Executes `run` on `model` (the one PrepareRun saw). Throws what the modes throw (InputError
// for an unusable folder or database, ArgumentError for a configuration this machine cannot run
// in simple mode or for training samples that cannot be used, reason "foreign-samples" when they
// all come from other machines); numerical failures and cancels come back in the outcome, and a
// cancelled run stores nothing unfinished.
RunOutcome ExecuteRun(const tuning::RunnableModel& model, const PreparedRun& run,
                      const RunObserver& observer);

// The sweeps' options as ExecuteRun gives them, for a caller that runs the sweep's jobs itself
// (over MPI ranks: gesim/distributed/distributed_sweep.h).
tuning::SweepOptions NormalSweepOptions(const PreparedRun& run, const RunObserver& observer);
tuning::TrainingOptions TrainingRunOptions(const PreparedRun& run, const RunObserver& observer);

}  // namespace gesim::run

#endif  // GESIM_RUN_RUN_H_
