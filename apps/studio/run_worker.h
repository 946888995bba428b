// Runs a copy of a model in one of the four modes on its own thread, through the same run facade
// as `gesim run` (gesim/run/run.h: PrepareRun, ExecuteRun), so the window
// never waits for it. The GUI thread reads the progress and the new log lines with Poll() (the
// ExecutionPanel's timer); nothing Qt is touched on the worker thread. Cancel() sets the flag
// the library checks (the executor between steps, the sweeps between runs). The destructor
// cancels and joins: the thread never outlives its owner.
#ifndef GESIM_APPS_STUDIO_RUN_WORKER_H_
#define GESIM_APPS_STUDIO_RUN_WORKER_H_

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "gesim/model/model.h"
#include "gesim/run/run.h"
#include "gesim/run/settings_override.h"

namespace gesim::studio {

// Where a run of `model` from `file` goes (run::PlanRun, with the model file's folder in place
// of the CLI's working folder): the mode chosen ("" : the config's mode, else simple); the
// database: config.database relative to the model file, else gesim.db beside it (every mode,
// so that the results browser always has the run); the out folder: out/NAME beside the model.
// Throws ArgumentError for an unknown mode (given or in the config section).
run::RunPlan PlanRun(const model::Model& model, const std::string& file, const std::string& mode);

// The options of `gesim run` the Execution panel offers: --threads (simple mode: its one E x I
// pair; the sweeps: the pairs to try, replacing the scripts'), --backend (each one choice in the
// exec::BackendChoice syntax; the sweeps try each), --on-failure (unset: the model's
// onFailure), --set KEY=VALUE, --gpus and --gpu-interface (simple mode; unset: the config's)
// and the --allow-* permissions. PrepareRun and the run check them as they check the CLI's (a
// backend naming a missing group, more than one pair in simple mode, more GPUs than the machine
// has, E x I over its cores without allow_oversubscription, a run larger than its memory
// without allow_large, another machine's training samples without allow_foreign), with the
// library's messages.
struct RunOptions {
  std::vector<std::pair<int, int>> threads;
  std::vector<std::string> backends;
  std::optional<bool> stop_on_failure;
  // `set` overrides (gesim run --set): settings and parameter values, checked by the library
  // (run::AddOverride) and applied by ExecutionPanel::Start (run::OverrideCheckOptions).
  run::Overrides overrides;
  std::optional<int> gpus;
  std::optional<exec::GpuInterface> gpu_interface;
  bool allow_oversubscription = false;
  bool allow_foreign = false;
  bool allow_large = false;
};
run::RunPlan PlanRun(const model::Model& model, const std::string& file, const std::string& mode,
                     const RunOptions& options);

class RunWorker {
 public:
  struct Snapshot {
    bool running = false;
    bool finished = false;  // ended since Start (read once by Poll, then false)
    int done = 0;           // steps (simple, autotuning) or runs/jobs (normal, training)
    int planned = 0;
    std::vector<std::string> new_lines;  // log lines since the last Poll
    // When finished:
    bool ok = false;
    bool cancelled = false;
  };

  RunWorker() = default;
  RunWorker(const RunWorker&) = delete;
  RunWorker& operator=(const RunWorker&) = delete;
  ~RunWorker();

  // Starts a run of `model` (copied) as `plan` says; false when one is running already.
  // `wake` is called on the worker thread when the run ends (e.g. to nudge the GUI's poll).
  bool Start(model::Model model, std::string file, run::RunPlan plan, std::function<void()> wake);
  void Cancel() { cancel_ = true; }
  // The state now; joins the thread once it has finished.
  Snapshot Poll();
  bool running() const { return running_; }

 private:
  void Run();
  void Log(std::string line);
  void Finish(bool ok);

  model::Model model_;
  std::string file_;
  run::RunPlan plan_;
  std::function<void()> wake_;
  std::thread thread_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> running_{false};
  std::atomic<int> done_{0};
  std::atomic<int> planned_{0};
  std::atomic<double> step_time_{0.0};  // t of the last simple step
  int progress_tenths_ = 0;             // of a simple run, logged so far (Poll's thread)
  std::mutex mutex_;                    // guards the fields below
  std::vector<std::string> lines_;
  bool finished_ = false;
  bool ok_ = false;
  bool cancelled_ = false;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_RUN_WORKER_H_
