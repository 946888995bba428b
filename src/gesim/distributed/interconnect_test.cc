// The measurement itself needs two ranks: tests/cli_mpi_levels_test.cc runs it under mpirun and
// checks the latency and bandwidth it records. Here: a process without MPI measures nothing.
#include "gesim/distributed/interconnect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace gesim::distributed {
namespace {

TEST(MeasureInterconnect, OneRankWithoutMpiSendsNothingAndCostsNothing) {
  if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr) {
    GTEST_SKIP() << "started under an MPI launcher; this test is for a plain process";
  }
  int argc = 1;
  char name[] = "interconnect_test";
  char* args[] = {name, nullptr};
  char** argv = args;
  const MpiSession session(&argc, &argv);  // not under mpirun: MPI is not started
  ASSERT_FALSE(session.started());
  const Interconnect net = MeasureInterconnect(session);
  EXPECT_EQ(net.latency_s, 0.0);
  EXPECT_TRUE(std::isinf(net.bandwidth_bytes_per_s));
  EXPECT_EQ(net.MessageSeconds(1e9), 0.0);
}

}  // namespace
}  // namespace gesim::distributed
