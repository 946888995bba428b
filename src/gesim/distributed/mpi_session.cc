#include "gesim/distributed/mpi_session.h"

#include <mpi.h>

#include "gesim/core/error.h"
#include "gesim/distributed/mpi_launch.h"

namespace gesim::distributed {

namespace {

MpiSession* current = nullptr;

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  if (StartedByMpiLauncher()) {
    int provided = MPI_THREAD_SINGLE;
    if (PMPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
      throw Error("MPI_Init_thread failed; run gesim without mpirun, or check the MPI install");
    }
    started_ = true;
    if (provided < MPI_THREAD_FUNNELED) {
      PMPI_Finalize();
      throw Error(
          "MPI gives no funneled thread support; gesim needs it to run variants on "
          "threads beside the messages");
    }
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  current = this;
}

MpiSession::~MpiSession() {
  if (current == this) current = nullptr;
  if (started_) PMPI_Finalize();
}

void MpiSession::Abort(int exit_code) const {
  if (started_) PMPI_Abort(MPI_COMM_WORLD, exit_code);
}

int MpiSession::MinOverRanks(int value) const {
  int out = value;
  if (started_) PMPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return out;
}

int MpiSession::MaxOverRanks(int value) const {
  int out = value;
  if (started_) PMPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

MpiSession* MpiSession::Current() { return current; }

}  // namespace gesim::distributed
