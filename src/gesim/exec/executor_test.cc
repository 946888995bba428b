#include "gesim/exec/executor.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/devices.h"
#include "gesim/exec/mechanism_workload.h"
#include "gesim/exec/schedule.h"
#include "gesim/kinematics/test_models.h"
#include "gesim/linalg/auto_solver.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"

namespace gesim::exec {
namespace {

bool Registered(const std::string& backend) {
  return linalg::BackendRegistry::Instance().Find(backend) != nullptr;
}

// Every backend named in `spec` ("terminal=dense-lapack,structural=dense-small") is built.
bool Available(const std::string& spec) {
  std::stringstream in(spec);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    const std::size_t eq = entry.find('=');
    if (!Registered(eq == std::string::npos ? entry : entry.substr(eq + 1))) return false;
  }
  return true;
}

// The serial reference: Simulation::Step() in a loop with the same backends, I = 1.
std::vector<double> SerialState(const kinematics::System& system, const std::string& spec,
                                int steps) {
  kinematics::Simulation sim(system, BackendChoice::Parse({spec}).Factory());
  EXPECT_TRUE(sim.Initialise().ok());
  for (int k = 0; k < steps; ++k) {
    const kinematics::StepStatus st = sim.Step();
    EXPECT_TRUE(st.ok()) << st.Describe(system);
  }
  std::vector<double> state(sim.positions().begin(), sim.positions().end());
  state.insert(state.end(), sim.velocities().begin(), sim.velocities().end());
  state.insert(state.end(), sim.accelerations().begin(), sim.accelerations().end());
  return state;
}

ExecutionOptions Options(int e, int i, const std::string& backend, int steps) {
  ExecutionOptions o;
  o.configuration.explicit_threads = e;
  o.configuration.implicit_threads = i;
  o.configuration.backend = backend;
  o.allow_oversubscription = true;  // E x I = 4 on any machine
  o.steps = steps;
  return o;
}

struct MechanismCase {
  std::string mechanism;
  std::map<std::string, std::string> parameters;
  int steps;
};

// The backend orders: every group on one backend, and the two classes on different ones both
// ways round.
const char* const kBackendOrders[] = {"dense-small", "sparse-klu",
                                      "terminal=dense-lapack,structural=dense-small",
                                      "terminal=dense-small,structural=dense-lapack", "dense-blis"};

class BitIdentity : public ::testing::TestWithParam<std::tuple<MechanismCase, const char*>> {};

// Every E x I in {1, 2} x {1, 2} gives the serial run's numbers bit for bit, for each backend
// order: the schedule changes which thread solves a group, never the group's arithmetic.
TEST_P(BitIdentity, EveryThreadCountEqualsTheSerialRun) {
  const MechanismCase& c = std::get<0>(GetParam());
  const std::string spec = std::get<1>(GetParam());
  if (!Available(spec)) GTEST_SKIP() << spec << " is not built";
  const kinematics::System system =
      kinematics::System::Compile(mechanisms::MakeMechanism(c.mechanism, c.parameters));
  const std::vector<double> expected = SerialState(system, spec, c.steps);
  for (int e = 1; e <= 2; ++e) {
    for (int i = 1; i <= 2; ++i) {
      MechanismWorkload workload(system);
      const ExecutionResult r = Execute(workload, Options(e, i, spec, c.steps));
      ASSERT_TRUE(r.ok) << spec << " E=" << e << " I=" << i << ": " << r.failure;
      ASSERT_EQ(r.steps, c.steps);
      EXPECT_EQ(r.explicit_threads_used, e);
      const std::vector<double> state = workload.State();
      ASSERT_EQ(state.size(), expected.size());
      std::size_t differ = 0;
      for (std::size_t k = 0; k < state.size(); ++k) differ += state[k] != expected[k] ? 1 : 0;
      EXPECT_EQ(differ, 0u) << c.mechanism << " " << spec << " E=" << e << " I=" << i;
    }
  }
}

// Steps are few: bit-identity either holds from the first step or breaks there; on a loaded
// machine every barrier of E = 2 may wait for a time slice.
INSTANTIATE_TEST_SUITE_P(
    Mechanisms, BitIdentity,
    ::testing::Combine(::testing::Values(MechanismCase{"stewart", {}, 40},  // a star: 1 + 6 groups
                                         MechanismCase{"n-four-bar", {{"n", "6"}}, 20},  // a chain
                                         MechanismCase{"truck", {}, 20}),
                       ::testing::ValuesIn(kBackendOrders)),
    [](const ::testing::TestParamInfo<std::tuple<MechanismCase, const char*>>& param) {
      std::string name = std::get<0>(param.param).mechanism + "_" + std::get<1>(param.param);
      for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      return name;
    });

kinematics::System Stewart(double t_end = 0.1) {
  model::Model m = mechanisms::MakeMechanism("stewart");
  m.settings.t_end = t_end;
  return kinematics::System::Compile(m);
}

TEST(Executor, RunsTheWorkloadsStepsByDefault) {
  const kinematics::System system = Stewart(0.05);
  MechanismWorkload workload(system);
  const ExecutionResult r = Execute(workload, Options(1, 1, "dense-small", -1));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.steps, 50);
  EXPECT_EQ(r.configuration.Key(), "E=1 I=1 backend=dense-small gpus=0");
  EXPECT_EQ(r.backends, std::vector<std::string>(7, "dense-small"));
  EXPECT_GT(r.wall_seconds, 0.0);
  EXPECT_GT(r.initialise_seconds, 0.0);
  EXPECT_EQ(workload.State(), SerialState(system, "dense-small", 50));
}

