// The source paper's synthetic workloads (its Table 1): a DAG of groups, each running basic
// routines (factorise + solve, multiply, add) on generated matrices of its size and sparsity.
// The pattern of every matrix is fixed for the run; the values change every time step, as a
// Jacobian's do, and depend only on (seed, group, step), so every thread count and every
// schedule gives the same numbers.
#ifndef GESIM_SYNTHETIC_SYNTHETIC_SYSTEM_H_
#define GESIM_SYNTHETIC_SYNTHETIC_SYSTEM_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/core/routine_times.h"
#include "gesim/linalg/linear_solver.h"
#include "gesim/linalg/sparsity_pattern.h"
#include "gesim/model/group_resolution.h"
#include "gesim/model/model.h"

namespace gesim::synthetic {

using Pattern = model::Scenario::Pattern;

// Thrown by the set-up of a run (MakePattern, GroupKernel, SyntheticRun) once the cancel flag it
// was given is set: generating the matrices of a large scenario takes seconds to minutes, and a
// Ctrl-C must stop it as it stops the steps (the flag is polled at least once per column of a
// pattern and between the buffers of a group, each well under a second for n <= 20000).
class SetupCancelled : public Error {
 public:
  SetupCancelled() : Error("the run was cancelled while its matrices were generated") {}
};

// Throws SetupCancelled when `cancel` is set (null: never).
inline void ThrowIfCancelled(const std::atomic<bool>* cancel) {
  if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) throw SetupCancelled();
}
const char* ToString(Pattern pattern);  // "random", "banded", "block"
bool ParsePattern(const std::string& text, Pattern* pattern);

// An n x n pattern (CSC) with `sparsity` percent zeros, diagonal always present. random: the
// off-diagonal entries at random (as the paper); banded: the nearest diagonals; block: dense
// diagonal blocks plus coupling blocks below them (as an MBS Jacobian). Depends only on the
// arguments. Throws SetupCancelled once `cancel` is set.
linalg::SparsityPattern MakePattern(int n, int sparsity, Pattern pattern, uint64_t seed,
                                    const std::atomic<bool>* cancel = nullptr);

// The values of `pattern` at time step `step`: a counter-based hash of (seed, step, entry), so
// any thread may fill any group at any time with the same result; diagonally dominant (every
// matrix well conditioned). No allocation.
void FillValues(const linalg::SparsityPattern& pattern, uint64_t seed, long step,
                std::span<double> values);

// One group's matrices and routines. A is the group's system matrix (fixed pattern, new values
// each step), B a second matrix of the same pattern for multiply and add, b the right-hand side.
// Multiply and add run dense with `implicit_threads` threads (BLIS's per-call runtime when it is
// built, so they nest inside explicit threads as the solvers do). The constructor analyses the
// pattern and allocates everything; `dense_routines` false leaves out the three n x n buffers
// of multiply and add (a solve-only group of n = 20000 then needs no 9.6 GB), and Multiply and
// Add throw std::logic_error. Throws SetupCancelled once `cancel` is set.
class GroupKernel {
 public:
  GroupKernel(int size, int sparsity, Pattern pattern, uint64_t seed,
              std::unique_ptr<linalg::LinearSolver> solver, int implicit_threads,
              bool dense_routines = true, const std::atomic<bool>* cancel = nullptr);
  ~GroupKernel();
  GroupKernel(GroupKernel&&) noexcept;
  GroupKernel& operator=(GroupKernel&&) noexcept;

  int size() const;
  const linalg::SparsityPattern& pattern() const;

  void Assemble(long step);  // Routine::kAssembly: new values of A, B and b
  void Factorise();          // Routine::kFactorisation (throws the solver's typed errors)
  void Solve();              // Routine::kSolve: x = A^-1 b
  void Multiply();           // Routine::kMultiply: C = A B
  void Add();                // Routine::kAdd: C = C + A + B
  void Reset();              // x = 0, C = 0: the start of a run (C accumulates over Add calls)
  // Runs `routines` (the scenario's list) once, timing each into `times` (may be null).
  void RunRoutines(std::span<const Routine> routines, RoutineTimes* times);

  // A digest of x and C (bit-identity checks between configurations).
  double Checksum() const;
  // The last solution x and the result C (n x n column-major; empty without dense routines),
  // for tests that check them against an independent computation.
  std::span<const double> solution() const;
  std::span<const double> result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A group of the synthetic DAG: the resolved record, whose size and sparsity are the matrices'.
using SyntheticGroup = model::ResolvedGroup;

// A synthetic model compiled: the DAG (default or written), sizes, sparsities, routines.
class SyntheticSystem {
 public:
  // Throws ModelError naming `file`, the line and the group for a cycle, a connection to a
  // missing group, a size below 1 or above 20000, a sparsity outside 0..99, an unknown routine.
  static SyntheticSystem Compile(const model::Model& model, const std::string& file = "");

  const std::string& name() const;
  const model::Scenario& scenario() const;
  const model::Settings& settings() const;
  const std::vector<SyntheticGroup>& groups() const;  // topological order
  std::vector<Routine> routines() const;  // the scenario's, in order ("solve" = factorise, solve)
  int step_count() const;                 // round(tEnd / tIncr)

 private:
  std::string name_;
  model::Scenario scenario_;
  model::Settings settings_;
  std::vector<SyntheticGroup> groups_;
};

using SolverFactory = std::function<std::unique_ptr<linalg::LinearSolver>(
    const SyntheticGroup& group, const linalg::SparsityPattern& pattern)>;

// A run of a synthetic system: one GroupKernel per group; per step and group, nIntIter internal
// iterations of the scenario's routines. RunGroup of distinct groups may run concurrently.
class SyntheticRun {
 public:
  // Generates every group's matrices; throws SetupCancelled once `cancel` is set (polled
  // between groups and inside each group's generation).
  SyntheticRun(const SyntheticSystem& system, const SolverFactory& solvers, int implicit_threads,
               const std::atomic<bool>* cancel = nullptr);
  ~SyntheticRun();
  // Step 0: one untimed pass of every group's routines. Returns early, between two groups, once
  // the constructor's `cancel` is set.
  void Initialise();
  void BeginStep();  // step + 1
  // False (and FailureMessage set) when a routine fails (a singular matrix, say).
  bool RunGroup(int group, RoutineTimes* times);
  std::string FailureMessage() const;
  int step() const;
  std::vector<double> State() const;  // every group's checksum
  // Group g's last solution x (size n): what a successor on another rank is sent
  // (distributed levels).
  std::span<const double> Solution(int group) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The model `gesim new scenario` writes: the scenario, the default DAG, settings (tEnd, tIncr)
// and scripts/config whose defaults make each mode finish in under 30 s for dimT, dimSG <= 60.
struct ScenarioParameters {
  model::Scenario scenario;
  double t_end = 0.1;
  double t_incr = 0.001;
  std::string name = "scenario";
};
model::Model MakeScenarioModel(const ScenarioParameters& parameters);

}  // namespace gesim::synthetic

#endif  // GESIM_SYNTHETIC_SYNTHETIC_SYSTEM_H_
