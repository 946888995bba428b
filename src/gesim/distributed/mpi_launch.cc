#include "gesim/distributed/mpi_launch.h"

#include <cstdlib>

namespace gesim::distributed {

bool StartedByMpiLauncher(const std::function<const char*(const char*)>& getenv) {
  // An empty value is what a shell leaves after `export OMPI_COMM_WORLD_SIZE=`: no launcher.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK"}) {
    const char* value = getenv(name);
    if (value != nullptr && *value != '\0') return true;
  }
  return false;
}

bool StartedByMpiLauncher() {
  return StartedByMpiLauncher([](const char* name) { return std::getenv(name); });
}

}  // namespace gesim::distributed