TEST(Executor, ZeroStepsOnlyInitialises) {
  const kinematics::System system = Stewart();
  MechanismWorkload workload(system);
  const ExecutionResult r = Execute(workload, Options(2, 1, "dense-small", 0));
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(r.wall_seconds, 0.0);
  EXPECT_EQ(workload.State(), SerialState(system, "dense-small", 0));
}

TEST(Executor, RecordsTheThreadsItGotAndRestoresTheNestingLevel) {
  const kinematics::System system = Stewart(0.02);
  const int levels_before = omp_get_max_active_levels();
  {
    MechanismWorkload workload(system);
    const ExecutionResult r = Execute(workload, Options(2, 2, "dense-small", -1));
    EXPECT_EQ(r.explicit_threads_used, 2);
    // dense-small has no thread control: its calls run on their caller alone.
    EXPECT_EQ(r.implicit_threads_used, 1);
  }
  if (Registered("dense-blis")) {
    // dense-blis opens a nested region of I threads inside each explicit thread.
    MechanismWorkload workload(system);
    const ExecutionResult r = Execute(workload, Options(2, 2, "dense-blis", -1));
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_EQ(r.explicit_threads_used, 2);
    EXPECT_EQ(r.implicit_threads_used, 2);
  }
  EXPECT_EQ(omp_get_max_active_levels(), levels_before);
}

TEST(Executor, MoreThreadsThanCoresAreRefusedUnlessAllowed) {
  const kinematics::System system = Stewart(0.01);
  MechanismWorkload workload(system);
  const int cores = ThisMachine().logical_cores;
  ASSERT_GT(cores, 0);
  ExecutionOptions o = Options(cores + 1, 1, "dense-small", 2);
  o.allow_oversubscription = false;
  try {
    Execute(workload, o);
    FAIL() << "E = cores + 1 ran";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("logical cores"), std::string::npos) << e.what();
  }
  o.configuration.explicit_threads = 1;
  o.configuration.implicit_threads = cores + 1;
  EXPECT_THROW(Execute(workload, o), ArgumentError);
  o.allow_oversubscription = true;
  EXPECT_TRUE(Execute(workload, o).ok);
}

