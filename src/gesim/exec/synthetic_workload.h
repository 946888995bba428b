// A synthetic scenario (the source paper's Table 1 workloads) as the executor's Workload: a
// synthetic::SyntheticSystem run by a synthetic::SyntheticRun, each group's routines on its own
// generated matrices, so the executor spreads the groups of each DAG level over its threads.
// The state does not depend on the thread counts or the schedule: every matrix is a pure
// function of (seed, group, step) and every routine's arithmetic of its own inputs.
#ifndef GESIM_EXEC_SYNTHETIC_WORKLOAD_H_
#define GESIM_EXEC_SYNTHETIC_WORKLOAD_H_

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gesim/exec/workload.h"
#include "gesim/linalg/linear_solver.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::exec {

// The DAG of a compiled scenario as the executor sees it (size and sparsity of each group's
// matrices).
std::vector<GroupNode> GroupNodes(const synthetic::SyntheticSystem& system);

class SyntheticWorkload final : public Workload {
 public:
  explicit SyntheticWorkload(synthetic::SyntheticSystem system);
  ~SyntheticWorkload() override;

  std::string name() const override;
  const std::vector<GroupNode>& groups() const override { return groups_; }
  int step_count() const override;

  // Builds the SyntheticRun: group g's solver is backends[g] from the registry, with
  // SetThreads(implicit_threads), and its multiply and add use implicit_threads too. Throws
  // InputError for a wrong number of backends, UnknownBackendError for an unregistered one and
  // InputError for one that cannot run here (a GPU backend without a device).
  void Prepare(const std::vector<std::string>& backends, int implicit_threads,
               const std::vector<int>& devices) override;
  bool Initialise() override;
  void BeginStep() override;
  bool SolveGroup(int group, RoutineTimes* times) override;
  std::string FailureMessage() const override;
  // Every group's checksum (a digest of its solution x and result C).
  std::vector<double> State() const override;
  std::vector<std::string> ChosenBackends() const override;
  // Group g's last solution x (after Prepare; empty before): what distributed levels send to
  // the ranks that own g's successors.
  std::span<const double> Solution(int group) const;

  const synthetic::SyntheticSystem& system() const { return system_; }
  // The solver name each group got in Prepare (for summaries).
  const std::vector<std::string>& solver_names() const { return solver_names_; }

 private:
  synthetic::SyntheticSystem system_;
  std::vector<GroupNode> groups_;
  std::unique_ptr<synthetic::SyntheticRun> run_;
  std::vector<std::string> solver_names_;
  // Each group's solver as made (owned by the run), for what the auto backend chose.
  std::vector<const linalg::LinearSolver*> solvers_;
};

}  // namespace gesim::exec

#endif  // GESIM_EXEC_SYNTHETIC_WORKLOAD_H_
