#include "command_sweep.h"

#include <unistd.h>

#include <cstdio>
#include <exception>
#include <string>
#include <tuple>
#include <vector>

#include "args.h"
#include "exit_code_of.h"
#include "exit_codes.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/model/model_reader.h"
#include "gesim/run/design_study.h"
#include "interrupt.h"
#include "model_input.h"
#include "usage_error.h"
#ifdef GESIM_HAVE_MPI
#include "gesim/distributed/distributed_study.h"
#include "gesim/distributed/mpi_session.h"
#endif

namespace gesim::cli {

namespace {

// The library names a variation or a limit by its text or its name ("variation 'l': ...",
// "limit 'x': ..."); the user typed --vary or --limit and the whole argument, which the message
// names instead.
std::string InSweepTerms(const std::string& text, const std::vector<std::string>& varies,
                         const std::vector<std::string>& limits) {
  for (const auto& [prefix, option, given] :
       {std::tuple{std::string("variation '"), std::string("--vary "), &varies},
        std::tuple{std::string("limit '"), std::string("--limit "), &limits}}) {
    if (text.compare(0, prefix.size(), prefix) != 0) continue;
    const std::size_t end = text.find("': ", prefix.size());
    if (end == std::string::npos) break;
    std::string named = text.substr(prefix.size(), end - prefix.size());
    for (const auto& v : *given) {
      if (v.compare(0, named.size() + 1, named + "=") == 0) {
        named = v;
        break;
      }
    }
    return "gesim sweep: " + option + named + ": " + text.substr(end + 3);
  }
  return "gesim sweep: " + text;
}

std::string Values(const run::DesignStudy& study, const output::StudyRow& row) {
  std::string out;
  const auto& variations = study.spec().variations;
  for (std::size_t i = 0; i < variations.size() && i < row.values.size(); ++i) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%s=%.6g", variations[i].name.c_str(), row.values[i]);
    out += (out.empty() ? "" : " ") + std::string(buffer);
  }
  return out;
}

// What the command line and the model file give: the study, ready to run.
struct Sweep {
  bool help = false;  // --help: nothing else is set
  std::string file;
  run::DesignStudy study;
  run::StudyOptions options;
};

// Parses the arguments, reads the file and prepares the study; prints the help when `lead`.
// Throws what gesim's commands throw (UsageError, InputError, ...); an incoherent base model is
// not an exception (study.base().coherent() says).
Sweep SetUp(const Arguments& arguments, bool lead) {
  ArgParser parser(
      "gesim sweep", "FILE --vary NAME=FROM:TO:COUNT ... --out DIR [options]",
      "A design study: runs every variant of a mechanism model over a design of experiments "
      "of its parameters and numeric settings (each variant checked, compiled and run in "
      "simple mode, no database) and writes one table, DIR/study.csv and DIR/study.json: each "
      "variant's values, its status (assembled over the whole run, or failed with the group, "
      "time and reason of the first failure), the largest constraint residual and each "
      "output's min, max and final value. The table is the same whatever --threads; it is "
      "written once every variant ran (Ctrl-C stops between variants and writes none). An "
      "earlier study's table and DIR/variants are removed first. Under mpirun -n K the variants "
      "are spread over the ranks, rank 0 writing the table (docs/scaling.md). "
      "docs/design-studies.md");
  parser
      .Option("vary", 0, "NAME=FROM:TO:COUNT",
              "a model parameter or a numeric setting (tEnd, tIncr, absoluteTolerance, "
              "relativeTolerance, residualTolerance, maxIterations) over FROM..TO; a grid takes "
              "COUNT evenly spaced values, --design lhs takes FROM:TO (COUNT ignored)",
              true)
      .Option("limit", 0, "OUTPUT=MIN:MAX",
              "a range the output must stay in: a variant that leaves it is failed (kind "
              "limit, at the first time it does), its extremes kept",
              true)
      .Option("design", 0, "grid|lhs",
              "grid: every combination of the values (default); lhs: a Latin hypercube of "
              "--samples points")
      .Option("samples", 0, "N", "--design lhs: the number of variants")
      .Option("seed", 0, "S", "--design lhs: the random seed (default 1)")
      .Option("backend", 0, "NAME|KEY=NAME,...",
              "every variant's linear-algebra backend, as gesim run's --backend (default: the "
              "model's config backend, else dense-small, not auto, so that the table is the "
              "same in every run)",
              true)
      .Option("threads", 0, "E",
              "variants run at once, one per thread (default 1; under mpirun one per rank)")
      .Option("out", 0, "DIR", "the study's folder (required)")
      .Flag("trajectories", 0,
            "keep each variant's summary.json and trajectory.csv in DIR/variants/K")
      .Positionals(1, 1, "FILE (the mechanism model)")
      .Epilog(
          "examples:\n"
          "  gesim sweep slider-crank.yaml --vary l=0.05:0.3:26 --out study\n"
          "  gesim sweep stewart.yaml --vary heave_amp=0:0.4:9 --vary roll_amp=0:30:7 --threads 2 "
          "--out workspace\n"
          "  gesim sweep four-bar.yaml --vary L1=0.5:1.5 --vary L3=2:3 --design lhs --samples "
          "50 --seed 7 --out lhs\n"
          "  gesim plot study --y piston:max -o piston.svg\n"
          "exit codes: 0 done (failed variants included), 1 I/O failure or interrupted, "
          "2 usage, 3 incoherent model");
  const Args args = parser.Parse(arguments);
  Sweep sweep;
  if (args.help) {
    if (lead) std::fputs(parser.Help().c_str(), stdout);
    sweep.help = true;
    return sweep;
  }
  run::StudySpec spec;
  const std::string design = args.Value("design", "grid");
  const auto parsed = run::ParseDesign(design);
  if (!parsed) {
    throw UsageError("gesim sweep: --design must be grid or lhs, not '" + design + "'");
  }
  spec.design = *parsed;
  const std::vector<std::string> varies = args.Values("vary");
  if (varies.empty()) {
    throw UsageError(
        "gesim sweep: name at least one --vary NAME=FROM:TO:COUNT (e.g. --vary "
        "l=0.05:0.3:26)");
  }
  for (const auto& text : varies) {
    try {
      spec.variations.push_back(run::ParseVariation(text));
    } catch (const ArgumentError& e) {
      throw UsageError(InSweepTerms(e.what(), varies, {}));
    }
    if (spec.design == run::Design::kGrid && spec.variations.back().count == 0) {
      throw UsageError("gesim sweep: --vary " + text +
                       ": a grid needs a COUNT (NAME=FROM:TO:COUNT), or use --design lhs");
    }
  }
  const std::vector<std::string> limit_texts = args.Values("limit");
  for (const auto& text : limit_texts) {
    try {
      spec.limits.push_back(run::ParseOutputLimit(text));
    } catch (const ArgumentError& e) {
      throw UsageError(InSweepTerms(e.what(), varies, limit_texts));
    }
  }
  if (spec.design == run::Design::kLatinHypercube) {
    if (!args.Has("samples")) throw UsageError("gesim sweep: --design lhs needs --samples N");
    spec.samples = ParseInt("--samples", args.Value("samples"), 1);
    spec.seed = static_cast<std::uint64_t>(ParseInt("--seed", args.Value("seed", "1"), 0));
  } else if (args.Has("samples") || args.Has("seed")) {
    throw UsageError("gesim sweep: --samples and --seed are for --design lhs");
  }
  spec.backends = args.Values("backend");
  const int threads = ParseInt("--threads", args.Value("threads", "1"), 1);
  if (!args.Has("out")) throw UsageError("gesim sweep: name the study's folder with --out DIR");
  const std::string out = args.Value("out");
  const std::string file = args.positional.front();

  const std::string text = model::ReadModelFileText(file);
  try {
    sweep.study = run::DesignStudy::Prepare(file, text, spec);
  } catch (const ArgumentError& e) {
    throw UsageError(InSweepTerms(e.what(), varies, limit_texts));
  }
  sweep.file = file;
  sweep.options.threads = threads;
  sweep.options.out_dir = out;
  sweep.options.trajectories = args.Has("trajectories");
  return sweep;
}

}  // namespace

