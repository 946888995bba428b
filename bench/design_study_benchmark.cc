// A design study's cost (docs/design-studies.md): the Stewart platform (gesim new stewart,
// 200 steps) over 8 heave amplitudes, the variants over 1 and 2 threads ("Time" is the whole
// study, the table written), and one variant alone, to show what the check and compilation of
// each variant add to its run.
// Reproduce: cmake --build build/release --target design_study_benchmark &&
//            build/release/bench/design_study_benchmark
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"
#include "gesim/run/design_study.h"

namespace {

namespace run = gesim::run;

// The generated Stewart platform with its heave amplitude as the parameter `heave_amp`.
std::string StewartText() {
  gesim::model::Model m = gesim::mechanisms::MakeMechanism("stewart", {{"t-incr", "0.005"}});
  std::string text = gesim::model::WriteModelText(m);
  const std::string marker = "amplitude: 0.05,";
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return text;
  text.replace(at, marker.size(), "amplitude: heave_amp,");
  const std::size_t dimension = text.find("dimension: 3\n");
  text.insert(dimension + 13, "parameters:\n  - {name: heave_amp, value: 0.05}\n");
  return text;
}

run::DesignStudy MakeStudy() {
  run::StudySpec spec;
  spec.variations = {run::ParseVariation("heave_amp=0:0.35:8")};
  return run::DesignStudy::Prepare("stewart.yaml", StewartText(), spec);
}

void BM_Study(benchmark::State& state) {
  const run::DesignStudy study = MakeStudy();
  if (!study.base().coherent() || study.variants().empty()) {
    state.SkipWithError("the Stewart study model is not coherent");
    return;
  }
  run::StudyOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.out_dir = (std::filesystem::temp_directory_path() / "gesim-design-study-bench").string();
  int assembled = 0;
  for (auto _ : state) assembled = run::RunStudy(study, options).assembled;
  std::filesystem::remove_all(options.out_dir);
  state.counters["variants"] = static_cast<double>(study.variants().size());
  state.counters["assembled"] = assembled;
  state.counters["variants_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * study.variants().size()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Study)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OneVariant(benchmark::State& state) {
  const run::DesignStudy study = MakeStudy();
  const std::string dir =
      (std::filesystem::temp_directory_path() / "gesim-design-study-bench-variant").string();
  for (auto _ : state) {
    const run::VariantOutcome v = study.RunVariant(0, {dir, false, nullptr});
    benchmark::DoNotOptimize(v.row.max_residual);
  }
}
BENCHMARK(BM_OneVariant)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