TEST(Executor, GpusAreRefusedOnAMachineWithoutThem) {
  if (GpuCount() > 0) GTEST_SKIP() << "this machine has a GPU; the refusal is for machines without";
  const kinematics::System system = Stewart(0.01);
  MechanismWorkload workload(system);
  ExecutionOptions o = Options(2, 1, "dense-small", 2);
  o.configuration.gpus = 1;
  try {
    Execute(workload, o);
    FAIL() << "gpus = 1 ran without a GPU";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("GPU"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gpus=0"), std::string::npos) << e.what();
  }
}

TEST(Executor, AnUnknownGroupOrBackendIsAArgumentError) {
  const kinematics::System system = Stewart(0.01);
  MechanismWorkload workload(system);
  EXPECT_THROW(Execute(workload, Options(1, 1, "leg9=dense-small", 1)), ArgumentError);
  EXPECT_THROW(Execute(workload, Options(1, 1, "no-such-lib", 1)), ArgumentError);
}

TEST(Executor, CancelStopsBetweenSteps) {
  const kinematics::System system = Stewart(0.1);
  for (int e = 1; e <= 2; ++e) {
    MechanismWorkload workload(system);
    std::atomic<bool> cancel{false};
    ExecutionOptions o = Options(e, 1, "dense-small", -1);
    o.cancel = &cancel;
    o.after_step = [&](int step) {
      if (step == 5) cancel.store(true);
    };
    const ExecutionResult r = Execute(workload, o);
    EXPECT_TRUE(r.ok);
    EXPECT_TRUE(r.cancelled);
    EXPECT_EQ(r.steps, 5);
    // Exactly five whole steps were solved.
    EXPECT_EQ(workload.State(), SerialState(system, "dense-small", 5)) << "E=" << e;
  }
}

TEST(Executor, ProgressAndAfterStepRunOnTheCallingThread) {
  const kinematics::System system = Stewart(0.03);
  MechanismWorkload workload(system);
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::pair<int, int>> progress;
  std::vector<int> after;
  bool elsewhere = false;
  ExecutionOptions o = Options(2, 1, "dense-small", -1);
  o.progress_interval = 0.0;
  o.progress = [&](int step, int steps) {
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
    progress.emplace_back(step, steps);
  };
  o.after_step = [&](int step) {
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
    after.push_back(step);
  };
  ASSERT_TRUE(Execute(workload, o).ok);
  EXPECT_FALSE(elsewhere);
  ASSERT_EQ(progress.size(), 30u);
  ASSERT_EQ(after.size(), 30u);
  for (int k = 0; k < 30; ++k) {
    EXPECT_EQ(progress[k], std::make_pair(k + 1, 30));
    EXPECT_EQ(after[k], k + 1);
  }
  // A long interval still reports the last step.
  progress.clear();
  o.progress_interval = 1e9;
  ASSERT_TRUE(Execute(workload, o).ok);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back(), std::make_pair(30, 30));
  EXPECT_LE(progress.size(), 2u);
}

TEST(Executor, PerGroupTimingsAreRecordedAndFitTheWallTime) {
  const kinematics::System system = Stewart(0.04);
  for (int e = 1; e <= 2; ++e) {
    MechanismWorkload workload(system);
    // Every step timed: then the sums are measured, not estimated, and must fit the wall time.
    ExecutionOptions every_step = Options(e, 1, "dense-small", -1);
    every_step.routine_sample_interval = 1;
    const ExecutionResult r = Execute(workload, every_step);
    ASSERT_EQ(r.routine_sample_interval, 1);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.group_times.size(), 7u);
    ASSERT_EQ(r.group_wall_seconds.size(), 7u);
    double solving = 0.0;
    for (std::size_t g = 0; g < 7; ++g) {
      const RoutineTimes& t = r.group_times[g];
      for (const Routine routine : {Routine::kAssembly, Routine::kFactorisation, Routine::kSolve}) {
        EXPECT_GT(t.seconds[static_cast<int>(routine)], 0.0) << g << " " << ToString(routine);
        EXPECT_GE(t.calls[static_cast<int>(routine)], r.steps) << g << " " << ToString(routine);
      }
      EXPECT_EQ(t.calls[static_cast<int>(Routine::kMultiply)], 0);
      // The routines are timed inside the group's own SolveGroup calls.
      EXPECT_LE(t.total(), r.group_wall_seconds[g]) << g;
      solving += r.group_wall_seconds[g];
    }
    // Each explicit thread's SolveGroup calls lie inside the step loop.
    EXPECT_LE(solving, r.wall_seconds * r.explicit_threads_used);
  }
  // Without timing nothing is recorded.
  MechanismWorkload workload(system);
  ExecutionOptions o = Options(2, 1, "dense-small", -1);
  o.time_routines = false;
  const ExecutionResult r = Execute(workload, o);
  for (std::size_t g = 0; g < 7; ++g) {
    EXPECT_EQ(r.group_times[g].total(), 0.0);
    EXPECT_EQ(r.group_wall_seconds[g], 0.0);
  }
}

