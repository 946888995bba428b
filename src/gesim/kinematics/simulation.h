// The kinematic analysis of a System over time: per time step and per group in DAG order,
// Newton-Raphson on the positions (from the predictor q + q'dt + q''dt^2/2), then the exact
// velocity and acceleration solves with the Jacobian factorised at the converged position.
// Step() neither allocates nor logs nor locks.
#ifndef GESIM_KINEMATICS_SIMULATION_H_
#define GESIM_KINEMATICS_SIMULATION_H_

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gesim/core/routine_times.h"
#include "gesim/kinematics/system.h"
#include "gesim/linalg/linear_solver.h"

namespace gesim::kinematics {

// The outcome of solving one time step. On failure the step names the group, the time and the
// residual; the simulation keeps the last iterate so that a caller may continue. On success
// `group` is -1 and `iterations` / `residual` are the largest over the groups.
//
// Convergence of a group: ||Phi_g||_inf <= residual tolerance, or the last Newton step
// ||dq||_inf <= absolute + relative * ||q_g||_inf (then Phi and J are evaluated once more at the
// new q). Either way the last factorisation is at the converged q and serves the velocity and
// acceleration solves. A branch flip (the sign of det J_g changed since the previous step) is
// reported after the whole step is solved; other failures stop the step at their group.
struct StepStatus {
  // kInconsistent: a group with redundant equations converged in the least-squares sense but
  // they do not all hold (the residual is not rounding).
  enum class Failure {
    kNone,
    kSingularJacobian,
    kNoConvergence,
    kBranchFlip,
    kNonFinite,
    kInconsistent
  };
  Failure failure = Failure::kNone;
  int group = -1;  // group index (System::groups order)
  double time = 0.0;
  int step = 0;
  double residual = 0.0;  // ||Phi_g||_inf at the last iterate
  int iterations = 0;
  bool ok() const { return failure == Failure::kNone; }
  // "group 'leg3' at t = 0.25 (step 250): no convergence after 25 iterations, residual 3.1e-4"
  std::string Describe(const System& system) const;
};

// Per-group counters, accumulated over the run.
struct GroupStats {
  int last_iterations = 0;
  long total_iterations = 0;
  double max_residual = 0.0;  // largest converged ||Phi_g||_inf seen
  int failures = 0;
};

class SimulationState;  // private buffers

// The CSC pattern of group `group`'s Jacobian (what its solver is analysed with), for callers
// that describe the groups before solving (the executor's GroupNode sizes and sparsities).
const linalg::SparsityPattern& JacobianPattern(const System& system, int group);

// Makes the linear solver of one group (its Jacobian has `pattern`, CSC); the default gives
// every group linalg::DenseLu ("dense-small").
using SolverFactory = std::function<std::unique_ptr<linalg::LinearSolver>(
    const GroupInfo& group, const linalg::SparsityPattern& pattern)>;

// The System must outlive the Simulation (and stay where it is).
class Simulation {
 public:
  explicit Simulation(const System& system, const SolverFactory& solvers = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Assembles the initial configuration at t = 0 from the model's initial guesses (allowing at
  // least 50 Newton iterations per group, as guesses may be rough), then solves velocity and
  // acceleration. May be called again to restart.
  StepStatus Initialise();

  // Advances one step of tIncr: BeginStep() then SolveGroup(g) for every group in order.
  StepStatus Step();

  // The two halves of Step(), for executors that solve the groups of one level in parallel:
  // BeginStep() advances the time, applies the predictor and evaluates the motion laws;
  // SolveGroup(g) solves group g (positions, velocities, accelerations) once its predecessors
  // are solved. Groups of one level touch disjoint state, so they may run concurrently.
  // With `times`, the group's basic routines are timed into it (steady_clock, no allocation):
  // Routine::kAssembly (Phi and J, the constant part, the velocity and acceleration right-hand
  // sides), kFactorisation (every Factorise of J), kSolve (Newton steps, velocities,
  // accelerations); each timed section counts one call. Without it nothing reads a clock.
  void BeginStep();
  StepStatus SolveGroup(int group, RoutineTimes* times = nullptr);

  double time() const;
  int step() const;
  int step_count() const;  // round(tEnd / tIncr)

  // Over all coordinates (fixed ones included), in System::coordinates() order.
  std::span<const double> positions() const;
  std::span<const double> velocities() const;
  std::span<const double> accelerations() const;

  // Value, first and second time derivative of every output, exact (not finite differences).
  // Each span has System::output_count() entries.
  void EvaluateOutputs(std::span<double> value, std::span<double> rate,
                       std::span<double> acceleration) const;

  // max ||Phi||_inf over all equations at the current positions.
  double ConstraintResidual() const;

  const std::vector<GroupStats>& group_stats() const;

  // The linear solver of group `group` (what the factory made, or the default's), for reports
  // of the backend a group actually ran on (the auto backend chooses during Initialise).
  const linalg::LinearSolver& solver(int group) const;

 private:
  const System& system_;
  std::unique_ptr<SimulationState> state_;
};

}  // namespace gesim::kinematics

#endif  // GESIM_KINEMATICS_SIMULATION_H_
