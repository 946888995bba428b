#include "gesim/tuning/configuration_space.h"

#include <gtest/gtest.h>

#include <set>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::tuning {
namespace {

SpaceContext TwoCores() {
  SpaceContext c;
  c.logical_cores = 2;
  c.cpu_backends = {"dense-small", "dense-blis", "sparse-klu"};
  c.thread_control_backends = {"dense-blis"};
  return c;
}

TEST(ConfigurationSpace, AllPairsKeepEveryProductWithinTheMaximum) {
  for (int max = 1; max <= 12; ++max) {
    const auto pairs = AllThreadPairs(max);
    std::set<std::pair<int, int>> seen(pairs.begin(), pairs.end());
    EXPECT_EQ(seen.size(), pairs.size());
    // Count independently: sum over E of floor(max / E).
    std::size_t expected = 0;
    for (int e = 1; e <= max; ++e) expected += static_cast<std::size_t>(max / e);
    EXPECT_EQ(pairs.size(), expected) << max;
    for (const auto& [e, i] : pairs) EXPECT_LE(e * i, max);
  }
  EXPECT_EQ(AllThreadPairs(2), (std::vector<std::pair<int, int>>{{1, 1}, {1, 2}, {2, 1}}));
}

TEST(ConfigurationSpace, DefaultsToEveryCpuBackendOnTheMachinesCores) {
  model::Scripts scripts;  // maxThreads 0: the cores; every pair; gpus {0}; every backend
  const ConfigurationSpace space = EnumerateConfigurations(scripts, TwoCores());
  EXPECT_EQ(space.max_threads, 2);
  // dense-small and sparse-klu at (1,1), (2,1); dense-blis also at (1,2).
  ASSERT_EQ(space.configurations.size(), 7u);
  std::set<std::string> backends;
  for (const auto& c : space.configurations) {
    EXPECT_LE(c.explicit_threads * c.implicit_threads, 2);
    EXPECT_EQ(c.gpus, 0);
    backends.insert(c.backend);
    if (c.implicit_threads > 1) {
      EXPECT_EQ(c.backend, "dense-blis");
    }
  }
  EXPECT_EQ(backends.size(), 3u);
  EXPECT_EQ(space.notes.size(), 2u);  // I > 1 left out for dense-small and sparse-klu
}

TEST(ConfigurationSpace, ListedPairsAboveTheMaximumAreLeftOutWithANote) {
  model::Scripts scripts;
  scripts.max_threads = 4;
  scripts.threads = {{1, 4}, {2, 2}, {4, 2}, {2, 2}, {3, 1}};
  scripts.backends = {"dense-blis", "terminal=dense-small,structural=dense-blis"};
  const ConfigurationSpace space = EnumerateConfigurations(scripts, TwoCores());
  EXPECT_EQ(space.thread_pairs, (std::vector<std::pair<int, int>>{{1, 4}, {2, 2}, {3, 1}}));
  EXPECT_EQ(space.configurations.size(), 6u);  // 3 pairs x 2 backends, duplicates once
  ASSERT_FALSE(space.notes.empty());
  EXPECT_NE(space.notes.front().find("E=4 I=2: above maxThreads 4"), std::string::npos);
}

// --threads 65536x1 in a sweep, or a machine with more cores than the limit: no pair above
// model::kMaxThreads reaches the executor, and 65536 x 65536 does not overflow to a small count.
TEST(ConfigurationSpace, NoPairExceedsTheThreadLimit) {
  SpaceContext huge = TwoCores();
  huge.logical_cores = 4096;
  model::Scripts scripts;
  scripts.threads = {{65536, 1}, {65536, 65536}, {1024, 1}, {2048, 1}};
  scripts.backends = {"dense-small"};
  const ConfigurationSpace space = EnumerateConfigurations(scripts, huge);
  EXPECT_EQ(space.max_threads, model::kMaxThreads);
  EXPECT_EQ(space.thread_pairs, (std::vector<std::pair<int, int>>{{1024, 1}}));
  EXPECT_EQ(space.notes.size(), 3u);
  scripts.max_threads = 0;
  scripts.threads.clear();
  for (const auto& [e, i] : EnumerateConfigurations(scripts, huge).thread_pairs) {
    EXPECT_LE(e * i, model::kMaxThreads);
  }
}

TEST(ConfigurationSpace, GpuCountsNeedGpusAndOneExplicitThreadEach) {
  SpaceContext context = TwoCores();
  model::Scripts scripts;
  scripts.gpus = {0, 1};
  ConfigurationSpace space = EnumerateConfigurations(scripts, context);
  for (const auto& c : space.configurations) EXPECT_EQ(c.gpus, 0);
  ASSERT_FALSE(space.notes.empty());
  EXPECT_NE(space.notes.front().find("gpus=1: this machine has 0 GPU(s)"), std::string::npos);

  context.gpus_present = 1;
  context.gpu_backends = {"gpu-dense"};
  space = EnumerateConfigurations(scripts, context);
  int gpu = 0;
  for (const auto& c : space.configurations) {
    if (c.gpus == 0) continue;
    ++gpu;
    EXPECT_EQ(c.backend, "gpu-dense");
    EXPECT_GE(c.explicit_threads, 1);
  }
  EXPECT_EQ(gpu, 2);  // (1,1) and (2,1); gpu-dense has no thread control
}

TEST(ConfigurationSpace, NothingLeftIsAArgumentError) {
  model::Scripts scripts;
  scripts.max_threads = 1;
  scripts.threads = {{2, 1}};
  EXPECT_THROW(EnumerateConfigurations(scripts, TwoCores()), ArgumentError);
}

TEST(ConfigurationSpace, BackendNamesOfAChoice) {
  EXPECT_EQ(BackendNames("dense-blis"), std::vector<std::string>{"dense-blis"});
  EXPECT_EQ(BackendNames("terminal=dense-small,structural=sparse-klu,leg1=dense-small"),
            (std::vector<std::string>{"dense-small", "sparse-klu"}));
}

}  // namespace
}  // namespace gesim::tuning