// The routine calls of every step, counted with every step timed; the same run timed on every
// N-th step must estimate them (calls are deterministic: the bounds below cannot fail by
// timing noise).
std::vector<RoutineTimes> TimesOf(const kinematics::System& system, int interval, int e,
                                  int* used) {
  MechanismWorkload workload(system);
  ExecutionOptions o = Options(e, 1, "dense-small", -1);
  o.routine_sample_interval = interval;
  const ExecutionResult r = Execute(workload, o);
  EXPECT_TRUE(r.ok) << r.failure;
  *used = r.routine_sample_interval;
  return r.group_times;
}

TEST(Executor, SampledRoutineTimesScaleToTheCallsOfEveryStep) {
  // The Stewart platform makes the same calls every step (one Newton iteration per group): the
  // scaled calls are exact. The n-four-bar chain's iterations vary from step to step (1.36 per
  // group on average): the estimate is within 5 %.
  model::Model chain = mechanisms::MakeMechanism("n-four-bar", {{"n", "6"}});
  chain.settings.t_end = 0.5;  // 500 steps
  const kinematics::System stewart = Stewart(0.5);
  const kinematics::System chain_system = kinematics::System::Compile(chain);
  for (const auto* system : {&stewart, &chain_system}) {
    for (int e = 1; e <= 2; ++e) {
      int used = 0;
      const std::vector<RoutineTimes> exact = TimesOf(*system, 1, e, &used);
      ASSERT_EQ(used, 1);
      const std::vector<RoutineTimes> sampled = TimesOf(*system, 16, e, &used);
      ASSERT_EQ(used, 16);
      ASSERT_EQ(sampled.size(), exact.size());
      for (std::size_t g = 0; g < exact.size(); ++g) {
        for (int k = 0; k < kRoutineCount; ++k) {
          const double want = static_cast<double>(exact[g].calls[k]);
          const double got = static_cast<double>(sampled[g].calls[k]);
          const std::string where = system->name() + " group " + std::to_string(g) + " " +
                                    ToString(static_cast<Routine>(k));
          if (system == &stewart) {
            EXPECT_EQ(got, want) << where;
          } else {
            EXPECT_NEAR(got, want, 0.05 * want) << where;
          }
          // Time is measured where calls are (and only there).
          EXPECT_EQ(sampled[g].seconds[k] > 0.0, got > 0.0) << where;
        }
      }
    }
  }
}

TEST(Executor, AShortRunIsTimedOnAtLeastEightSteps) {
  // 40 steps: a mechanism asks for every 32nd step, which would time one; every 5th times 8.
  const kinematics::System system = Stewart(0.04);
  MechanismWorkload workload(system);
  ASSERT_EQ(workload.routine_sample_interval(), 32);
  const ExecutionResult r = Execute(workload, Options(1, 1, "dense-small", -1));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.routine_sample_interval, 5);
  int used = 0;
  const std::vector<RoutineTimes> exact = TimesOf(system, 1, 1, &used);
  for (std::size_t g = 0; g < exact.size(); ++g) {
    EXPECT_EQ(r.group_times[g].calls, exact[g].calls) << g;
  }
  // A run of 1000 steps gets what the workload asks for.
  const kinematics::System long_run = Stewart(1.0);
  MechanismWorkload long_workload(long_run);
  ExecutionOptions o = Options(1, 1, "dense-small", -1);
  o.steps = 300;
  EXPECT_EQ(Execute(long_workload, o).routine_sample_interval, 32);
}

TEST(Executor, ANumericalFailureEndsTheRunWithTheWorkloadsMessage) {
  // C.x = 0.5 + 2t leaves the unit circle after t = 0.25: step 3 has no solution.
  const kinematics::System system = kinematics::System::Compile(kinematics::testing::CircleDriven(
      kinematics::testing::Linear(0.5, 2.0), {0.5, 0.9}, 1.0, 0.1));
  MechanismWorkload workload(system);
  const ExecutionResult r = Execute(workload, Options(2, 1, "dense-small", -1));
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.cancelled);
  EXPECT_EQ(r.steps, 2);
  EXPECT_NE(r.failure.find("group 'circle'"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("step 3"), std::string::npos) << r.failure;
}

