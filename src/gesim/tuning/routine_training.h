// Timing the basic routines of one synthetic group for the training mode: `concurrent` copies
// of a group (each its own matrices and solver, built on its own thread) run the routines at
// the same time on as many explicit threads, each library call with I implicit threads, as the
// groups of one DAG level do in a run; the per-call times of every copy and repetition give one
// median per routine. With several copies that median is scaled by how much longer a round
// lasts, barrier to barrier, than the copies' mean busy time (the slowest copy, the wake-ups):
// a level of a run lasts that long too.
#ifndef GESIM_TUNING_ROUTINE_TRAINING_H_
#define GESIM_TUNING_ROUTINE_TRAINING_H_

#include <string>
#include <vector>

#include "gesim/core/routine_times.h"
#include "gesim/store/database.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::tuning {

struct KernelTiming {
  int size = 0;
  int sparsity = 0;
  synthetic::Pattern pattern = synthetic::Pattern::kRandom;
  std::vector<Routine> routines;  // the scenario's (factorisation, solve, multiply, add, ...)
  std::string backend = "dense-small";
  int implicit_threads = 1;
  int concurrent = 1;
  int repetitions = 3;        // timed calls per copy, at least
  double min_seconds = 0.02;  // more repetitions (up to 1000) until the job lasts this long
};

// One sample per routine (assembly first, then `routines` in order, each once), `calls` being
// the timed calls of all copies. Throws ArgumentError when concurrent x implicit_threads exceeds
// model::kMaxThreads (before any thread starts), and what the backend throws
// (UnknownBackendError, SingularMatrixError, ...).
std::vector<store::TrainingSample> TimeKernel(const KernelTiming& timing);

}  // namespace gesim::tuning

#endif  // GESIM_TUNING_ROUTINE_TRAINING_H_