int CommandSweep(const Arguments& arguments) {
#ifdef GESIM_HAVE_MPI
  // Under mpirun every rank sets up the same study; rank 0 alone speaks and writes the table.
  distributed::MpiSession* mpi = distributed::MpiSession::Current();
  const bool lead = mpi == nullptr || mpi->rank() == 0;
#else
  const bool lead = true;
#endif
  Sweep sweep;
  std::exception_ptr failure;
  int code = kExitOk;  // of this rank's set-up: a usage error, an unreadable or incoherent model
  try {
    sweep = SetUp(arguments, lead);
    if (!sweep.help && !sweep.study.base().coherent()) code = kExitIncoherent;
  } catch (...) {
    failure = std::current_exception();
    code = ExitCodeOf(failure);
  }
  bool reports = lead;  // this rank prints the set-up's failure
#ifdef GESIM_HAVE_MPI
  if (mpi != nullptr && mpi->distributed()) {
    // No rank has sent a message yet: a set-up that fails (on every rank alike, or on some) is
    // reported once, by the first rank it failed on, and every rank returns its exit code
    // rather than aborting the job (main() aborts only while peers may wait).
    const int first = mpi->MinOverRanks(code != kExitOk ? mpi->rank() : mpi->size());
    if (first < mpi->size()) {
      code = mpi->MaxOverRanks(mpi->rank() == first ? code : kExitOk);
      mpi->MarkPeersReleased();
      if (mpi->rank() != first) return code;
      reports = true;
    }
  }
#else
  static_cast<void>(code);  // one process: the exception or the incoherent model says it
#endif
  if (failure) std::rethrow_exception(failure);
  if (sweep.help) return kExitOk;
  const std::string& file = sweep.file;
  const run::DesignStudy& study = sweep.study;
  if (reports) PrintDiagnostics(study.base().diagnostics, file);
  if (!study.base().coherent()) {
    std::fprintf(stderr, "%s: incoherent model; nothing was run (see 'gesim check %s')\n",
                 file.c_str(), file.c_str());
    return kExitIncoherent;
  }

  const bool terminal = lead && isatty(STDERR_FILENO) != 0;
  run::StudyOptions& options = sweep.options;
  options.cancel = &InterruptFlag();
  int failed = 0;
  options.on_variant = [&](int done, int total, const output::StudyRow& row) {
    if (!row.assembled) {
      ++failed;
      if (terminal) std::fputs("\r\033[K", stderr);
      std::fprintf(stderr, "gesim sweep: variant %d (%s) failed: %s\n", row.variant,
                   Values(study, row).c_str(), row.reason.c_str());
    }
    if (terminal) {
      std::fprintf(stderr, "\r%d/%d variants, %d failed", done, total, failed);
      if (done == total) std::fputs("\n", stderr);
      std::fflush(stderr);
    }
  };
#ifdef GESIM_HAVE_MPI
  const run::StudyOutcome outcome = mpi != nullptr
                                        ? distributed::RunStudyOverRanks(*mpi, study, options)
                                        : run::RunStudy(study, options);
  if (!lead) return kExitOk;  // rank 0 reports the study
#else
  const run::StudyOutcome outcome = run::RunStudy(study, options);
#endif
  const int total = static_cast<int>(study.variants().size());
  if (outcome.cancelled) {
    if (terminal) std::fputs("\n", stderr);
    std::fprintf(stderr,
                 "gesim sweep: %s: interrupted before every variant ran (%d in all); no table was "
                 "written\n",
                 file.c_str(), total);
    return kExitFailure;
  }
  std::fprintf(stderr, "gesim sweep: %s: %d variants (%d assembled, %d failed); wrote %s, %s%s\n",
               study.name().c_str(), total, outcome.assembled, outcome.failed,
               outcome.csv_path.c_str(), outcome.json_path.c_str(),
               options.trajectories ? " and the variants' trajectories" : "");
  return kExitOk;
}

}  // namespace gesim::cli
