// Time-step loop of the kinematics engine (positions, velocities, accelerations), one thread,
// dense-small backend. "Time" is per step.
// Reproduce: cmake --build build/release --target kinematics_benchmark &&
//            build/release/bench/kinematics_benchmark
#include <benchmark/benchmark.h>

#include <map>
#include <stdexcept>
#include <string>

#include "gesim/kinematics/decomposition.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system_data.h"
#include "gesim/mechanisms/mechanisms.h"

namespace {

using gesim::kinematics::Simulation;
using gesim::kinematics::System;

void RunSteps(benchmark::State& state, const std::string& mechanism,
              const std::map<std::string, std::string>& parameters) {
  const gesim::model::Model model = gesim::mechanisms::MakeMechanism(mechanism, parameters);
  const System system = System::Compile(model);
  Simulation sim(system);
  if (!sim.Initialise().ok()) throw std::runtime_error(mechanism + ": no assembly at t = 0");
  long iterations = 0;
  for (auto _ : state) {
    const auto st = sim.Step();
    if (!st.ok()) {
      state.SkipWithError(st.Describe(system).c_str());
      break;
    }
    benchmark::DoNotOptimize(sim.positions().data());
  }
  for (const auto& g : sim.group_stats()) iterations += g.total_iterations;
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["threads"] = 1;
  state.counters["newton_per_group_step"] =
      static_cast<double>(iterations) /
      (static_cast<double>(state.iterations() + 1) * static_cast<double>(system.groups().size()));
  state.counters["coordinates"] = static_cast<double>(system.coordinates().size());
  state.counters["groups"] = static_cast<double>(system.groups().size());
}

void BM_StewartStep(benchmark::State& state) { RunSteps(state, "stewart", {}); }
BENCHMARK(BM_StewartStep);

void BM_NFourBarStep(benchmark::State& state) {
  RunSteps(state, "n-four-bar", {{"n", std::to_string(state.range(0))}});
}
BENCHMARK(BM_NFourBarStep)->Arg(1000)->Unit(benchmark::kMicrosecond);

// Automatic group decomposition of an n-four-bar written without groups: compiling the
// equations (the incidence comes from their terms), the transversal, the components, the
// element merges, the names and connections. "Time" is per decomposition.
void BM_DecomposeNFourBar(benchmark::State& state) {
  gesim::model::Model model =
      gesim::mechanisms::MakeMechanism("n-four-bar", {{"n", std::to_string(state.range(0))}});
  model.groups.clear();
  model.connections.clear();
  std::size_t groups = 0;
  for (auto _ : state) {
    const auto d = gesim::kinematics::Decompose(model);
    groups = d.groups.size();
    benchmark::DoNotOptimize(groups);
  }
  state.counters["groups"] = static_cast<double>(groups);
  state.counters["threads"] = 1;
}
BENCHMARK(BM_DecomposeNFourBar)->Arg(10000)->Unit(benchmark::kMillisecond);

// The decomposition alone, from equations compiled once (what System::Compile adds to its own
// work when a model has no groups).
void BM_DecomposeCompiledNFourBar(benchmark::State& state) {
  gesim::model::Model model =
      gesim::mechanisms::MakeMechanism("n-four-bar", {{"n", std::to_string(state.range(0))}});
  model.groups.clear();
  model.connections.clear();
  const auto data = gesim::kinematics::CompileEquations(model, "");
  std::size_t groups = 0;
  for (auto _ : state) {
    const auto d = gesim::kinematics::DecomposeEquations(*data);
    groups = d.groups.size();
    benchmark::DoNotOptimize(groups);
  }
  state.counters["groups"] = static_cast<double>(groups);
  state.counters["threads"] = 1;
}
BENCHMARK(BM_DecomposeCompiledNFourBar)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
