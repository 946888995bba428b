#include "gesim/exec/synthetic_workload.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/exec/executor.h"
#include "gesim/linalg/backend_registry.h"

namespace gesim::exec {
namespace {

synthetic::SyntheticSystem Scenario(int num_sg = 4, int dim_t = 30, int dim_sg = 20) {
  model::Model m;
  m.name = "workload";
  model::Scenario s;
  s.num_sg = num_sg;
  s.dim_t = dim_t;
  s.dim_sg = dim_sg;
  s.sparsity = 60;
  s.seed = 3;
  m.scenario = s;
  m.settings.t_end = 0.02;
  m.settings.t_incr = 0.001;
  return synthetic::SyntheticSystem::Compile(m);
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SyntheticWorkload, GroupNodesCarryTheScenariosDag) {
  const SyntheticWorkload w(Scenario());
  EXPECT_EQ(w.name(), "workload");
  EXPECT_EQ(w.step_count(), 20);
  ASSERT_EQ(w.groups().size(), 5u);
  EXPECT_EQ(w.groups()[0].name, "T");
  EXPECT_TRUE(w.groups()[0].terminal);
  EXPECT_EQ(w.groups()[0].size, 30);
  EXPECT_EQ(w.groups()[0].sparsity, 60);
  for (int g = 1; g < 5; ++g) {
    EXPECT_EQ(w.groups()[g].level, 1);
    EXPECT_EQ(w.groups()[g].size, 20);
    EXPECT_EQ(w.groups()[g].predecessors, std::vector<int>{0});
  }
}

TEST(SyntheticWorkload, PrepareChecksTheBackends) {
  SyntheticWorkload w(Scenario());
  EXPECT_THROW(w.Prepare({"dense-small"}, 1, {}), InputError);
  EXPECT_THROW(w.Prepare(std::vector<std::string>(5, "no-such-backend"), 1, {}),
               linalg::UnknownBackendError);
  EXPECT_THROW(w.Initialise(), std::logic_error);
  w.Prepare(std::vector<std::string>(5, "dense-small"), 1, {});
  EXPECT_EQ(w.solver_names(), std::vector<std::string>(5, "dense-small"));
}

// The case: a signal while the matrices are generated ends the run as cancelled, as one
// during the steps does, with no step done and nothing left allocated.
TEST(SyntheticWorkload, ACancelDuringTheSetUpEndsTheRunAsCancelled) {
  // Generating and warming up these groups takes a few hundred milliseconds at least.
  SyntheticWorkload w(Scenario(6, 1000, 800));
  std::atomic<bool> cancel{false};
  ExecutionOptions o;
  o.configuration.backend = "dense-small";
  o.cancel = &cancel;
  // The flag comes from another thread while the workload generates its matrices.
  std::thread signal([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    cancel.store(true);
  });
  const auto start = std::chrono::steady_clock::now();
  const ExecutionResult r = Execute(w, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  signal.join();
  EXPECT_TRUE(r.cancelled);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.steps, 0);
  EXPECT_LT(seconds, 1.5);
  // A flag set before the run: nothing is generated.
  SyntheticWorkload again(Scenario());
  const ExecutionResult before = Execute(again, o);
  EXPECT_TRUE(before.cancelled);
  EXPECT_EQ(before.steps, 0);
  EXPECT_TRUE(again.State().empty());
  // And unset, the run runs.
  cancel.store(false);
  EXPECT_EQ(Execute(again, o).steps, 20);
}

TEST(SyntheticWorkload, StepsThroughTheInterfaceAsTheRunItselfDoes) {
  const synthetic::SyntheticSystem system = Scenario();
  SyntheticWorkload w(system);
  std::vector<std::string> backends(5, "dense-small");
  if (linalg::BackendRegistry::Instance().Find("sparse-klu")) backends[2] = "sparse-klu";
  w.Prepare(backends, 1, {});
  ASSERT_TRUE(w.Initialise());
  RoutineTimes times;
  for (int s = 0; s < 3; ++s) {
    w.BeginStep();
    for (int g = 0; g < 5; ++g) ASSERT_TRUE(w.SolveGroup(g, &times)) << w.FailureMessage();
    ASSERT_TRUE(w.EndStep());
  }
  EXPECT_EQ(times.calls[static_cast<int>(Routine::kMultiply)], 15);

  synthetic::SyntheticRun run(
      system,
      [&](const synthetic::SyntheticGroup& g, const linalg::SparsityPattern&) {
        return linalg::BackendRegistry::Instance().Create(g.name == "SG2" ? backends[2]
                                                                          : "dense-small");
      },
      1);
  run.Initialise();
  for (int s = 0; s < 3; ++s) {
    run.BeginStep();
    for (int g = 0; g < 5; ++g) ASSERT_TRUE(run.RunGroup(g, nullptr));
  }
  EXPECT_TRUE(SameBits(w.State(), run.State()));
  EXPECT_EQ(w.FailureMessage(), "");
}

// E explicit x I implicit threads: the terminal group (185 x 185, above the size where the
// product and the add split their work) uses the implicit threads, the four structural groups
// run concurrently. Three steps only: a nested region costs milliseconds on a loaded machine.
TEST(SyntheticWorkload, TheExecutorGivesTheSameStateForEveryThreadConfiguration) {
  std::vector<double> reference;
  for (auto [e, i] : std::vector<std::pair<int, int>>{{1, 1}, {2, 1}, {1, 2}, {2, 2}}) {
    SCOPED_TRACE("E=" + std::to_string(e) + " I=" + std::to_string(i));
    SyntheticWorkload w(Scenario(4, 185, 20));
    ExecutionOptions options;
    options.configuration.explicit_threads = e;
    options.configuration.implicit_threads = i;
    options.configuration.backend = "dense-small";
    options.allow_oversubscription = true;  // the test machine may have fewer cores
    options.steps = 3;
    const ExecutionResult result = Execute(w, options);
    ASSERT_TRUE(result.ok) << result.failure;
    EXPECT_EQ(result.steps, 3);
    ASSERT_EQ(result.group_times.size(), 5u);
    EXPECT_EQ(result.group_times[3].calls[static_cast<int>(Routine::kFactorisation)], 3);
    EXPECT_EQ(result.group_times[0].calls[static_cast<int>(Routine::kMultiply)], 3);
    if (reference.empty()) {
      reference = w.State();
    } else {
      EXPECT_TRUE(SameBits(reference, w.State()));
    }
  }
}

// Groups of 30 and 20 unknowns: the terminal is calibrated, the others (n <= 24) are small; what
// ran is reported per group, and the results are those of the backends chosen.
TEST(SyntheticWorkload, ReportsWhatTheAutoBackendChose) {
  const synthetic::SyntheticSystem system = Scenario(2, 30, 20);
  SyntheticWorkload w(system);
  ExecutionOptions o;
  o.configuration.backend = "auto";
  const ExecutionResult r = Execute(w, o);
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.chosen_backends.size(), 3u);
  EXPECT_EQ(r.backends, std::vector<std::string>(3, "auto"));
  for (const auto& name : r.chosen_backends) {
    EXPECT_NE(linalg::BackendRegistry::Instance().Find(name), nullptr) << name;
    EXPECT_NE(name, "auto");
  }
  EXPECT_EQ(r.chosen_backends[1], "dense-small");
  EXPECT_EQ(r.chosen_backends[2], "dense-small");

