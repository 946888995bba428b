#include "gesim/distributed/interconnect.h"

#include <mpi.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace gesim::distributed {

namespace {

constexpr int kTagPing = 11;

// The median of `rounds` round trips of `bytes` between ranks 0 and 1, in seconds (rank 1: 0,
// it only answers). The median, not the fastest: a step waits for the typical message, and on
// a shared machine that includes the time a rank waits to be scheduled.
double MedianRoundTrip(int rank, int bytes, int rounds) {
  std::vector<char> buffer(static_cast<std::size_t>(bytes), 0);
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(rounds));
  for (int i = 0; i < rounds; ++i) {
    if (rank == 0) {
      const double start = PMPI_Wtime();
      PMPI_Send(buffer.data(), bytes, MPI_BYTE, 1, kTagPing, MPI_COMM_WORLD);
      PMPI_Recv(buffer.data(), bytes, MPI_BYTE, 1, kTagPing, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      times.push_back(PMPI_Wtime() - start);
    } else {
      PMPI_Recv(buffer.data(), bytes, MPI_BYTE, 0, kTagPing, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      PMPI_Send(buffer.data(), bytes, MPI_BYTE, 0, kTagPing, MPI_COMM_WORLD);
    }
  }
  if (rank != 0 || times.empty()) return 0.0;
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  return times[times.size() / 2];
}

}  // namespace

Interconnect MeasureInterconnect(const MpiSession& session) {
  Interconnect out;
  out.bandwidth_bytes_per_s = std::numeric_limits<double>::infinity();
  if (!session.started() || session.size() < 2) return out;
  double measured[2] = {0.0, 0.0};
  const int rank = session.rank();
  if (rank <= 1) {
    constexpr int kLarge = 1 << 20;
    MedianRoundTrip(rank, 8, 5);  // the first messages set up the connection: not counted
    const double small = MedianRoundTrip(rank, 8, 201);
    MedianRoundTrip(rank, kLarge, 2);
    const double large = MedianRoundTrip(rank, kLarge, 21);
    if (rank == 0) {
      measured[0] = small / 2.0;
      const double transfer = std::max(large / 2.0 - measured[0], 1e-12);
      measured[1] = kLarge / transfer;
    }
  }
  PMPI_Bcast(measured, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  out.latency_s = measured[0];
  out.bandwidth_bytes_per_s = measured[1];
  return out;
}

}  // namespace gesim::distributed
