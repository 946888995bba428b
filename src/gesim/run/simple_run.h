// The simple mode (docs/tuning.md): one run of one configuration through the executor, with
// its results folder. A mechanism writes its trajectory while it runs (DIR/trajectory.csv, or
// the file of the trajectoryFormat setting, through a TrajectorySink: a temporary file renamed
// into place when the run ends, so memory does not depend on the number of steps and an
// interrupted run leaves no trajectory) and DIR/summary.json; a synthetic scenario writes
// DIR/summary.json (its timings). With a database a finished run is stored (one transaction); a
// cancelled one is not, so the database holds only complete runs. `gesim run --mode simple` and
// gesim-studio's Execute both call RunSimple; what they print or show comes from the callbacks and
// the outcome.
#ifndef GESIM_RUN_SIMPLE_RUN_H_
#define GESIM_RUN_SIMPLE_RUN_H_

#include <atomic>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gesim/exec/configuration.h"
#include "gesim/exec/executor.h"
#include "gesim/output/run_statistics.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::run {

// How the simple mode's refusals end, naming the quantities: an application that has options
// for them says so in its own words instead (the CLI: "--out DIR", "--set trajectory=outputs").
inline constexpr const char* kOutFolderAdvice = "choose another results folder";
inline constexpr const char* kTrajectoryAdvice =
    "write only the outputs (trajectory: outputs), or fewer steps (a larger tIncr)";

// A failed step, as the progress reporter writes it.
struct SimpleRunFailure {
  int step = 0;
  double time = 0.0;
  std::string group;  // "" when no group is known (a synthetic failure)
  std::string kind;   // output::FailureKindName, or "failure"
  double residual = 0.0;
  std::string message;
};

// What runs a synthetic scenario's steps in place of exec::Execute (distributed levels:
// gesim/distributed/distributed_levels.h): the executor's result, every group's checksum
// (GroupKernel::Checksum, in group order; empty: the workload's own State()), summary.json's
// "distribution" object as JSON text ("" : none) and a sentence for the user ("" : none).
struct SyntheticExecution {
  exec::ExecutionResult result;
  std::vector<double> checksums;
  std::string distribution_json;
  std::string note;
};
using SyntheticExecutor =
    std::function<SyntheticExecution(exec::Workload&, const exec::ExecutionOptions&)>;

struct SimpleRunOptions {
  exec::Configuration configuration;
  bool allow_oversubscription = false;
  std::string out_dir;           // the results folder (created when missing)
  std::string database;          // "" : nothing stored
  double check_seconds = 0.0;    // recorded in summary.json
  double compile_seconds = 0.0;  // recorded in summary.json (with the initialisation)
  // Checked between steps; a cancelled run is not stored and writes no trajectory.
  const std::atomic<bool>* cancel = nullptr;
  // Once, before the first step: the steps planned, tEnd and tIncr.
  std::function<void(int steps, double t_end, double t_incr)> on_start;
  // After every step, on the calling thread (keep it cheap: it runs inside the step loop).
  std::function<void(int step, double time)> on_step;
  // Every failed step (the one that stops the run too).
  std::function<void(const SimpleRunFailure&)> on_failure;
  // A mechanism's run, once it ended and before its files are written: the rows kept (all of
  // them when it finished, up to the failure when it stopped; with keep_rows only) and its
  // statistics. The Python module takes the trajectory from here, a design study the residual.
  std::function<void(const output::TrajectoryRecorder&, const output::RunStatistics&)> on_end;
  // With on_end: its recorder holds the rows kept, in memory (refused above 4 GiB). false: the
  // rows only go to the file and on_row; on_end sees none (memory independent of the steps).
  bool keep_rows = true;
  // A mechanism's run: every row kept (t = 0, every trajectoryEvery-th step, the last), in
  // time order, as it is recorded; `step` 0 is the assembly at t = 0. Inside the step loop:
  // keep it cheap and never allocate. A design study takes its extremes from here.
  std::function<void(int step, std::span<const double> row)> on_row;
  // false: no results folder and no files (out_dir is not used); summary.json's text comes back
  // in the outcome, the rows through on_end (a front end that keeps them in memory: the Python
  // module).
  bool write_files = true;
  // A synthetic scenario: runs its steps instead of exec::Execute when set.
  SyntheticExecutor synthetic_executor;
};

struct SimpleRunOutcome {
  // "ok", "failures" (continued past failed steps) or "stopped" (a failure that stopped the
  // run, or a cancel).
  std::string status;
  bool cancelled = false;
  std::string failure;        // why a stopped (not cancelled) run stopped
  std::string first_failure;  // the first failed step's message when status is "failures"
  int steps_planned = 0;
  int steps_completed = 0;
  long failures = 0;  // failed steps
  exec::ExecutionResult result;
  std::string summary_path;     // DIR/summary.json; "" when write_files is false
  std::string trajectory_path;  // DIR/trajectory.csv (or .h5); "" when none was written
  bool stored = false;          // in `database`
  std::string summary_json;     // summary.json's text (also when write_files is false)
  std::string note;             // SyntheticExecution::note of a synthetic_executor's run
  bool ok() const { return status == "ok" || status == "failures"; }
};

// What the caller chooses over the model's config section (the CLI's --threads, --backend,
// --gpus, --gpu-interface); unset or empty: the config's.
struct SimpleChoices {
  std::optional<std::pair<int, int>> threads;  // explicit x implicit
  std::vector<std::string> backends;           // BackendChoice::Parse texts
  std::optional<int> gpus;
  std::optional<exec::GpuInterface> gpu_interface;
};

// The configuration of a simple run: `choices`, else the config section's threads, backend,
// GPUs and GPU interface (1x1, dense-small, 0 and device when unset). Throws ArgumentError for a
// backend that names a group the model lacks.
exec::Configuration SimpleConfiguration(const tuning::RunnableModel& model,
                                        const SimpleChoices& choices = {});

// Runs `model` once. Throws InputError when the folder cannot be made, Error when the
// trajectory would not fit in memory, ArgumentError for a configuration this machine cannot run;
// numerical failures and cancels come back in the outcome.
SimpleRunOutcome RunSimple(const tuning::RunnableModel& model, const SimpleRunOptions& options);

}  // namespace gesim::run

#endif  // GESIM_RUN_SIMPLE_RUN_H_