TEST(Executor, ABranchFlipEndsTheRunAfterItsStep) {
  const kinematics::System system = kinematics::System::Compile(kinematics::testing::CircleDriven(
      kinematics::testing::Harmonic(0.0, 1.0, 1.0, 3.0 * M_PI / 4.0), {0.7, 0.7}, 4.0, 0.01));
  MechanismWorkload workload(system);
  const ExecutionResult r = Execute(workload, Options(1, 1, "dense-small", -1));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.steps, 235);
  EXPECT_NE(r.failure.find("branch"), std::string::npos) << r.failure;
}

TEST(Executor, AFailedAssemblyRunsNoStep) {
  const kinematics::System system = kinematics::System::Compile(kinematics::testing::CircleDriven(
      kinematics::testing::Linear(1.0, 0.0), {1.0, 0.0}, 1.0, 0.01));
  MechanismWorkload workload(system);
  const ExecutionResult r = Execute(workload, Options(1, 1, "dense-small", -1));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.steps, 0);
  EXPECT_NE(r.failure.find("singular"), std::string::npos) << r.failure;
}

// A workload that checks the executor's side of the contract: BeginStep and EndStep on the
// calling thread, each group once per step, after its predecessors, on the thread the schedule
// names; optionally one group fails (or throws) at one step.
class ProbeWorkload : public Workload {
 public:
  ProbeWorkload(std::vector<GroupNode> groups, int steps)
      : groups_(std::move(groups)),
        steps_(steps),
        solved_(groups_.size()),
        thread_(groups_.size()),
        caller_(std::this_thread::get_id()) {}

  std::string name() const override { return "probe"; }
  const std::vector<GroupNode>& groups() const override { return groups_; }
  int step_count() const override { return steps_; }
  void Prepare(const std::vector<std::string>& backends, int implicit_threads,
               const std::vector<int>& devices) override {
    backends_ = backends;
    implicit_threads_ = implicit_threads;
    devices_ = devices;
    ++prepared_;
  }
  bool Initialise() override {
    step_ = 0;
    for (auto& s : solved_) s.store(0);
    return true;
  }
  void BeginStep() override {
    if (std::this_thread::get_id() != caller_) ++errors_;
    ++step_;
  }
  bool SolveGroup(int group, RoutineTimes* times) override {
    const GroupNode& g = groups_[group];
    for (int p : g.predecessors) {
      if (solved_[p].load() != step_) ++errors_;  // a predecessor not solved yet
    }
    if (solved_[group].load() == step_) ++errors_;  // solved twice
    thread_[group].store(omp_get_thread_num());
    if (times != nullptr) times->Add(Routine::kSolve, 0.0);
    if (group == fail_group_ && step_ == fail_step_) {
      if (throw_) throw std::runtime_error("probe threw");
      return false;
    }
    solved_[group].store(step_);
    return true;
  }
  bool EndStep() override {
    if (std::this_thread::get_id() != caller_) ++errors_;
    for (const auto& s : solved_) {
      if (s.load() != step_) ++errors_;
    }
    ++ended_;
    return true;
  }
  std::string FailureMessage() const override {
    return "group '" + groups_[fail_group_].name + "' failed at step " + std::to_string(fail_step_);
  }
  std::vector<double> State() const override { return {static_cast<double>(step_)}; }

  void FailAt(int group, int step, bool throws = false) {
    fail_group_ = group;
    fail_step_ = step;
    throw_ = throws;
  }
  int solved(int g) const { return solved_[g].load(); }
  int thread(int g) const { return thread_[g].load(); }

  std::atomic<int> errors_{0};
  int ended_ = 0;
  int prepared_ = 0;
  int implicit_threads_ = 0;
  std::vector<std::string> backends_;
  std::vector<int> devices_;

 private:
  std::vector<GroupNode> groups_;
  int steps_;
  int step_ = 0;
  std::vector<std::atomic<int>> solved_;
  std::vector<std::atomic<int>> thread_;
  std::thread::id caller_;
  int fail_group_ = -1, fail_step_ = -1;
  bool throw_ = false;
};

GroupNode Node(const std::string& name, int size, std::vector<int> predecessors, int level) {
  GroupNode g;
  g.name = name;
  g.size = size;
  g.terminal = predecessors.empty();
  g.level = level;
  g.predecessors = std::move(predecessors);
  return g;
}

