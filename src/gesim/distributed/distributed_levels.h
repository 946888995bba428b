// A synthetic scenario's levels spread over the ranks of an MPI job (docs/scaling.md,
// "Distributed levels"): three levels of parallelism. Each rank owns groups of every DAG level
// (level_assignment.h, balanced by predicted work) and solves them with its explicit threads,
// each library call with its implicit threads; after each level the owners send each solved
// group's solution x to the ranks owning its successors (point-to-point, PMPI_Isend/Irecv, the
// buffers made before the first step); after each step one all-reduce agrees on failure and
// cancel. Rank 0 gathers every group's checksum and timings at the end, so its summary.json
// equals a one-rank run's to the last bit of every checksum.
//
// Before the steps each rank times one step of each of its groups, the ranks measure their
// interconnect (interconnect.h), and level_cost_model.h predicts one step on one rank against
// all of them. When the gain is below kMinimumGain the run does not pay: rank 0 runs it alone
// (exec::Execute, as without mpirun) unless the policy is kAlways. Either way the run's
// "distribution" object in summary.json and its note say what was predicted and done.
//
// The synthetic workload's groups do not read their predecessors' results (every matrix is a
// function of seed, group and step), so the vectors are sent to cost what a mechanism's
// coordinates would, not to change a number. Every rank generates every group's matrices:
// memory is not divided by the ranks.
#ifndef GESIM_DISTRIBUTED_DISTRIBUTED_LEVELS_H_
#define GESIM_DISTRIBUTED_DISTRIBUTED_LEVELS_H_

#include "gesim/distributed/mpi_session.h"
#include "gesim/exec/executor.h"
#include "gesim/run/simple_run.h"

namespace gesim::distributed {

enum class LevelsPolicy {
  kWhenItPays,  // distribute when the predicted gain is at least kMinimumGain
  kAlways,      // distribute whatever the prediction says (measurements, tests)
};

// Runs `workload` (an exec::SyntheticWorkload) as above; every rank calls it at the same point
// from the session's thread, with the same options. Ranks other than 0 return checksums and
// timings of their own groups only (they write nothing). Throws ArgumentError for a workload that
// is not synthetic, GPUs in the configuration, or what exec::Execute refuses.
run::SyntheticExecution ExecuteDistributedLevels(MpiSession& session, exec::Workload& workload,
                                                 const exec::ExecutionOptions& options,
                                                 LevelsPolicy policy);

// The executor a simple run takes (run::RunObserver::synthetic_executor).
run::SyntheticExecutor DistributedLevelsExecutor(MpiSession& session, LevelsPolicy policy);

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_DISTRIBUTED_LEVELS_H_
