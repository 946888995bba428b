// The training mode (DESIGN.md §5): time each basic routine of the model for every point of the
// script space, and store the samples, one transaction per job.
//
// The jobs are exactly what the autotuner will ask the cost model for this model
// (schedule_prediction.h, GroupCalls): for every configuration of the space, every group's
// routines at the group's size, sparsity and pattern, on its backend, with I implicit threads,
// at the concurrency its level gives it under E explicit threads.
//  - A synthetic model's job is one (size, sparsity, pattern, routines, backend, I,
//    concurrency) point, timed by routine_training.h; its key does not name the model, so
//    scenarios sharing group sizes share the jobs (training many scenarios costs the distinct
//    points only).
//  - A mechanism model's job is one configuration of the space run for a few steps through the
//    executor; each group's per-routine timings (the kinematics routine hooks) become samples
//    per time step (pattern "mechanism": all Newton iterations of a step in one sample) at the
//    group's size and Jacobian sparsity.
// Jobs whose key is stored are skipped (an interrupted training resumes); a job predicted from
// the samples so far to take longer than `max_call_seconds` per call is left out with a note.
#ifndef GESIM_TUNING_TRAINING_MODE_H_
#define GESIM_TUNING_TRAINING_MODE_H_

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gesim/exec/configuration.h"
#include "gesim/store/database.h"
#include "gesim/tuning/configuration_space.h"
#include "gesim/tuning/cost_model.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::tuning {

struct TrainingJob {
  std::string key;  // the database's job key
  bool mechanism = false;
  // A synthetic job's point.
  int size = 0;
  int sparsity = 0;
  std::string pattern;
  std::string backend;
  int implicit_threads = 1;
  int concurrent = 1;
  // A mechanism job's configuration and steps.
  exec::Configuration configuration;
  int steps = 0;
};

struct TrainingOptions {
  int repetitions = 3;  // timed calls per copy (synthetic), at least
  // Times the whole plan is run, one pass after the other (pass p >= 2 under its own job keys,
  // "... pass=p"). The cost model keeps each point's least disturbed pass: a disturbance (a
  // process taking a core for a second) spoils a job of one pass, rarely the same job twice.
  int passes = 1;
  double min_seconds = 0.02;      // per synthetic job: more calls until it lasts this long
  int mechanism_steps = 50;       // steps per mechanism job (at most the model's)
  double max_call_seconds = 2.0;  // skip a job predicted slower per call than this
  const std::atomic<bool>* cancel = nullptr;  // checked between jobs
  // After each job, on the calling thread: (jobs done or skipped, jobs planned, the job).
  std::function<void(int done, int planned, const TrainingJob& job, bool skipped)> progress;
};

struct TrainingOutcome {
  int planned = 0;
  int ran = 0;
  int skipped = 0;   // already in the database
  int too_slow = 0;  // predicted above max_call_seconds
  int samples = 0;   // stored by this call
  bool cancelled = false;
  double seconds = 0.0;  // wall time of this call
  std::vector<std::string> notes;
};

// The jobs of `model` over `space`, small sizes first (so that the slow-job guard has samples),
// `options.passes` times over.
std::vector<TrainingJob> PlanTraining(const RunnableModel& model, const ConfigurationSpace& space,
                                      const TrainingOptions& options);

TrainingOutcome RunTraining(const RunnableModel& model, const ConfigurationSpace& space,
                            store::Database& database, const TrainingOptions& options);

// The parts RunTraining is made of, for a caller that hands the jobs out elsewhere (over MPI
// ranks: gesim/distributed/distributed_sweep.h) and stores them itself.
//
// The slow-job guard: for a synthetic job predicted by `guard` (fitted on the samples so far)
// to take longer than options.max_call_seconds per call, the note saying it is left out; else
// std::nullopt (always for a mechanism job).
std::optional<std::string> TooSlowNote(const RunnableModel& model, const TrainingJob& job,
                                       const CostModel& guard, const TrainingOptions& options);

// One job timed on this machine: its samples (none when it failed: then `note` says why), or
// cancelled by options.cancel (nothing to store).
struct TrainingJobResult {
  std::vector<store::TrainingSample> samples;
  std::string note;  // "" or "KEY: why no samples"
  bool cancelled = false;
};
TrainingJobResult RunTrainingJob(const RunnableModel& model, const TrainingJob& job,
                                 const TrainingOptions& options);

// GPU backend names of the registry (the groups that share the G GPU threads).
std::vector<std::string> GpuBackends();

}  // namespace gesim::tuning

#endif  // GESIM_TUNING_TRAINING_MODE_H_