// T -> a, b, c, d (level 1) -> e (after a and b), f (after d) -> g (after e and f).
std::vector<GroupNode> Dag() {
  return {Node("T", 4, {}, 0),  Node("a", 4, {0}, 1),   Node("b", 4, {0}, 1),
          Node("c", 4, {0}, 1), Node("d", 4, {0}, 1),   Node("e", 4, {1, 2}, 2),
          Node("f", 4, {4}, 2), Node("g", 4, {5, 6}, 3)};
}

TEST(Executor, FollowsTheDagAndTheSchedule) {
  for (int e = 1; e <= 3; ++e) {
    ProbeWorkload w(Dag(), 50);
    ExecutionOptions o = Options(e, 3, "dense-small", -1);
    const ExecutionResult r = Execute(w, o);
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_EQ(r.steps, 50);
    EXPECT_EQ(w.ended_, 50);
    EXPECT_EQ(w.errors_.load(), 0) << "E=" << e;
    EXPECT_EQ(w.prepared_, 1);
    EXPECT_EQ(w.implicit_threads_, 3);
    EXPECT_EQ(w.backends_, std::vector<std::string>(8, "dense-small"));
    // Every group on the CPU: no device, told to the workload and reported.
    EXPECT_EQ(w.devices_, std::vector<int>(8, -1));
    EXPECT_EQ(r.devices, w.devices_);
    // Each group ran on the thread the schedule gives it.
    const Schedule s = MakeSchedule(Dag(), std::vector<bool>(8, false), e, 0);
    for (int g = 0; g < 8; ++g) EXPECT_EQ(w.thread(g), s.threads()[g]) << "E=" << e << " " << g;
    for (int g = 0; g < 8; ++g) EXPECT_EQ(r.group_times[g].calls[2], 50) << g;
  }
}

// 65536 explicit threads with oversubscription allowed crashed inside GOMP_parallel: the
// refusal comes before the workload is prepared and before any OpenMP team opens.
TEST(Executor, MoreThanTheThreadLimitIsRefusedBeforeAnythingIsPrepared) {
  ProbeWorkload workload(Dag(), 2);
  for (const auto& [e, i] : {std::pair{65536, 1}, std::pair{40000, 1}, std::pair{1, 65536},
                             std::pair{model::kMaxThreads, 2}}) {
    ExecutionOptions o = Options(e, i, "dense-small", 2);
    ASSERT_TRUE(o.allow_oversubscription);
    try {
      Execute(workload, o);
      ADD_FAILURE() << e << " x " << i << " ran";
    } catch (const ArgumentError& error) {
      EXPECT_NE(std::string(error.what()).find("even with oversubscription allowed"),
                std::string::npos)
          << error.what();
    }
  }
  EXPECT_EQ(workload.prepared_, 0);
}

TEST(Executor, AFailedGroupStopsTheRunAfterItsLevel) {
  for (int e = 1; e <= 2; ++e) {
    ProbeWorkload w(Dag(), 50);
    w.FailAt(/*group b*/ 2, /*step*/ 3);
    const ExecutionResult r = Execute(w, Options(e, 1, "dense-small", -1));
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.steps, 2);
    EXPECT_EQ(r.failure, "group 'b' failed at step 3");
    EXPECT_EQ(w.ended_, 2);  // EndStep of the failed step is not called
    // The rest of level 1 was solved in step 3, nothing after it.
    EXPECT_EQ(w.solved(0), 3);
    EXPECT_EQ(w.solved(1), 3);
    EXPECT_EQ(w.solved(2), 2);
    EXPECT_EQ(w.solved(3), 3);
    EXPECT_EQ(w.solved(4), 3);
    for (int g = 5; g < 8; ++g) EXPECT_EQ(w.solved(g), 2) << g;
  }
}

TEST(Executor, AnExceptionInAGroupLeavesExecuteAfterTheTeamEnds) {
  ProbeWorkload w(Dag(), 50);
  w.FailAt(6, 4, /*throws=*/true);
  EXPECT_THROW(Execute(w, Options(2, 1, "dense-small", -1)), std::runtime_error);
  EXPECT_EQ(w.ended_, 3);
}

