// The default backend (auto) against the backends it chooses among, on the leg-driven Stewart
// platform (forward kinematics: one coupled group of 102 coordinates, platform and six legs).
// BM_StewartLegsStep: "Time" is per step (positions, velocities, accelerations), one thread,
// after Initialise, where auto calibrates. BM_StewartLegsSetUp: the Simulation's construction
// and Initialise (analyses, the calibration, the assembly at t = 0), what auto adds to a run.
// Reproduce (docs/performance.md, "The auto backend"):
//   cmake --build --preset ci --target backend_choice_benchmark &&
//   build/ci/bench/backend_choice_benchmark --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true   (one line)
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "gesim/exec/backend_choice.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/mechanisms/mechanisms.h"

namespace {

using gesim::kinematics::Simulation;
using gesim::kinematics::System;

const char* const kBackends[] = {"auto", "dense-small", "sparse-klu"};

System StewartLegs() {
  return System::Compile(gesim::mechanisms::MakeMechanism("stewart", {{"drive", "legs"}}));
}

// False (and the benchmark skipped) when this build lacks the backend.
bool Built(benchmark::State& state, const std::string& backend) {
  if (gesim::linalg::BackendRegistry::Instance().Find(backend) != nullptr) return true;
  state.SkipWithError((backend + " is not built").c_str());
  return false;
}

void BM_StewartLegsStep(benchmark::State& state) {
  const std::string backend = kBackends[state.range(0)];
  state.SetLabel(backend);
  if (!Built(state, backend)) return;
  const System system = StewartLegs();
  Simulation sim(system, gesim::exec::BackendChoice::Parse({backend}).Factory());
  if (!sim.Initialise().ok()) throw std::runtime_error("stewart legs: no assembly at t = 0");
  int steps = 0;
  for (auto _ : state) {
    // Back to t = 0 before tEnd (Initialise untimed): every step is a step of the model's motion.
    if (++steps > sim.step_count()) {
      state.PauseTiming();
      if (!sim.Initialise().ok()) throw std::runtime_error("stewart legs: no assembly");
      steps = 1;
      state.ResumeTiming();
    }
    const auto st = sim.Step();
    if (!st.ok()) {
      state.SkipWithError(st.Describe(system).c_str());
      break;
    }
    benchmark::DoNotOptimize(sim.positions().data());
  }
  state.counters["unknowns"] = static_cast<double>(system.groups()[0].unknowns.size());
  state.counters["threads"] = 1;
  state.SetLabel(backend + " -> " + sim.solver(0).name());
}
BENCHMARK(BM_StewartLegsStep)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_StewartLegsSetUp(benchmark::State& state) {
  const std::string backend = kBackends[state.range(0)];
  state.SetLabel(backend);
  if (!Built(state, backend)) return;
  const System system = StewartLegs();
  const gesim::kinematics::SolverFactory factory =
      gesim::exec::BackendChoice::Parse({backend}).Factory();
  for (auto _ : state) {
    Simulation sim(system, factory);
    if (!sim.Initialise().ok()) throw std::runtime_error("stewart legs: no assembly at t = 0");
    benchmark::DoNotOptimize(sim.positions().data());
  }
  state.counters["threads"] = 1;
}
BENCHMARK(BM_StewartLegsSetUp)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
