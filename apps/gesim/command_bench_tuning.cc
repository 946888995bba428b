// gesim bench tuning: the autotuner-quality benchmark (issue #4); the measuring is in
// gesim/bench/tuning_benchmark.h, this file parses and formats. Progress on stderr, the tables
// on stdout.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/bench/tuning_benchmark.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/core/version.h"
#include "gesim/tuning/table.h"
#include "interrupt.h"
#include "usage_error.h"

namespace gesim::cli {

namespace {

std::vector<std::string> TextList(const std::string& text) {
  std::vector<std::string> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) {
    if (!item.empty()) values.push_back(item);
  }
  return values;
}

}  // namespace

int BenchTuning(const Arguments& arguments) {
  ArgParser parser(
      "gesim bench tuning",
      "[--steps N] [--repetitions R] [--train-sizes N,...] [--validate-sizes N,...] "
      "[--train-sparsities P,...] [--validate-sparsities P,...] [--train-groups G,...] "
      "[--validate-groups G,...] [--backends B;...] [--db FILE] [--format md|json|csv]",
      "The autotuner's quality (the source paper's Table 5 on this machine). Trains the cost "
      "model (the training mode) on every synthetic scenario dimT = dimSG = N of the training "
      "grid, then for every scenario of the validation grid (never trained on: its sizes, "
      "sparsities and group counts must differ from the training ones) runs the normal-mode "
      "sweep over the configuration space (E x I pairs within the cores, each backend), asks "
      "the autotuner for its predicted best and reads that configuration's time from the sweep "
      "(the lowest of its repetitions, as the best's). Also the baseline 'spread the groups over "
      "the cores' (E = min(cores, numSG), I = cores / E, dense-blis above n = 60). Reports each "
      "scenario and the summary against the targets: mean slowdown <= 5 %, worst <= 15 %, "
      "training <= 25 % of the sweeps' wall time. The default grid takes 10 to 15 minutes on 2 "
      "cores. Tables on stdout, progress on stderr.");
  parser.Option("steps", 0, "N", "time steps per validation run (default 10)")
      .Option("repetitions", 0, "R", "normal-mode runs per configuration (default 3)")
      .Option("training-repetitions", 0, "R", "timed calls per training job (default 3)")
      .Option("training-passes", 0, "P",
              "times the training grid is timed; each point keeps its fastest pass (default 2)")
      .Option("training-min-time", 0, "SECONDS",
              "each training job runs at least this long (default 0.3)")
      .Option("train-sizes", 0, "N,...", "training dimT = dimSG (default 100,200,400,800)")
      .Option("validate-sizes", 0, "N,...", "validation dimT = dimSG (default 150,300,600)")
      .Option("train-sparsities", 0, "P,...", "training sparsities (default 50,70,85)")
      .Option("validate-sparsities", 0, "P,...", "validation sparsities (default 60,80)")
      .Option("train-groups", 0, "G,...", "training numSG (default 2,4,8)")
      .Option("validate-groups", 0, "G,...", "validation numSG (default 3,6)")
      .Option("backends", 0, "B;...",
              "backend choices of the space, ';'-separated, --backend syntax (default "
              "dense-small;dense-blis;sparse-klu, those built)")
      .Option("max-threads", 0, "T", "E x I limit (default the logical cores)")
      .Option("db", 0, "FILE", "keep the samples and runs in FILE (default a temporary file)")
      .Option("format", 0, "md|json|csv", "output format (default md)")
      .Positionals(0, 0, "")
      .Epilog(
          "example (about 10 s):\n  gesim bench tuning --train-sizes 40,80 "
          "--validate-sizes 60 --validate-groups 3 --steps 4");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const tuning::TableFormat format =
      tuning::ParseTableFormat(args.Value("format", "md"), "--format");
  bench::TuningBenchmarkOptions o;
  if (args.Has("steps")) o.steps = ParseInt("--steps", args.Value("steps"), 1);
  if (args.Has("repetitions")) {
    o.repetitions = ParseInt("--repetitions", args.Value("repetitions"), 1);
  }
  if (args.Has("training-passes")) {
    o.training_passes = ParseInt("--training-passes", args.Value("training-passes"), 1);
  }
  if (args.Has("training-repetitions")) {
    o.training_repetitions =
        ParseInt("--training-repetitions", args.Value("training-repetitions"), 1);
  }
  if (args.Has("training-min-time")) {
    o.training_min_seconds = ParseDouble("--training-min-time", args.Value("training-min-time"));
    if (!(o.training_min_seconds >= 0.0)) {
      throw UsageError("gesim bench tuning: --training-min-time must be 0 or more seconds");
    }
  }
  const auto list = [&](const char* name, std::vector<int>* values, int min) {
    if (args.Has(name)) *values = ParseIntList(std::string("--") + name, args.Value(name), min);
  };
  list("train-sizes", &o.train_sizes, 1);
  list("validate-sizes", &o.validate_sizes, 1);
  list("train-sparsities", &o.train_sparsities, 0);
  list("validate-sparsities", &o.validate_sparsities, 0);
  list("train-groups", &o.train_groups, 1);
  list("validate-groups", &o.validate_groups, 1);
  if (args.Has("backends")) {
    o.backends = TextList(args.Value("backends"));
    if (o.backends.empty()) throw UsageError("gesim bench tuning: --backends needs a list");
  }
  if (args.Has("max-threads")) {
    o.max_threads = ParseInt("--max-threads", args.Value("max-threads"), 1);
  }
  o.database = args.Value("db");
  bench::CheckBenchmarkOptions(o);  // every usage error before any timing
  o.cancel = &InterruptFlag();
  o.progress = [](const std::string& line) {
    std::fprintf(stderr, "bench tuning: %s\n", line.c_str());
  };

  const bench::TuningBenchmarkReport report = bench::RunTuningBenchmark(o);
  if (report.cancelled) {
    std::fprintf(stderr, "gesim bench tuning: interrupted; nothing reported%s\n",
                 o.database.empty() ? "" : (" (finished runs are in " + o.database + ")").c_str());
    return kExitFailure;
  }
  std::string text = tuning::FormatTables(bench::TuningBenchmarkTables(report), format);
  if (format == tuning::TableFormat::kMarkdown) {
    const MachineInfo& machine = ThisMachine();
    char line[512];
    std::snprintf(line, sizeof line, "\nmachine: %s, %d logical cores, %s; gesim %s (%s)\n",
                  machine.cpu_model.c_str(), machine.logical_cores, machine.os.c_str(), kVersion,
                  BuildDescription().c_str());
    text += line;
  }
  std::fputs(text.c_str(), stdout);
  return report.rows.empty() ? kExitFailure : kExitOk;
}

}  // namespace gesim::cli