TEST(Executor, AMalformedDagIsRefusedBeforeAnythingRuns) {
  std::vector<GroupNode> cycle = Dag();
  cycle[1].predecessors = {5};  // a after e, e after a
  ProbeWorkload w(cycle, 5);
  try {
    Execute(w, Options(1, 1, "dense-small", -1));
    FAIL() << "a cycle ran";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
    EXPECT_EQ(e.element(), "a");
  }
  std::vector<GroupNode> missing = Dag();
  missing[7].predecessors = {5, 12};
  ProbeWorkload m(missing, 5);
  EXPECT_THROW(Execute(m, Options(1, 1, "dense-small", -1)), ModelError);
  EXPECT_EQ(w.prepared_, 0);
  EXPECT_EQ(m.prepared_, 0);
}

// For mechanism models the coherence check refuses such DAGs while reading, before a System
// (and so a MechanismWorkload) can exist.
TEST(Executor, TheModelCheckRefusesCyclesAndMissingGroupsInModelFiles) {
  std::ifstream in(std::string(GESIM_SOURCE_DIR) + "/models/stewart.yaml");
  ASSERT_TRUE(in) << "models/stewart.yaml";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::string anchor = "connections:\n";
  const std::size_t at = text.find(anchor);
  ASSERT_NE(at, std::string::npos);
  const auto with = [&](const std::string& line) {
    std::string t = text;
    t.insert(at + anchor.size(), line);
    return t;
  };
  const auto errors = [](const std::string& t) {
    const model::ReadResult read = model::ReadModelText(t, "stewart.yaml");
    std::string all;
    for (const auto& d : read.diagnostics) all += d.Format("stewart.yaml") + "\n";
    for (const auto& d : model::CheckStructure(read.model)) all += d.Format("stewart.yaml") + "\n";
    return all;
  };
  EXPECT_EQ(errors(text), "");
  const std::string cycle = errors(with("  - {from: leg1, to: platform}\n"));
  EXPECT_NE(cycle.find("cycle"), std::string::npos) << cycle;
  const std::string missing = errors(with("  - {from: leg9, to: leg1}\n"));
  EXPECT_NE(missing.find("leg9"), std::string::npos) << missing;
  // The file's own DAG passes the executor's check.
  const model::ReadResult read = model::ReadModelText(text, "stewart.yaml");
  const kinematics::System system = kinematics::System::Compile(read.model, "stewart.yaml");
  EXPECT_NO_THROW(CheckDag(GroupNodes(system)));
}

// The example of docs/executor.md, as written there.
TEST(ExecutorDoc, TheExampleRuns) {
  const kinematics::System system =
      kinematics::System::Compile(mechanisms::MakeMechanism("stewart"));
  exec::MechanismWorkload workload(system);

  exec::ExecutionOptions options;
  options.configuration = exec::Configuration::FromKey(
      "E=2 I=1 backend=terminal=dense-lapack,structural=dense-small gpus=0");
  options.progress = [](int step, int steps) { std::fprintf(stderr, "\r%d/%d", step, steps); };
  options.after_step = [&](int) { /* read workload.simulation().positions() */ };
  options.steps = 200;  // default: the model's tEnd / tIncr

  if (!Available("dense-lapack")) GTEST_SKIP() << "dense-lapack is not built";
  options.allow_oversubscription = ThisMachine().logical_cores < 2;
  const exec::ExecutionResult r = exec::Execute(workload, options);
  if (!r.ok) std::fprintf(stderr, "%s\n", r.failure.c_str());
  std::printf("%d steps in %.3f s with E = %d, I = %d\n", r.steps, r.wall_seconds,
              r.explicit_threads_used, r.implicit_threads_used);
  for (std::size_t g = 0; g < r.group_times.size(); ++g) {
    std::printf("%-10s %-12s factorise %.3g s, solve %.3g s\n", workload.groups()[g].name.c_str(),
                r.backends[g].c_str(), r.group_times[g].seconds[1], r.group_times[g].seconds[2]);
  }
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.steps, 200);
  EXPECT_EQ(r.backends.front(), "dense-lapack");
  EXPECT_EQ(r.backends.back(), "dense-small");
}

}  // namespace
}  // namespace gesim::exec

