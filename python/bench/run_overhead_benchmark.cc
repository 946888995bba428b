// The C++ side of the Python module's overhead (docs/performance.md, "Python"): one simple run
// of the 1000-step four-bar through the same library sequence gesim.Model.run calls (the full
// check of the model's text, PlanRun, Compile, PrepareRun, ExecuteRun without files, the rows
// copied out), so that python/bench/run_overhead.py can subtract it from model.run()'s time.
// Reproduce: python3 python/bench/run_overhead.py BUILD
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/run/model_check_sequence.h"
#include "gesim/run/run.h"
#include "gesim/tuning/runnable_model.h"

namespace {

void FourBarRun(benchmark::State& state) {
  const std::string file = "<four-bar>";
  const std::string text = gesim::model::WriteModelText(
      gesim::mechanisms::MakeMechanism("four-bar", {{"t-end", "1"}, {"t-incr", "0.001"}}));
  for (auto _ : state) {
    const gesim::run::CheckedModel checked = gesim::run::CheckModelText(text, file);
    if (!checked.coherent()) throw std::runtime_error("four-bar: incoherent");
    gesim::run::RunChoices choices;
    choices.write_files = false;
    const gesim::run::RunPlan plan = gesim::run::PlanRun(checked.model, file, choices);
    const auto model = gesim::tuning::RunnableModel::Compile(checked.model, file);
    const gesim::run::PreparedRun prepared = gesim::run::PrepareRun(model, plan);
    std::vector<double> rows;
    gesim::run::RunObserver observer;
    observer.on_end = [&](const gesim::output::TrajectoryRecorder& r,
                          const gesim::output::RunStatistics&) {
      rows.reserve(static_cast<std::size_t>(r.rows()) * static_cast<std::size_t>(r.columns()));
      for (int i = 0; i < r.rows(); ++i) rows.insert(rows.end(), r.row(i).begin(), r.row(i).end());
    };
    const gesim::run::RunOutcome outcome = gesim::run::ExecuteRun(model, prepared, observer);
    if (!outcome.ok) throw std::runtime_error("four-bar: run failed");
    benchmark::DoNotOptimize(rows.data());
  }
}
BENCHMARK(FourBarRun)->Unit(benchmark::kMillisecond);

}  // namespace
