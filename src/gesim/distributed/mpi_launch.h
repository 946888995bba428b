// Whether this process was started by an MPI launcher (mpirun, mpiexec, srun with PMIx): only
// then does gesim call MPI_Init, so that a plain `gesim` never touches MPI (no launcher daemons,
// no network probes, the same start-up as a build without MPI). Read from the environment the
// launcher gives each rank: Open MPI's OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK.
#ifndef GESIM_DISTRIBUTED_MPI_LAUNCH_H_
#define GESIM_DISTRIBUTED_MPI_LAUNCH_H_

#include <functional>

namespace gesim::distributed {

// `getenv` is the environment to read (std::getenv for this process).
bool StartedByMpiLauncher(const std::function<const char*(const char*)>& getenv);

// This process's environment.
bool StartedByMpiLauncher();

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_MPI_LAUNCH_H_
