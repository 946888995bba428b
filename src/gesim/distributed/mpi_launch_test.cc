#include "gesim/distributed/mpi_launch.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace gesim::distributed {
namespace {

bool Launched(const std::map<std::string, std::string>& env) {
  return StartedByMpiLauncher([&](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

TEST(MpiLaunchTest, OpenMpiAndPmixRanksAreLaunchedAPlainProcessIsNot) {
  EXPECT_FALSE(Launched({}));
  EXPECT_FALSE(Launched({{"PATH", "/usr/bin"}, {"OMPI_MCA_plm", "rsh"}}));
  EXPECT_TRUE(Launched({{"OMPI_COMM_WORLD_SIZE", "3"}}));
  EXPECT_TRUE(Launched({{"PMIX_RANK", "0"}}));
}

TEST(MpiLaunchTest, AnEmptyVariableIsNoLauncher) {
  EXPECT_FALSE(Launched({{"OMPI_COMM_WORLD_SIZE", ""}, {"PMIX_RANK", ""}}));
}

}  // namespace
}  // namespace gesim::distributed
