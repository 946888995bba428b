// The interconnect between the ranks of this MPI job, measured: a ping-pong between rank 0 and
// rank 1 of a small message (the latency: half a round trip of 8 bytes) and of a large one (the
// bandwidth: 1 MiB over half a round trip, less the latency), each the median of many round
// trips: what a step typically waits, a descheduled rank on a shared machine included. What
// level_cost_model.h predicts with.
#ifndef GESIM_DISTRIBUTED_INTERCONNECT_H_
#define GESIM_DISTRIBUTED_INTERCONNECT_H_

#include "gesim/distributed/level_cost_model.h"
#include "gesim/distributed/mpi_session.h"

namespace gesim::distributed {

// Every rank calls it at the same point, from the session's thread; ranks other than 0 and 1
// wait for the result. Every rank returns rank 0's measurement. Without MPI or with one rank:
// a latency of 0 and an infinite bandwidth (nothing is sent).
Interconnect MeasureInterconnect(const MpiSession& session);

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_INTERCONNECT_H_
