// What the step loop of `gesim run` costs beyond the engine's (docs/performance.md, "One
// loop"), one thread, dense-small: Simulation::Step() in a plain loop against the executor
// over the same mechanism with its routines untimed, timed on every step (before issue 17) and
// timed on every 32nd step (the mechanism's default since). "Time" is per run of 1000 steps
// (the steps only, manual time: µs per step = time / 1000); items/s is steps per second.
// Reproduce: cmake --build --preset ci --target run_loop_benchmark &&
//            build/ci/bench/run_loop_benchmark --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <stdexcept>
#include <string>

#include "gesim/exec/executor.h"
#include "gesim/exec/mechanism_workload.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/mechanisms/mechanisms.h"

namespace {

using gesim::kinematics::Simulation;
using gesim::kinematics::System;

constexpr int kStepsPerRun = 1000;

System Compile(const std::string& mechanism, const std::map<std::string, std::string>& params) {
  gesim::model::Model model = gesim::mechanisms::MakeMechanism(mechanism, params);
  model.settings.t_end = kStepsPerRun * model.settings.t_incr.value;
  return System::Compile(model);
}

// The engine alone; each iteration is one run: the assembly (untimed), then kStepsPerRun steps.
void PlainSteps(benchmark::State& state, const System& system) {
  Simulation sim(system);
  for (auto _ : state) {
    if (!sim.Initialise().ok()) throw std::runtime_error("no assembly at t = 0");
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kStepsPerRun; ++k) {
      if (!sim.Step().ok()) {
        state.SkipWithError("a step failed");
        return;
      }
    }
    benchmark::DoNotOptimize(sim.positions().data());
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  state.SetItemsProcessed(state.iterations() * kStepsPerRun);
}

// The executor's loop; `interval` 0: routines untimed, else timed every `interval` steps. Only
// the step loop's own wall time counts (manual time), as `gesim run` reports it in loop_s.
void ExecutorSteps(benchmark::State& state, const System& system, int interval) {
  gesim::exec::MechanismWorkload workload(system);
  gesim::exec::ExecutionOptions options;
  options.configuration.backend = "dense-small";
  options.time_routines = interval > 0;
  options.routine_sample_interval = interval;
  for (auto _ : state) {
    const gesim::exec::ExecutionResult r = gesim::exec::Execute(workload, options);
    if (!r.ok) {
      state.SkipWithError(r.failure.c_str());
      return;
    }
    state.SetIterationTime(r.wall_seconds);
  }
  state.SetItemsProcessed(state.iterations() * kStepsPerRun);
}

void BM_StewartPlainStep(benchmark::State& state) {
  static const System system = Compile("stewart", {});
  PlainSteps(state, system);
}
void BM_StewartExecutor(benchmark::State& state) {
  static const System system = Compile("stewart", {});
  ExecutorSteps(state, system, static_cast<int>(state.range(0)));
}
void BM_ChainPlainStep(benchmark::State& state) {
  static const System system = Compile("n-four-bar", {{"n", "100"}});
  PlainSteps(state, system);
}
void BM_ChainExecutor(benchmark::State& state) {
  static const System system = Compile("n-four-bar", {{"n", "100"}});
  ExecutorSteps(state, system, static_cast<int>(state.range(0)));
}

}  // namespace

BENCHMARK(BM_StewartPlainStep)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StewartExecutor)
    ->ArgName("interval")
    ->Arg(0)
    ->Arg(1)
    ->Arg(32)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ChainPlainStep)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ChainExecutor)
    ->ArgName("interval")
    ->Arg(0)
    ->Arg(1)
    ->Arg(32)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
