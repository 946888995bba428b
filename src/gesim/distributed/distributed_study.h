// A design study (run/design_study.h) over the ranks of an MPI job (docs/scaling.md). Rank 0
// hands out variant indices one at a time as ranks ask (dynamic assignment: a slow rank takes
// fewer), runs variants itself on one thread beside the messages, gathers the rows (sent as
// study_row_message.h) and alone writes DIR/study.csv and DIR/study.json: the same bytes as the
// serial RunStudy. A variant's results folder (DIR/variants/K with trajectories, otherwise
// DIR/.running/K while it runs) is written by the rank that ran it, through the atomic writers:
// DIR must be one folder every rank sees (one machine, or a shared file system).
//
// Cancellation (options.cancel, Ctrl-C or SIGTERM on rank 0): no new variant is handed out, the
// variants under way finish, every rank stops and no table is written. A rank whose own cancel
// flag is set stops its variant and the study stops likewise.
#ifndef GESIM_DISTRIBUTED_DISTRIBUTED_STUDY_H_
#define GESIM_DISTRIBUTED_DISTRIBUTED_STUDY_H_

#include "gesim/distributed/mpi_session.h"
#include "gesim/run/design_study.h"

namespace gesim::distributed {

// Every rank of `session` calls it with the same study (prepared from the same file and spec)
// and options. On rank 0 it returns what RunStudy returns (options.on_variant is called there,
// one row at a time); on the other ranks an empty outcome: only rank 0's means anything. Each
// rank runs one variant at a time (options.threads is for RunStudy), with rank 0's
// study.backends() (broadcast first: auto's resolution may differ between ranks). With one rank it
// is RunStudy. Throws on rank 0 what RunStudy throws, and gesim::Error naming the rank for a
// variant that threw on another rank (after every rank stopped). Marks the session's peers
// released once every rank was told to stop.
run::StudyOutcome RunStudyOverRanks(MpiSession& session, const run::DesignStudy& study,
                                    const run::StudyOptions& options);

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_DISTRIBUTED_STUDY_H_