  std::string spec = r.chosen_backends[0];  // the same backends by name: the same results
  spec += ",SG1=dense-small,SG2=dense-small";
  SyntheticWorkload by_name(system);
  o.configuration.backend = spec;
  ASSERT_TRUE(Execute(by_name, o).ok);
  EXPECT_TRUE(SameBits(w.State(), by_name.State()));
}

}  // namespace
}  // namespace gesim::exec

namespace gesim::exec {
namespace {

// What distributed levels send: each group's last solution, n values, none before Prepare; two
// runs of one scenario on different thread counts give the same bits.
TEST(SyntheticWorkload, SolutionIsTheGroupsLastXAndTheSameOnAnyThreadCount) {
  SyntheticWorkload one(Scenario());
  EXPECT_TRUE(one.Solution(0).empty());
  ExecutionOptions options;
  options.configuration.backend = "dense-small";
  ASSERT_TRUE(Execute(one, options).ok);
  SyntheticWorkload two(Scenario());
  options.configuration.explicit_threads = 2;
  options.allow_oversubscription = true;
  ASSERT_TRUE(Execute(two, options).ok);
  for (int g = 0; g < 5; ++g) {
    const std::span<const double> x = one.Solution(g);
    ASSERT_EQ(x.size(), static_cast<std::size_t>(one.groups()[g].size)) << g;
    double largest = 0.0;
    for (double v : x) largest = std::max(largest, std::abs(v));
    EXPECT_GT(largest, 0.0) << g;  // solved, not the zeros of Reset
    const std::span<const double> y = two.Solution(g);
    ASSERT_EQ(y.size(), x.size());
    EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << g;
  }
}

}  // namespace
}  // namespace gesim::exec
