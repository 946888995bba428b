// gesim run FILE [--mode simple|normal|training|autotuning]: reads and checks the model, resolves
// the options (the command line over the model's config section) and runs the mode
// through the library's run facade (gesim/run/run.h); run_modes.h prints what each mode did.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "args.h"
#include "commands.h"
#include "exit_code_of.h"
#include "exit_codes.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/configuration.h"
#include "gesim/model/model.h"
#include "gesim/output/progress.h"
#include "gesim/run/mode.h"
#include "gesim/run/run.h"
#include "gesim/tuning/runnable_model.h"
#include "interrupt.h"
#include "model_input.h"
#include "run_modes.h"
#include "usage_error.h"
#ifdef GESIM_HAVE_MPI
#include "gesim/distributed/distributed_levels.h"
#include "gesim/distributed/mpi_session.h"
#endif

namespace gesim::cli {

namespace {

// "2x1" -> {2, 1}.
std::pair<int, int> ParseThreads(const std::string& text) {
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) {
    throw UsageError("gesim run: --threads takes EXPLICITxIMPLICIT (e.g. 2x1), not '" + text + "'");
  }
  return {ParseInt("--threads", text.substr(0, x), 1),
          ParseInt("--threads", text.substr(x + 1), 1)};
}

#ifdef GESIM_HAVE_MPI
using distributed::MpiSession;
#else
struct MpiSession {};  // no MPI in this build: always one process
#endif

// The command on this process; `mpi` is the job when it has several ranks (nullptr otherwise):
// then every rank sets up the same run, rank 0 alone prints what the set-up found, and once it
// is done `*agreed` is set and the ranks agree whether it succeeded on every one of them.
int RunOnThisRank(const Arguments& arguments, MpiSession* mpi, bool* agreed) {
#ifdef GESIM_HAVE_MPI
  const bool lead = mpi == nullptr || mpi->rank() == 0;
#else
  const bool lead = true;
#endif
  ArgParser parser(
      "gesim run", "FILE [--mode MODE] [--out DIR] [--set KEY=VALUE ...] [options]",
      "Reads and checks a model, then runs it in one of four modes (the model's config section "
      "chooses unless --mode does; docs/tuning.md):\n"
      "  simple      one run of one configuration (--threads, --backend, --gpus, else the "
      "config section's). A mechanism writes DIR/trajectory.csv (columns t, q:NAME, v:NAME, "
      "a:NAME; --levels, --every and --trajectory-format choose) while it runs, into a "
      "temporary file renamed into place at the end, and DIR/summary.json; a synthetic "
      "scenario DIR/summary.json. With --db the run is also stored.\n"
      "  normal      every configuration of the scripts section x --repetitions, each stored in "
      "the database; an interrupted sweep resumes where it stopped; the best is reported.\n"
      "  training    times the model's basic routines for every configuration and stores the "
      "samples.\n"
      "  autotuning  predicts every configuration from this machine's samples, runs the best and "
      "stores it with its prediction.\n"
      "When a step fails and onFailure is stop, the run stops with exit code 1: summary.json "
      "records the failure (status \"stopped\") and no trajectory.csv is written (one left by an "
      "earlier run is removed). With --on-failure continue the failure is recorded and the run "
      "goes on. A run that fails with an error (writing DIR, say) removes DIR/summary.json and "
      "DIR/trajectory.csv, an earlier run's included, and stores nothing.");
  parser
      .Option("mode", 0, "MODE",
              "simple, normal, training or autotuning (default: the model's "
              "config mode, else simple)")
      .Option("out", 0, "DIR", "folder for a simple run's results (default: out/MODEL_NAME)")
      .Option("set", 0, "KEY=VALUE",
              "a setting (tEnd, tIncr, absoluteTolerance, relativeTolerance, residualTolerance, "
              "maxIterations, onFailure, trajectory, trajectoryEvery, trajectoryLevels, "
              "trajectoryFormat) or a model parameter",
              true)
      .Option("every", 0, "N",
              "a mechanism's trajectory keeps every N-th step; the row at t = 0 and the last "
              "step always (default: the trajectoryEvery setting, else 1)")
      .Option("levels", 0, "q,v,a",
              "the levels the trajectory keeps of each coordinate and output: positions q, "
              "velocities v, accelerations a (default: the trajectoryLevels setting, else all)")
      .Option("trajectory-format", 0, "csv|hdf5",
              "the trajectory file: trajectory.csv or trajectory.h5 (default: the "
              "trajectoryFormat setting, else csv)")
      .Option("on-failure", 0, "stop|continue",
              "what a failed step does (default: the model's "
              "onFailure setting, else stop)")
      .Option("progress", 0, "bar|jsonl|none",
              "progress on stderr: a bar on a terminal (the default), JSON lines, or nothing")
      .Option("backend", 0, "NAME|KEY=NAME,...",
              "simple mode: the linear-algebra backend of every group, of each group class "
              "(terminal: groups without predecessors; structural: the others) or of a named "
              "group; entries combine with commas, a group's own entry first (default: the "
              "config's, else auto: dense-small for small groups, else the fastest on the group's "
              "own Jacobian; 'gesim backends' lists the names). Other modes: each "
              "--backend is one choice to try, replacing the scripts' backends",
              true)
      .Option("threads", 0, "ExI",
              "simple mode: E explicit x I implicit threads (default: the config's, else 1x1). "
              "Other modes: each --threads is one pair to try, replacing the scripts' threads",
              true)
      .Option("gpus", 0, "G", "simple mode: GPUs (default: the config's, else 0)")
      .Option("gpu-interface", 0, "device|host-solve",
              "simple mode with GPUs: keep the data on the GPU, or solve on the CPU")
      .Option("repetitions", 0, "N",
              "normal and training modes: runs (timed calls) per "
              "combination (default: the config's, else 3)")
      .Option("passes", 0, "P",
              "training mode: times the whole plan is timed, one pass after the other; each "
              "point keeps its fastest pass (default 1; 2 on a shared machine)")
      .Option("db", 0, "FILE",
              "results database (default: the config's database, else gesim.db beside the "
              "model file; simple mode stores only when one is given)")
      .Option("distribute", 0, "levels|levels-always",
              "simple mode, a synthetic scenario, under mpirun: each level's groups spread over "
              "the ranks when the predicted gain pays (levels; else rank 0 runs it alone and "
              "says why) or always (levels-always); without mpirun or on one rank the run is "
              "as without this option (docs/scaling.md)")
      .Flag("allow-foreign", 0,
            "autotuning: use training samples of other machines when this one has none")
      .Flag("allow-oversubscription", 0, "let E x I exceed the logical cores")
      .Flag("allow-large", 0,
            "run even when the estimate of the run's memory exceeds this machine's")
      .Positionals(1, 1, "FILE (the model file to run)")
      .Epilog(
          "examples:\n  gesim new stewart -o stewart.yaml\n"
          "  gesim run stewart.yaml --out out/stewart --set tEnd=2\n"
          "  gesim run stewart.yaml --set tIncr=1e-6 --every 1000 --levels q\n"
          "  gesim run stewart.yaml --backend terminal=dense-small,structural=sparse-klu\n"
          "  gesim new scenario --numSG 4 --dimT 60 --dimSG 60 -o scenario.yaml\n"
          "  gesim run scenario.yaml --mode training && gesim run scenario.yaml --mode "
          "autotuning\n"
          "  gesim run scenario.yaml --mode normal --repetitions 2 --threads 1x1 --threads 2x1\n"
          "exit codes: 0 done, 1 numerical or I/O failure (or interrupted), 2 usage, "
          "3 incoherent model");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    if (lead) std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  run::RunChoices choices;
  if (args.Has("mode")) {
    choices.mode = run::FindMode(args.Value("mode"));
    if (!choices.mode) {
      throw UsageError("gesim run: unknown mode '" + args.Value("mode") +
                       "'; modes: " + run::ModeList());
    }
  }
  const output::ProgressStyle style = output::ParseProgressStyle(args.Value("progress", "bar"));
  const std::string on_failure = args.Value("on-failure");
  if (!on_failure.empty() && on_failure != "stop" && on_failure != "continue") {
    throw UsageError("gesim run: --on-failure must be stop or continue, not '" + on_failure + "'");
  }
  Overrides overrides = ParseOverrides(args.Values("set"));
  // The trajectory's flags are its settings, applied after every --set.
  if (args.Has("every")) {
    run::AddOverride(overrides, "trajectoryEvery",
                     static_cast<double>(ParseInt("--every", args.Value("every"), 1)));
  }
  if (args.Has("levels")) {
    if (!model::ParseTrajectoryLevels(args.Value("levels"))) {
      throw UsageError("gesim run: --levels takes some of q, v, a once each (such as q,v), not '" +
                       args.Value("levels") + "'");
    }
    run::AddOverride(overrides, "trajectoryLevels", args.Value("levels"));
  }
  if (args.Has("trajectory-format")) {
    const std::string format = args.Value("trajectory-format");
    if (format != "csv" && format != "hdf5") {
      throw UsageError("gesim run: --trajectory-format must be csv or hdf5, not '" + format + "'");
    }
    run::AddOverride(overrides, "trajectoryFormat", format);
  }
  // Backend names are checked before anything is read or run (joined in simple mode later).
  const std::vector<std::string> backend_texts = args.Values("backend");
  for (const auto& text : backend_texts) exec::BackendChoice::Parse({text});
  std::vector<std::pair<int, int>> threads;
  for (const auto& text : args.Values("threads")) threads.push_back(ParseThreads(text));
  exec::GpuInterface interface = exec::GpuInterface::kDevice;
  if (args.Has("gpu-interface") &&
      !exec::ParseGpuInterface(args.Value("gpu-interface"), &interface)) {
    throw UsageError("gesim run: --gpu-interface must be device or host-solve, not '" +
                     args.Value("gpu-interface") + "'");
  }
  const std::string distribute = args.Value("distribute");
  if (args.Has("distribute") && distribute != "levels" && distribute != "levels-always") {
    throw UsageError("gesim run: --distribute takes levels or levels-always, not '" + distribute +
                     "'");
  }
  const std::string file = args.positional.front();

  // Ctrl-C from here on stops the run cleanly ("interrupted after 0 steps"); installed before
  // the model is read so that a signal during a slow start is not the default, fatal one.
  (void)InterruptFlag();

  // Read and check.
  const auto start = SteadyClock::now();
  CheckedModel checked = ReadAndCheck(file, overrides);
  if (!lead) {
    // Rank 0 shows the findings, every rank's alike.
  } else if (style == output::ProgressStyle::kJsonl) {
    // The stream stays one JSON object per line: the check's findings are events too.
    for (const Diagnostic& d : checked.diagnostics) {
      const nlohmann::ordered_json event = {
          {"event", "diagnostic"},
          {"severity", d.severity == Diagnostic::Severity::kError ? "error" : "warning"},
          {"file", file},
          {"line", d.line},
          {"element", d.element},
          {"message", d.message},
          {"hint", d.hint}};
      std::fprintf(
          stderr, "%s\n",
          event.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
    }
  } else {
    PrintDiagnostics(checked.diagnostics, file);
  }
  if (!checked.coherent()) {
    if (lead) {
      std::fprintf(stderr, "%s: incoherent model; nothing was run (see 'gesim check %s')\n",
                   file.c_str(), file.c_str());
    }
    return kExitIncoherent;
  }
  model::Model& m = checked.model;
  if (!on_failure.empty()) m.settings.stop_on_failure = on_failure == "stop";
  choices.database = args.Value("db");
  choices.out_dir =
      args.Value("out", (std::filesystem::path("out") / run::ModelName(m, file)).string());
  if (args.Has("repetitions")) {
    choices.repetitions = ParseInt("--repetitions", args.Value("repetitions"), 1);
  }
  choices.threads = threads;
  choices.backends = backend_texts;
  if (args.Has("gpus")) choices.gpus = ParseInt("--gpus", args.Value("gpus"), 0);
  if (args.Has("gpu-interface")) choices.gpu_interface = interface;
  choices.allow_foreign = args.Has("allow-foreign");
  choices.allow_oversubscription = args.Has("allow-oversubscription");
  choices.allow_large = args.Has("allow-large");
  run::RunPlan plan;
  try {
    plan = run::PlanRun(m, file, choices);
  } catch (const ArgumentError& e) {
    throw UsageError(std::string("gesim run: ") + e.what());  // an unknown mode in the config
  }
  // Under mpirun only the sweeps (run_sweeps.cc) and a synthetic scenario's levels
  // (--distribute) are spread over the ranks; any other mode would run whole on every rank into
  // the same files.
  if (mpi != nullptr && plan.mode != run::Mode::kNormal && plan.mode != run::Mode::kTraining &&
      !(plan.mode == run::Mode::kSimple && !distribute.empty())) {
    throw UsageError(
        "under mpirun only 'gesim sweep', 'gesim run --mode normal|training' and 'gesim run "
        "--distribute levels' run over the ranks; run 'gesim run' in " +
        std::string(run::ModeName(plan.mode)) + " mode without mpirun (docs/scaling.md)");
  }
  if (args.Has("passes")) {
    if (plan.mode != run::Mode::kTraining) {
      throw UsageError("gesim run: --passes is for --mode training");
    }
    plan.training_passes = ParseInt("--passes", args.Value("passes"), 1);
  }

  const auto compile_start = SteadyClock::now();
  const double check_seconds = SecondsSince(start);
  const tuning::RunnableModel runnable = tuning::RunnableModel::Compile(m, file);
  const double compile_seconds = SecondsSince(compile_start);
  if (plan.mode == run::Mode::kSimple && threads.size() > 1) {
    throw UsageError("gesim run: simple mode runs one --threads pair");
  }
  run::PreparedRun prepared;
  try {
    // A backend naming a group the model lacks: exit 2 before any output.
    prepared = run::PrepareRun(runnable, plan);
  } catch (const run::MemoryRefusalError& e) {
    throw Error(std::string(e.what()) + " (--allow-large)");
  }
  prepared.check_seconds = check_seconds;
  prepared.compile_seconds = compile_seconds;
  if (!distribute.empty() && plan.mode != run::Mode::kSimple) {
    throw UsageError("gesim run: --distribute levels is for --mode simple");
  }
  if (!distribute.empty() && !runnable.synthetic()) {
    throw UsageError("gesim run: --distribute levels is for synthetic scenarios; " + file +
                     " is a mechanism");
  }
  *agreed = true;
  run::SyntheticExecutor executor;
#ifdef GESIM_HAVE_MPI
  if (mpi != nullptr) {
    // Set up here; the run starts only if every rank set it up (CommandRun).
    if (mpi->MinOverRanks(mpi->size()) < mpi->size()) {
      mpi->MarkPeersReleased();
      return mpi->MaxOverRanks(kExitOk);
    }
    if (!distribute.empty()) {
      executor = distributed::DistributedLevelsExecutor(
          *mpi, distribute == "levels-always" ? distributed::LevelsPolicy::kAlways
                                              : distributed::LevelsPolicy::kWhenItPays);
      if (mpi->rank() != 0) {
        // Rank 0 alone writes the results folder, stores and reports.
        prepared.plan.choices.write_files = false;
        prepared.plan.database.clear();
        run::RunObserver observer;
        observer.cancel = &InterruptFlag();
        observer.synthetic_executor = executor;
        return run::ExecuteRun(runnable, prepared, observer).ok ? kExitOk : kExitFailure;
      }
    }
  }
#endif
  switch (plan.mode) {
    case run::Mode::kSimple:
      return RunSimple(runnable, prepared, style, executor);
    case run::Mode::kNormal:
      return RunNormal(runnable, prepared, style);
    case run::Mode::kTraining:
      return RunTraining(runnable, prepared, style);
    case run::Mode::kAutotuning:
      return RunAutotuning(runnable, prepared, style);
  }
  return kExitUsage;
}

}  // namespace

int CommandRun(const Arguments& arguments) {
#ifdef GESIM_HAVE_MPI
  MpiSession* mpi = MpiSession::Current();
  if (mpi != nullptr && mpi->distributed()) {
    // As gesim sweep's set-up (command_sweep.cc): no rank has sent a message yet, so a set-up
    // that fails (on every rank alike, or on some) is reported once, by the first rank it failed
    // on, and every rank returns its exit code rather than aborting the job.
    bool agreed = false;
    int code = kExitOk;
    std::exception_ptr failure;
    try {
      code = RunOnThisRank(arguments, mpi, &agreed);
    } catch (...) {
      if (agreed) throw;
      failure = std::current_exception();
      code = ExitCodeOf(failure);
    }
    if (agreed) return code;
    const int first = mpi->MinOverRanks(code != kExitOk ? mpi->rank() : mpi->size());
    if (first == mpi->size()) return code;  // every rank ended alike without failing (--help)
    code = mpi->MaxOverRanks(mpi->rank() == first ? code : kExitOk);
    mpi->MarkPeersReleased();
    if (mpi->rank() == first && failure) std::rethrow_exception(failure);
    return code;
  }
#endif
  bool agreed = false;
  return RunOnThisRank(arguments, nullptr, &agreed);
}

}  // namespace gesim::cli
