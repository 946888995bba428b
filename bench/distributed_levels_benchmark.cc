// One time step of distributed levels against group size (docs/scaling.md, "Distributed
// levels"): a scenario of a terminal group and six subgroups, all of size n, solve only, run for
// a few steps by ExecuteDistributedLevels (forced) over the ranks of this MPI job. Run it under
// `mpirun -n K` (K = 1 is the one-rank run of the same loop): rank 0 alone reports. The counters
// are the step's measured time, the prediction of one rank and of K ranks, and the interconnect.
// Every rank must run the same iterations (each is collective), so the counts are fixed.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>
#include <string>

#include "gesim/distributed/distributed_levels.h"
#include "gesim/distributed/mpi_session.h"
#include "gesim/exec/synthetic_workload.h"

namespace gesim::distributed {
namespace {

MpiSession* session = nullptr;

synthetic::SyntheticSystem Scenario(int n) {
  model::Model m;
  m.name = "levels-" + std::to_string(n);
  model::Scenario s;
  s.num_sg = 6;
  s.dim_t = n;
  s.dim_sg = n;
  s.sparsity = 70;
  s.seed = 5;
  s.routines = {"solve"};
  m.scenario = s;
  m.settings.t_end = 0.001 * (n >= 1000 ? 2 : 5);
  m.settings.t_incr = 0.001;
  return synthetic::SyntheticSystem::Compile(m);
}

void BM_DistributedLevelsStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  exec::ExecutionOptions options;
  options.configuration.explicit_threads = 1;
  options.configuration.implicit_threads = 1;
  options.configuration.backend = n <= 100 ? "dense-small" : "dense-lapack";
  options.allow_oversubscription = true;
  double step = 0.0, local = 0.0, distributed = 0.0, messages = 0.0, latency = 0.0, bandwidth = 0.0;
  for (auto _ : state) {
    exec::SyntheticWorkload workload(Scenario(n));
    const run::SyntheticExecution run =
        ExecuteDistributedLevels(*session, workload, options, LevelsPolicy::kAlways);
    if (!run.result.ok) {
      state.SkipWithError(run.result.failure.c_str());
      return;
    }
    step = run.result.wall_seconds / run.result.steps;
    state.SetIterationTime(step);
    const auto d = nlohmann::json::parse(run.distribution_json);
    local = d["predicted"]["local_us_per_step"].get<double>();
    distributed = d["predicted"]["distributed_us_per_step"].get<double>();
    messages = d["predicted"]["messages_us_per_step"].get<double>();
    // One rank measures no interconnect (latency 0, bandwidth infinite: JSON null).
    latency = d["interconnect"]["latency_us"].get<double>();
    const auto& b = d["interconnect"]["bandwidth_MB_per_s"];
    bandwidth = b.is_number() ? b.get<double>() : 0.0;
  }
  state.counters["ranks"] = session->size();
  state.counters["step_us"] = step * 1e6;
  state.counters["pred_1rank_us"] = local;
  state.counters["pred_Kranks_us"] = distributed;
  state.counters["pred_msg_us"] = messages;
  state.counters["latency_us"] = latency;
  state.counters["bw_MBps"] = bandwidth;
}
BENCHMARK(BM_DistributedLevelsStep)
    ->Arg(100)
    ->Arg(300)
    ->Arg(1000)
    ->Arg(2000)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// Ranks other than 0 run every benchmark (each is collective) and print nothing.
class SilentReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};

}  // namespace
}  // namespace gesim::distributed

int main(int argc, char** argv) {
  gesim::distributed::MpiSession mpi(&argc, &argv);
  gesim::distributed::session = &mpi;
  benchmark::Initialize(&argc, argv);
  if (mpi.rank() == 0) {
    benchmark::RunSpecifiedBenchmarks();
  } else {
    gesim::distributed::SilentReporter silent;
    benchmark::RunSpecifiedBenchmarks(&silent);
  }
  benchmark::Shutdown();
  return 0;
}
