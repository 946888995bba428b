// Time per group per routine: one GroupKernel per (backend, size, sparsity, implicit threads),
// each benchmark iteration one internal iteration (assembly, factorise, solve, multiply, add),
// with every routine's mean time as a counter (microseconds).
//
//   build/release/bench/synthetic_routines_benchmark
//       --benchmark_filter='dense-small|sparse-klu' --benchmark_min_time=0.2   (one line)
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "gesim/linalg/backend_registry.h"
#include "gesim/synthetic/dense_routines.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::synthetic {
namespace {

void Routines(benchmark::State& state, const std::string& backend, int n, int sparsity,
              int threads) {
  GroupKernel kernel(n, sparsity, Pattern::kRandom, 1,
                     linalg::BackendRegistry::Instance().Create(backend), threads);
  const std::vector<Routine> routines = {Routine::kFactorisation, Routine::kSolve,
                                         Routine::kMultiply, Routine::kAdd};
  RoutineTimes times;
  long step = 0;
  for (auto _ : state) {
    {
      RoutineTimer timer(&times, Routine::kAssembly);
      kernel.Assemble(++step);
    }
    kernel.RunRoutines(routines, &times);
  }
  for (int r = 0; r < kRoutineCount; ++r) {
    const long calls = times.calls[r];
    state.counters[std::string(ToString(static_cast<Routine>(r))) + "_us"] =
        calls > 0 ? 1e6 * times.seconds[r] / static_cast<double>(calls) : 0.0;
  }
  state.counters["nonzeros"] = kernel.pattern().nonzeros();
  state.SetLabel(DenseRoutinesLibrary());
}

// Every backend that can run here at the paper's Stewart case (12, as its platform), the
// largest size the scenario defaults are sized for (60) and a large group (400), at 70 % and
// 95 % zeros; two implicit threads from 60 up.
const bool kRegistered = [] {
  for (const auto& info : linalg::BackendRegistry::Instance().backends()) {
    if (!info.WhyUnavailable().empty()) continue;
    for (int n : {12, 60, 400}) {
      for (int sparsity : {70, 95}) {
        for (int threads : {1, 2}) {
          if (threads > 1 && n < 60) continue;
          const std::string name = "Routines/" + info.name + "/" + std::to_string(n) + "/" +
                                   std::to_string(sparsity) + "/I" + std::to_string(threads);
          benchmark::RegisterBenchmark(name.c_str(), Routines, info.name, n, sparsity, threads)
              ->Unit(benchmark::kMicrosecond);
        }
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace gesim::synthetic
