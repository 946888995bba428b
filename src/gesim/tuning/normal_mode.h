// The normal mode (DESIGN.md §5): every configuration of the script space, each `repetitions`
// times, every run stored in the database under the sweep's id, one transaction per finished
// run. Running the same sweep again skips the keys already stored, so an interrupted sweep
// resumes where it stopped and a finished one adds nothing. The best (lowest time) is reported.
// Repetitions are the outer loop: a slow drift of the machine then spreads over every
// configuration instead of favouring the ones measured first.
// Over MPI ranks the same jobs are handed out by gesim/distributed/distributed_sweep.h, from
// the parts below (PlanNormalSweep, RunSweepJob).
#ifndef GESIM_TUNING_NORMAL_MODE_H_
#define GESIM_TUNING_NORMAL_MODE_H_

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gesim/store/database.h"
#include "gesim/tuning/configuration_space.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::tuning {

struct SweepProgress {
  int done = 0;     // runs finished or skipped so far
  int planned = 0;  // configurations x repetitions
  const exec::Configuration* configuration = nullptr;
  int repetition = 0;
  bool skipped = false;                   // already in the database
  const store::RunRecord* run = nullptr;  // the run just stored (nullptr when skipped)
};

struct SweepOptions {
  int repetitions = 3;
  int steps = -1;  // -1: the model's tEnd / tIncr
  bool allow_oversubscription = false;
  // Checked before each run and between the steps of a run; a cancelled run is not stored.
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const SweepProgress&)> progress;  // after each run, on the calling thread
  // Progress inside each run (the executor's callback).
  std::function<void(int step, int steps)> step_progress;
};

struct SweepOutcome {
  std::string sweep;
  int planned = 0;
  int ran = 0;      // stored by this call
  int skipped = 0;  // found in the database
  int failed = 0;   // stored by this call with ok = false
  bool cancelled = false;
  double seconds = 0.0;                  // wall time of this call
  std::vector<store::RunRecord> runs;    // every run of the sweep in the database, after this call
  std::optional<store::RunRecord> best;  // the lowest ok run among `runs`
};

SweepOutcome RunNormalSweep(const RunnableModel& model, const ConfigurationSpace& space,
                            store::Database& database, const SweepOptions& options);

// The parts RunNormalSweep is made of, for a caller that hands the jobs out elsewhere (over MPI
// ranks: gesim/distributed/distributed_sweep.h) and stores them itself.
//
// One run of a sweep: a configuration of the space (by index) at one repetition, and its key.
struct SweepJob {
  int configuration = 0;
  int repetition = 0;
  store::RunKey key;
};

// The sweep's id, its steps per run and its jobs in the order RunNormalSweep runs them
// (repetitions the outer loop).
struct SweepPlan {
  std::string sweep;
  int steps = 0;
  std::vector<SweepJob> jobs;
};
SweepPlan PlanNormalSweep(const RunnableModel& model, const ConfigurationSpace& space,
                          const SweepOptions& options);

// Runs one job and returns its record, timed on this machine; a configuration that cannot run
// here or a backend that refuses a group gives a failed record (stored, so that a resumed sweep
// does not try it again). std::nullopt when options.cancel stopped the run (nothing to store).
std::optional<store::RunRecord> RunSweepJob(const RunnableModel& model,
                                            const ConfigurationSpace& space, const SweepPlan& plan,
                                            const SweepJob& job, const SweepOptions& options);

// The lowest-time ok run of `runs`, if any.
std::optional<store::RunRecord> BestRun(const std::vector<store::RunRecord>& runs);

}  // namespace gesim::tuning

#endif  // GESIM_TUNING_NORMAL_MODE_H_
