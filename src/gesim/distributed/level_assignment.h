// Which rank owns which group of a synthetic scenario's DAG when its levels are spread over the
// ranks of an MPI job (docs/scaling.md, "Distributed levels"): per DAG level, the level's groups
// largest predicted work first, each onto the rank with the least work of that level so far
// (ties: the lower rank; equal groups thus go round robin). The same rule spreads one rank's
// groups of a level over its explicit threads. Pure functions of their arguments: every rank
// computes the same assignment without a message.
#ifndef GESIM_DISTRIBUTED_LEVEL_ASSIGNMENT_H_
#define GESIM_DISTRIBUTED_LEVEL_ASSIGNMENT_H_

#include <span>
#include <vector>

#include "gesim/core/routine_times.h"
#include "gesim/exec/workload.h"

namespace gesim::distributed {

// The floating-point operations of one time step of a synthetic group of `size` unknowns and
// `sparsity` percent zeros: `internal_iterations` passes of `routines` (a dense LU 2/3 n^3, a
// solve 2 n^2, a multiply 2 n^3, an add 2 n^2, an assembly one per nonzero of A and B). What
// balances the ranks: a prediction, not a measurement, so the assignment is deterministic.
double PredictedGroupWork(int size, int sparsity, std::span<const Routine> routines,
                          int internal_iterations);

// Items with costs `costs` dealt onto `bins` bins: largest first (ties: the lower index), each
// onto the least-loaded bin (ties: the lower bin). Returns each item's bin. bins >= 1.
std::vector<int> AssignBalanced(std::span<const double> costs, int bins);

// The greatest load of a bin after AssignBalanced(costs, bins): the time of one level's groups
// on `bins` threads (or ranks) when `costs` are their seconds. 0 for no items.
double Makespan(std::span<const double> costs, int bins);

// The owning rank of every group: AssignBalanced applied to each DAG level of `groups` with
// `work[g]` (PredictedGroupWork) as the cost. Throws std::invalid_argument for ranks < 1 or a
// work vector of the wrong length.
std::vector<int> AssignGroupsToRanks(const std::vector<exec::GroupNode>& groups,
                                     std::span<const double> work, int ranks);

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_LEVEL_ASSIGNMENT_H_
