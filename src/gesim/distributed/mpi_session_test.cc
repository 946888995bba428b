#include "gesim/distributed/mpi_session.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdlib>

namespace gesim::distributed {
namespace {

// A plain process (ctest does not start this test under mpirun) is a session of one rank that
// never initialised MPI: the promise that a plain `gesim` never calls MPI_Init.
TEST(MpiSessionTest, WithoutALauncherMpiIsNeverInitialised) {
  if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr) {
    GTEST_SKIP() << "started under an MPI launcher; this test is for a plain process";
  }
  int argc = 0;
  char** argv = nullptr;
  {
    const MpiSession session(&argc, &argv);
    EXPECT_FALSE(session.started());
    EXPECT_EQ(session.rank(), 0);
    EXPECT_EQ(session.size(), 1);
    EXPECT_FALSE(session.distributed());
    EXPECT_EQ(MpiSession::Current(), &session);
    EXPECT_EQ(session.MinOverRanks(7), 7);  // one rank: the value itself
    EXPECT_EQ(session.MaxOverRanks(-3), -3);
    session.Abort(1);  // a no-op without MPI: the test goes on
  }
  EXPECT_EQ(MpiSession::Current(), nullptr);
  int initialised = 1;
  PMPI_Initialized(&initialised);
  EXPECT_EQ(initialised, 0);
}

}  // namespace
}  // namespace gesim::distributed