namespace gesim::exec {
namespace {

// The auto backend's decision for group `g` of a workload that ran with it.
const linalg::BackendDecision& Decision(const MechanismWorkload& workload, int g) {
  const auto* solver = dynamic_cast<const linalg::AutoSolver*>(&workload.simulation().solver(g));
  if (solver == nullptr) throw std::logic_error("group not on the auto backend");
  return solver->decision();
}

bool SparseBuilt() {
  for (const auto& b : linalg::BackendRegistry::Instance().backends()) {
    if (b.kind == linalg::BackendKind::kSparse && b.WhyUnavailable().empty()) return true;
  }
  return false;
}

TEST(Executor, AutoOnTheLegDrivenStewartChoosesSparseAndMatchesDenseSmall) {
  if (!SparseBuilt()) GTEST_SKIP() << "no sparse backend in this build";
  model::Model m = mechanisms::MakeMechanism("stewart", {{"drive", "legs"}});
  m.settings.t_end = 0.05;
  const kinematics::System system = kinematics::System::Compile(m);
  ASSERT_EQ(system.groups().size(), 1u);  // one coupled group: platform and legs
  ASSERT_GT(system.groups()[0].unknowns.size(), 100u);

  MechanismWorkload dense(system);
  const ExecutionResult d = Execute(dense, Options(1, 1, "dense-small", -1));
  ASSERT_TRUE(d.ok) << d.failure;
  MechanismWorkload chosen(system);
  const ExecutionResult a = Execute(chosen, Options(1, 1, "auto", -1));
  ASSERT_TRUE(a.ok) << a.failure;

  // Chosen by calibration (not by size), and a sparse backend: dense LU of 102 unknowns costs
  // ~n^3/3 flops against a few hundred for the sparse factorisation of this pattern.
  const linalg::BackendDecision& decision = Decision(chosen, 0);
  EXPECT_EQ(decision.reason, "calibrated");
  EXPECT_EQ(linalg::BackendRegistry::Instance().Get(decision.backend).kind,
            linalg::BackendKind::kSparse)
      << decision.backend;
  EXPECT_EQ(a.backends, std::vector<std::string>{"auto"});
  EXPECT_EQ(a.chosen_backends, std::vector<std::string>{decision.backend});
  EXPECT_EQ(d.chosen_backends, d.backends);  // nothing to choose under an explicit backend
  EXPECT_EQ(AutoChoiceText(a.backends, a.chosen_backends), "auto: 1 " + decision.backend);
  EXPECT_EQ(chosen.solver_names(), a.chosen_backends);

  // The same motion to the solver's tolerance (relativeTolerance 1e-13 of the model) whatever
  // backend solved it: positions, velocities and accelerations.
  const std::vector<double> x = dense.State(), y = chosen.State();
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_NEAR(y[k], x[k], 1e-10 * (1.0 + std::abs(x[k]))) << "state entry " << k;
  }
}

TEST(Executor, AutoKeepsDenseSmallForSmallGroupsWithoutCalibrating) {
  model::Model m = mechanisms::MakeMechanism("n-four-bar");
  m.settings.t_end = 0.02;
  const kinematics::System system = kinematics::System::Compile(m);
  MechanismWorkload workload(system);
  const ExecutionResult r = Execute(workload, Options(1, 1, "auto", -1));
  ASSERT_TRUE(r.ok) << r.failure;
  for (std::size_t g = 0; g < system.groups().size(); ++g) {
    ASSERT_LE(system.groups()[g].unknowns.size(), 2u);
    const linalg::BackendDecision& decision = Decision(workload, static_cast<int>(g));
    EXPECT_EQ(decision.reason, "small");
    EXPECT_EQ(decision.backend, "dense-small");
    EXPECT_TRUE(decision.candidates.empty());
  }
  EXPECT_EQ(r.chosen_backends, std::vector<std::string>(system.groups().size(), "dense-small"));
  // Bit for bit the dense-small run: the same solver did the same work.
  EXPECT_EQ(workload.State(), SerialState(system, "dense-small", r.steps));
}

TEST(AutoChoiceText, CountsTheChoicesOfTheGroupsThatAskedForAuto) {
  EXPECT_EQ(AutoChoiceText({"auto", "sparse-klu", "auto", "auto"},
                           {"dense-small", "sparse-klu", "sparse-klu", "dense-small"}),
            "auto: 2 dense-small, 1 sparse-klu");
  EXPECT_EQ(AutoChoiceText({"dense-small"}, {"dense-small"}), "");
}

}  // namespace
}  // namespace gesim::exec
