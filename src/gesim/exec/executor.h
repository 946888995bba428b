// The two-level parallel executor: Algorithm 1 of the source paper generalised to any DAG.
// Per time step (external iteration): BeginStep on one thread, then the DAG level by level,
// the groups of a level spread over E explicit OpenMP threads, each library call with I
// implicit threads (nested parallelism: the backends keep their own per-call thread settings);
// then EndStep. One OpenMP team for the whole run; nothing allocates, locks or logs inside the
// step loop. With G GPUs, explicit threads 0..G-1 drive the groups whose backend runs on a GPU
// (one device each), the other threads take the CPU groups.
#ifndef GESIM_EXEC_EXECUTOR_H_
#define GESIM_EXEC_EXECUTOR_H_

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "gesim/core/routine_times.h"
#include "gesim/exec/configuration.h"
#include "gesim/exec/workload.h"

namespace gesim::exec {

struct ExecutionOptions {
  Configuration configuration;
  bool allow_oversubscription = false;  // E * I above the logical cores (refused otherwise)
  bool time_routines = true;            // per-group, per-routine timings
  // With time_routines: the routines are timed on every N-th step (N/2 + 1, N/2 + 1 + N, ...)
  // and each group's totals (seconds, calls, wall) scaled by its solves over its timed solves,
  // so the clock reads cost 1/N of what they would. Exact for the calls when every step makes
  // the same calls, an estimate otherwise. 0: the workload's routine_sample_interval(); 1: every
  // step. N is lowered so that a run of at least 8 steps times at least 8
  // (ExecutionResult::routine_sample_interval says what was used).
  int routine_sample_interval = 0;
  int steps = -1;  // -1: the workload's step_count()
  // Called on the calling thread between steps, at most every `progress_interval` seconds.
  std::function<void(int step, int steps)> progress;
  double progress_interval = 0.1;
  // Called on the calling thread after every step (EndStep), e.g. to record a trajectory.
  std::function<void(int step)> after_step;
  // Checked between steps, and during the set-up (the workload's Prepare and Initialise poll
  // it: a synthetic scenario while it generates its matrices); a cancelled run ends with
  // `cancelled` set (and `steps` = 0 when it was cancelled before the first step).
  const std::atomic<bool>* cancel = nullptr;
};

struct ExecutionResult {
  bool ok = true;
  bool cancelled = false;
  std::string failure;  // Workload::FailureMessage() when !ok
  int steps = 0;        // steps completed
  double initialise_seconds = 0.0;
  double wall_seconds = 0.0;  // the step loop only
  Configuration configuration;
  int explicit_threads_used = 1;  // what OpenMP gave the team
  int implicit_threads_used = 1;
  std::vector<std::string> backends;  // per group, as Prepare got them
  // Per group, what ran: the backend the auto backend chose where `backends` says "auto" (once
  // Initialise has calibrated it), else as `backends`.
  std::vector<std::string> chosen_backends;
  std::vector<int> devices;                // per group: its GPU, or -1 on the CPU
  std::vector<RoutineTimes> group_times;   // per group, summed over the steps (scaled, above)
  std::vector<double> group_wall_seconds;  // per group: its SolveGroup calls, summed (scaled)
  int routine_sample_interval = 1;         // what the routines were timed with
};

// Resolves the configuration's backends for the workload's groups, Prepares the workload,
// Initialises it and runs the steps. Throws ArgumentError for a configuration the machine or the
// workload cannot run (E * I too high, a GPU count above the GPUs present, a backend that
// names an unknown group); numerical failures come back in the result.
ExecutionResult Execute(Workload& workload, const ExecutionOptions& options);

}  // namespace gesim::exec

#endif  // GESIM_EXEC_EXECUTOR_H_
