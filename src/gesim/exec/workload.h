// What the executor runs: a DAG of groups, each solved once per time step (Algorithm 1 of the
// source paper). Two kinds implement it: a mechanism (kinematics::Simulation, see
// mechanism_workload.h) and a synthetic scenario (synthetic::SyntheticRun, see
// synthetic_workload.h). The executor only sees this interface.
#ifndef GESIM_EXEC_WORKLOAD_H_
#define GESIM_EXEC_WORKLOAD_H_

#include <atomic>
#include <span>
#include <string>
#include <vector>

#include "gesim/core/routine_times.h"
#include "gesim/model/group_resolution.h"

namespace gesim::exec {

// One group of the DAG as the executor and the configuration space see it: the resolved record
// (model::ResolveGroups), with `size` the unknowns (= equations, the matrix dimension) and
// `sparsity` the percentage of zeros of its matrix.
using GroupNode = model::ResolvedGroup;

class Workload {
 public:
  virtual ~Workload() = default;

  virtual std::string name() const = 0;  // the model's name
  // In topological order; every predecessor index is smaller than the group's own.
  virtual const std::vector<GroupNode>& groups() const = 0;
  virtual int step_count() const = 0;  // external iterations: round(tEnd / tIncr)

  // The flag Prepare and Initialise poll while they build (a synthetic scenario generates its
  // matrices there, seconds to minutes for large ones): once it is set they stop early and the
  // workload cannot run until the next Prepare. Execute sets it to ExecutionOptions::cancel for
  // the run and back to null when the run ends.
  void set_cancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }
  const std::atomic<bool>* cancel() const { return cancel_; }

  // Creates every group's solver: backends[g] is a linalg::BackendRegistry name for group g,
  // each library call uses `implicit_threads` threads, and a GPU backend runs on GPU
  // devices[g] (exec::Schedule::devices(): -1 for a CPU group; empty: every GPU group on device
  // 0). Allocates; never called inside a run.
  // Throws UnknownBackendError / InputError for a backend that cannot serve a group.
  virtual void Prepare(const std::vector<std::string>& backends, int implicit_threads,
                       const std::vector<int>& devices) = 0;

  // Back to t = 0 (assembly of a mechanism, step 0 of a scenario); serial. False on failure
  // (FailureMessage says why).
  virtual bool Initialise() = 0;
  // Advances the time (predictor, motion laws, next matrix values); serial, on one thread.
  virtual void BeginStep() = 0;
  // Solves group g for the current step, once its predecessors are solved this step. Groups of
  // one level are solved concurrently from different threads: an implementation touches only
  // g's own state. Records each basic routine's time into `times` when not null. Does not
  // allocate, lock or log. False on failure.
  virtual bool SolveGroup(int group, RoutineTimes* times) = 0;
  // After every group of the step is solved; serial (branch checks, recorders).
  virtual bool EndStep() { return true; }

  // Every how many steps the executor times the basic routines (and scales the totals to all
  // steps) unless ExecutionOptions says: 1, every step, for groups whose routines take long
  // enough that two clock reads around each are nothing; more for tiny groups (a mechanism's),
  // where the clock reads would cost as much as the routines.
  virtual int routine_sample_interval() const { return 1; }

  // After Initialise: the backend each group's solver runs on (the auto backend's choice where
  // it was asked for), one per group; empty when the workload cannot say.
  virtual std::vector<std::string> ChosenBackends() const { return {}; }

  // The first failure since Initialise: "group 'leg3' at t = 0.25 (step 250): ...".
  virtual std::string FailureMessage() const = 0;

  // The full numerical state (positions, velocities, accelerations; or every group's results)
  // for bit-identity checks between configurations.
  virtual std::vector<double> State() const = 0;

 private:
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace gesim::exec

#endif  // GESIM_EXEC_WORKLOAD_H_
