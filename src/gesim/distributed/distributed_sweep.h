// The normal and training sweeps (run/run.h's modes) over the ranks of an MPI job
// (docs/scaling.md). Rank 0 hands out the sweep's jobs one at a time as ranks ask (dynamic
// assignment: a slow rank takes fewer) and runs jobs itself on one thread beside the messages;
// each job runs and is timed on the rank that took it, and its run record or training samples
// come back to rank 0 in a report carrying that rank's machine fingerprint
// (sweep_report_message.h). Rank 0 alone opens and writes the database, one transaction per
// finished run or job as ExecuteRun does, each under the machine that timed it (one connection
// per machine: store::Database records its own machine's rows).
//
// Resume: the jobs are the single-process sweep's (tuning::PlanNormalSweep, PlanTraining) and a
// job stored already, by any machine of the job, is skipped as RunNormalSweep and RunTraining
// skip it (Database::HasRun, HasTrainingJob). A sweep killed on any rank loses only the jobs
// under way (never stored), so the same command resumes it with nothing lost or duplicated.
//
// Every rank must plan the same jobs (the same model, command and configuration space): a rank
// whose plan differs (another machine's thread limit, say) is refused before any job runs.
#ifndef GESIM_DISTRIBUTED_DISTRIBUTED_SWEEP_H_
#define GESIM_DISTRIBUTED_DISTRIBUTED_SWEEP_H_

#include "gesim/distributed/mpi_session.h"
#include "gesim/run/run.h"

namespace gesim::distributed {

// Every rank of `session` calls it with the same model and prepared run (mode normal or
// training) and its own observer (its cancel flag; the callbacks are called on rank 0 only, on
// the calling thread). Rank 0 returns what ExecuteRun returns, except that skipped jobs are
// reported first and the others as they finish; another rank returns an outcome with only `mode`
// and `ok` set. With one rank it is ExecuteRun. Throws on rank 0 what ExecuteRun throws, and
// gesim::Error naming the rank for a job that threw on another rank or a rank whose plan
// differs (after every rank stopped). Marks the session's peers released once every rank was
// told to stop.
run::RunOutcome ExecuteRunOverRanks(MpiSession& session, const tuning::RunnableModel& model,
                                    const run::PreparedRun& run, const run::RunObserver& observer);

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_DISTRIBUTED_SWEEP_H_
