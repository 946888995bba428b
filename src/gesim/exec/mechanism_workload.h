// A mechanism model as the executor's Workload: a kinematics::System solved by a
// kinematics::Simulation, group by group (positions by Newton-Raphson, then velocities and
// accelerations), with the executor spreading the groups of each DAG level over its threads.
// Bit-identical to Simulation::Step() for the same backends: each group's arithmetic does not
// depend on which thread runs it or on the other groups of its level.
#ifndef GESIM_EXEC_MECHANISM_WORKLOAD_H_
#define GESIM_EXEC_MECHANISM_WORKLOAD_H_

#include <memory>
#include <string>
#include <vector>

#include "gesim/exec/workload.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"

namespace gesim::exec {

// The DAG of a compiled mechanism as the executor sees it: per group its name, class, level,
// predecessors, size (unknowns) and the sparsity of its Jacobian's pattern (percent zeros).
std::vector<GroupNode> GroupNodes(const kinematics::System& system);

class MechanismWorkload final : public Workload {
 public:
  // `system` must outlive the workload.
  explicit MechanismWorkload(const kinematics::System& system);
  ~MechanismWorkload() override;

  std::string name() const override;
  const std::vector<GroupNode>& groups() const override { return groups_; }
  int step_count() const override;

  // Creates the Simulation: group g's solver is backends[g] from the registry, with
  // SetThreads(implicit_threads). Throws InputError for a wrong number of backends and
  // UnknownBackendError for an unregistered one.
  void Prepare(const std::vector<std::string>& backends, int implicit_threads,
               const std::vector<int>& devices) override;
  bool Initialise() override;
  std::vector<std::string> ChosenBackends() const override;
  void BeginStep() override;
  // Simulation::SolveGroup. A branch flip still leaves a solution (as in Step()): it is
  // reported by EndStep, after the whole step is solved.
  bool SolveGroup(int group, RoutineTimes* times) override;
  bool EndStep() override;
  // A mechanism's groups are tiny (a Stewart leg's routines take well under a microsecond):
  // timed on every 32nd step, the clock reads cost about 1 % of the step.
  int routine_sample_interval() const override { return 32; }
  std::string FailureMessage() const override;
  // Positions, then velocities, then accelerations of every coordinate (fixed ones included).
  std::vector<double> State() const override;

  // The solver name each group got in Prepare (for summaries).
  // As the factory made them, and after Initialise what the auto backend chose.
  const std::vector<std::string>& solver_names() const { return solver_names_; }
  // The first failure since Initialise (ok() when none): the failed assembly, or the group that
  // stopped the run (the lowest-index one when several of one level failed).
  kinematics::StepStatus failure() const;
  // The simulation of the last Prepare (for recorders in ExecutionOptions::after_step); throws
  // std::logic_error before Prepare.
  const kinematics::Simulation& simulation() const;

 private:
  // One group's status of the current step, alone on its cache lines: groups of one level
  // write theirs from different threads.
  struct alignas(128) GroupStatus {
    kinematics::StepStatus status;
  };

  const kinematics::System& system_;
  std::vector<GroupNode> groups_;
  std::unique_ptr<kinematics::Simulation> simulation_;
  std::vector<std::string> solver_names_;
  std::vector<GroupStatus> status_;
  kinematics::StepStatus failure_;
  bool failed_ = false;
};

}  // namespace gesim::exec

#endif  // GESIM_EXEC_MECHANISM_WORKLOAD_H_
