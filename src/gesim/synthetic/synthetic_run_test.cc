#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <string>
#include <vector>

#include "gesim/linalg/backend_registry.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::synthetic {
namespace {

model::Model Scenario(int num_sg, int dim_t, int dim_sg, int sparsity, Pattern pattern) {
  model::Model m;
  m.name = "run";
  model::Scenario s;
  s.num_sg = num_sg;
  s.dim_t = dim_t;
  s.dim_sg = dim_sg;
  s.sparsity = sparsity;
  s.pattern = pattern;
  s.seed = 7;
  m.scenario = s;
  m.settings.t_end = 0.01;
  m.settings.t_incr = 0.001;
  return m;
}

SolverFactory Backend(const std::string& name) {
  return [name](const SyntheticGroup&, const linalg::SparsityPattern&) {
    return linalg::BackendRegistry::Instance().Create(name);
  };
}

// The group order within each level: as listed, reversed, or from OpenMP threads.
enum class Order { kListed, kReversed, kParallel };

std::vector<double> RunSteps(const SyntheticSystem& system, const SolverFactory& solvers,
                             int threads, Order order, int steps) {
  SyntheticRun run(system, solvers, threads);
  run.Initialise();
  const int groups = static_cast<int>(system.groups().size());
  for (int s = 0; s < steps; ++s) {
    run.BeginStep();
    EXPECT_TRUE(run.RunGroup(0, nullptr)) << run.FailureMessage();  // the terminal first
    if (order == Order::kParallel) {
#pragma omp parallel for num_threads(2) schedule(dynamic)
      for (int g = 1; g < groups; ++g) EXPECT_TRUE(run.RunGroup(g, nullptr));
    } else {
      for (int k = 1; k < groups; ++k) {
        const int g = order == Order::kListed ? k : groups - k;
        EXPECT_TRUE(run.RunGroup(g, nullptr)) << run.FailureMessage();
      }
    }
  }
  EXPECT_EQ(run.step(), steps);
  return run.State();
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SyntheticRun, StateIsTheSameForEveryGroupOrder) {
  std::vector<std::string> backends = {"dense-small"};
  for (const char* other : {"dense-blis", "sparse-klu", "dense-lapack"}) {
    if (linalg::BackendRegistry::Instance().Find(other)) backends.push_back(other);
  }
  for (const std::string& backend : backends) {
    for (Pattern pattern : {Pattern::kRandom, Pattern::kBlock}) {
      SCOPED_TRACE(backend + " " + ToString(pattern));
      const SyntheticSystem system = SyntheticSystem::Compile(Scenario(4, 60, 30, 60, pattern));
      const std::vector<double> reference =
          RunSteps(system, Backend(backend), 1, Order::kListed, 4);
      ASSERT_EQ(reference.size(), 5u);
      EXPECT_TRUE(SameBits(reference, RunSteps(system, Backend(backend), 1, Order::kReversed, 4)));
      EXPECT_TRUE(SameBits(reference, RunSteps(system, Backend(backend), 1, Order::kParallel, 4)));
      // Fewer steps give another state (the state does follow the run).
      EXPECT_FALSE(SameBits(reference, RunSteps(system, Backend(backend), 1, Order::kListed, 3)));
    }
  }
}

// Implicit threads change how multiply, add and (dense-blis) the factorisation split their
// work, never the result. The terminal group is 185 x 185: above kParallelAddEntries, and large
// enough for BLIS to split the product. Few runs: a nested region on a loaded two-core machine
// costs milliseconds.
TEST(SyntheticRun, StateIsTheSameForEveryImplicitThreadCount) {
  std::vector<std::string> backends = {"dense-small"};
  if (linalg::BackendRegistry::Instance().Find("dense-blis")) backends.push_back("dense-blis");
  for (const std::string& backend : backends) {
    SCOPED_TRACE(backend);
    const SyntheticSystem system =
        SyntheticSystem::Compile(Scenario(3, 185, 20, 60, Pattern::kRandom));
    const std::vector<double> reference = RunSteps(system, Backend(backend), 1, Order::kListed, 2);
    EXPECT_TRUE(SameBits(reference, RunSteps(system, Backend(backend), 2, Order::kListed, 2)));
    EXPECT_TRUE(SameBits(reference, RunSteps(system, Backend(backend), 2, Order::kParallel, 2)));
  }
}

TEST(SyntheticRun, InitialiseStartsAgainFromTheSameState) {
  model::Model m = Scenario(2, 20, 25, 70, Pattern::kBanded);
  m.scenario->routines = {"add"};  // C accumulates over the steps
  const SyntheticSystem system = SyntheticSystem::Compile(m);
  SyntheticRun run(system, Backend("dense-small"), 1);
  std::vector<std::vector<double>> states;
  for (int pass = 0; pass < 2; ++pass) {
    run.Initialise();
    EXPECT_EQ(run.step(), 0);
    for (int s = 0; s < 5; ++s) {
      run.BeginStep();
      for (int g = 0; g < 3; ++g) ASSERT_TRUE(run.RunGroup(g, nullptr));
    }
    states.push_back(run.State());
  }
  EXPECT_TRUE(SameBits(states[0], states[1]));
}

TEST(SyntheticRun, TheSeedChangesEveryGroupsNumbers) {
  model::Model m = Scenario(3, 12, 15, 70, Pattern::kRandom);
  const SyntheticSystem a = SyntheticSystem::Compile(m);
  m.scenario->seed = 8;
  const SyntheticSystem b = SyntheticSystem::Compile(m);
  const std::vector<double> sa = RunSteps(a, Backend("dense-small"), 1, Order::kListed, 2);
  const std::vector<double> sb = RunSteps(b, Backend("dense-small"), 1, Order::kListed, 2);
  for (size_t g = 0; g < sa.size(); ++g) EXPECT_NE(sa[g], sb[g]) << g;
}

TEST(SyntheticRun, RunsNIntIterIterationsOfEachRoutinePerStep) {
  model::Model m = Scenario(2, 12, 15, 70, Pattern::kRandom);
  m.scenario->n_int_iter = 3;
  m.scenario->routines = {"solve", "add", "add"};
  const SyntheticSystem system = SyntheticSystem::Compile(m);
  SyntheticRun run(system, Backend("dense-small"), 1);
  run.Initialise();
  RoutineTimes times;
  for (int s = 0; s < 4; ++s) {
    run.BeginStep();
    ASSERT_TRUE(run.RunGroup(1, &times));
  }
  EXPECT_EQ(times.calls[static_cast<int>(Routine::kAssembly)], 12);
  EXPECT_EQ(times.calls[static_cast<int>(Routine::kFactorisation)], 12);
  EXPECT_EQ(times.calls[static_cast<int>(Routine::kSolve)], 12);
  EXPECT_EQ(times.calls[static_cast<int>(Routine::kMultiply)], 0);
  EXPECT_EQ(times.calls[static_cast<int>(Routine::kAdd)], 24);
}

TEST(SyntheticRun, TheFactoryGetsEachGroupAndItsPattern) {
  const SyntheticSystem system =
      SyntheticSystem::Compile(Scenario(2, 12, 15, 70, Pattern::kBanded));
  std::vector<std::string> seen;
  SyntheticRun run(
      system,
      [&](const SyntheticGroup& g, const linalg::SparsityPattern& p) {
        seen.push_back(g.name + ":" + std::to_string(p.rows) + ":" + std::to_string(p.nonzeros()));
        return linalg::BackendRegistry::Instance().Create("dense-small");
      },
      1);
  EXPECT_EQ(seen, (std::vector<std::string>{"T:12:43", "SG1:15:68", "SG2:15:68"}));
}

// Ctrl-C while a large scenario's matrices were generated was ignored for 30-80 s: the set-up
// polls the cancel flag between groups and inside each group's generation.
TEST(SyntheticRun, ACancelDuringTheSetUpStopsBeforeTheNextGroup) {
  const SyntheticSystem system =
      SyntheticSystem::Compile(Scenario(5, 12, 15, 70, Pattern::kRandom));
  std::atomic<bool> cancel{false};
  int built = 0;
  const SolverFactory cancel_at_the_third = [&](const SyntheticGroup&,
                                                const linalg::SparsityPattern&) {
    if (++built == 3) cancel.store(true);  // as the signal handler would, mid-way
    return linalg::BackendRegistry::Instance().Create("dense-small");
  };
  EXPECT_THROW(SyntheticRun(system, cancel_at_the_third, 1, &cancel), SetupCancelled);
  EXPECT_EQ(built, 3);  // the fourth group's matrices were never generated
  // Unset, the flag changes nothing.
  cancel.store(false);
  built = -100;
  SyntheticRun run(system, cancel_at_the_third, 1, &cancel);
  EXPECT_EQ(built, -94);
}

TEST(SyntheticRun, EveryPieceOfTheSetUpHonoursASetFlag) {
  std::atomic<bool> cancel{true};
  for (Pattern p : {Pattern::kRandom, Pattern::kBanded, Pattern::kBlock}) {
    EXPECT_THROW(MakePattern(200, 70, p, 1, &cancel), SetupCancelled) << ToString(p);
    EXPECT_EQ(MakePattern(20, 70, p, 1).cols, 20);  // no flag: as before
  }
  EXPECT_THROW(
      GroupKernel(50, 70, Pattern::kRandom, 1,
                  linalg::BackendRegistry::Instance().Create("dense-small"), 1, true, &cancel),
      SetupCancelled);
}

// A solver whose factorisation fails at step 3, to see the failure reported.
class FailingSolver : public linalg::LinearSolver {
 public:
  std::string name() const override { return "failing"; }
  void Analyse(const linalg::SparsityPattern&) override {}
  // The first call is Initialise's untimed warm-up pass; the fourth is step 3's.
  void Factorise(std::span<const double>) override {
    if (++calls_ == 4) throw linalg::SingularMatrixError(2, 0.0);
  }
  void Solve(std::span<double>, int) const override {}
  int DeterminantSign() const override { return 1; }

 private:
  int calls_ = 0;
};

TEST(SyntheticRun, AFailingRoutineNamesTheGroupTimeAndStep) {
  const SyntheticSystem system =
      SyntheticSystem::Compile(Scenario(2, 12, 15, 70, Pattern::kRandom));
  SyntheticRun run(
      system,
      [](const SyntheticGroup& g,
         const linalg::SparsityPattern&) -> std::unique_ptr<linalg::LinearSolver> {
        if (g.name == "SG2") return std::make_unique<FailingSolver>();
        return linalg::BackendRegistry::Instance().Create("dense-small");
      },
      1);
  run.Initialise();
  bool ok = true;
  for (int s = 0; s < 4 && ok; ++s) {
    run.BeginStep();
    for (int g = 0; g < 3; ++g) ok = run.RunGroup(g, nullptr) && ok;
  }
  EXPECT_FALSE(ok);
  EXPECT_EQ(run.step(), 3);
  const std::string message = run.FailureMessage();
  EXPECT_EQ(message.rfind("group 'SG2' at t = 0.003 (step 3): ", 0), 0u) << message;
  run.Initialise();
  EXPECT_EQ(run.FailureMessage(), "");
}

}  // namespace
}  // namespace gesim::synthetic
