// gesim run FILE: the kinematic analysis over time; writes DIR/trajectory.csv and
// DIR/summary.json.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "args.h"
#include "backend_choice.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/output/progress.h"
#include "gesim/output/run_statistics.h"
#include "gesim/output/run_summary.h"
#include "gesim/output/trajectory_recorder.h"
#include "model_input.h"

namespace gesim::cli {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point from) {
  return std::chrono::duration<double>(Clock::now() - from).count();
}

// A trajectory bigger than this is refused before anything is computed.
constexpr double kMaxTrajectoryBytes = 4.0 * 1024 * 1024 * 1024;

void RequireSimpleMode(const std::string& mode) {
  if (mode == "simple") return;
  if (mode == "normal" || mode == "training" || mode == "autotuning") {
    throw UsageError("gesim run: mode " + mode +
                     " arrives with the executor (issue #4); use --mode simple");
  }
  throw UsageError("gesim run: unknown mode '" + mode +
                   "'; modes: simple (normal, training and autotuning arrive with issue #4)");
}

void CreateFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir + ": cannot create the output folder: " +
                     (ec ? ec.message() : std::string("a file of that name exists")) +
                     "; choose another with --out DIR");
  }
}

}  // namespace

int CommandRun(const Arguments& arguments) {
  ArgParser parser(
      "gesim run", "FILE [--out DIR] [--set KEY=VALUE ...] [options]",
      "Reads and checks a model, then solves its kinematics at every time step (positions by "
      "Newton-Raphson per group, then velocities and accelerations) and writes "
      "DIR/trajectory.csv (columns t, q:NAME, v:NAME, a:NAME) and DIR/summary.json.\n"
      "When a step fails and onFailure is stop, the run stops with exit code 1: summary.json "
      "records the failure (status \"stopped\") and no trajectory.csv is written (one left by an "
      "earlier run is removed). With --on-failure continue the failure is recorded and the run "
      "goes on.");
  parser.Option("out", 0, "DIR", "folder for the results (default: out/MODEL_NAME)")
      .Option("set", 0, "KEY=VALUE",
              "a setting (tEnd, tIncr, absoluteTolerance, relativeTolerance, residualTolerance, "
              "maxIterations, onFailure, trajectory) or a model parameter",
              true)
      .Option("on-failure", 0, "stop|continue",
              "what a failed step does (default: the model's "
              "onFailure setting, else stop)")
      .Option("progress", 0, "bar|jsonl|none",
              "progress on stderr: a bar on a terminal (the default), JSON lines, or nothing")
      .Option("backend", 0, "NAME|KEY=NAME,...",
              "the linear-algebra backend of every group, of each group class (terminal: "
              "groups without predecessors; structural: the others) or of a named group; "
              "entries combine with commas, a group's own entry first (default dense-small; "
              "'gesim backends' lists the names)",
              true)
      .Option("mode", 0, "MODE", "execution mode: simple (normal, training, autotuning: issue #4)")
      .Option("db", 0, "FILE", "results database (arrives with the database module)")
      .Positionals(1, 1, "FILE (the model file to run)")
      .Epilog(
          "example:\n  gesim new stewart -o stewart.yaml\n"
          "  gesim run stewart.yaml --out out/stewart --set tEnd=2\n"
          "  gesim run stewart.yaml --backend terminal=dense-small,structural=sparse-klu\n"
          "exit codes: 0 done, 1 numerical or I/O failure, 2 usage, 3 incoherent model");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  RequireSimpleMode(args.Value("mode", "simple"));
  if (args.Has("db")) {
    throw UsageError(
        "gesim run: --db arrives with the results database (a later issue); "
        "run without it");
  }
  const output::ProgressStyle style = output::ParseProgressStyle(args.Value("progress", "bar"));
  std::string on_failure = args.Value("on-failure");
  if (!on_failure.empty() && on_failure != "stop" && on_failure != "continue") {
    throw UsageError("gesim run: --on-failure must be stop or continue, not '" + on_failure + "'");
  }
  const Overrides overrides = ParseOverrides(args.Values("set"));
  const BackendChoice backends = BackendChoice::Parse(args.Values("backend"));
  const std::string file = args.positional.front();

  // Read and check.
  const auto start = Clock::now();
  CheckedModel checked = ReadAndCheck(file, overrides);
  PrintDiagnostics(checked.diagnostics, file);
  if (!checked.coherent()) {
    std::fprintf(stderr, "%s: incoherent model; nothing was run (see 'gesim check %s')\n",
                 file.c_str(), file.c_str());
    return kExitIncoherent;
  }
  if (!on_failure.empty()) checked.model.settings.stop_on_failure = on_failure == "stop";
  const double check_s = Seconds(start);

  // Compile and assemble at t = 0.
  const auto init_start = Clock::now();
  const kinematics::System system = kinematics::System::Compile(checked.model, file);
  const std::string name =
      system.name().empty() ? std::filesystem::path(file).stem().string() : system.name();
  const std::string dir = args.Value("out", (std::filesystem::path("out") / name).string());
  CreateFolder(dir);
  const std::string csv_path = (std::filesystem::path(dir) / "trajectory.csv").string();
  const std::string summary_path = (std::filesystem::path(dir) / "summary.json").string();

  backends.Validate(system);
  // The name of the solver each group actually got, for summary.json.
  std::vector<std::string> used(system.groups().size());
  const kinematics::SolverFactory make = backends.Factory();
  kinematics::Simulation sim(
      system, [&](const kinematics::GroupInfo& group, const linalg::SparsityPattern& pattern) {
        auto solver = make(group, pattern);
        for (std::size_t g = 0; g < used.size(); ++g) {
          if (system.groups()[g].name == group.name) used[g] = solver->name();
        }
        return solver;
      });
  const int steps = sim.step_count();
  const bool stop = system.settings().stop_on_failure;
  {
    output::TrajectoryRecorder probe(system, 0);
    const double bytes = 8.0 * (steps + 1.0) * probe.columns();
    if (bytes > kMaxTrajectoryBytes) {
      throw Error(file + ": the trajectory would take " + std::to_string(bytes / 1e9) +
                  " GB of memory; write only the outputs (--set trajectory=outputs), or fewer "
                  "steps (--set tIncr=...)");
    }
  }
  output::TrajectoryRecorder recorder(system, steps);
  output::RunStatistics statistics(system);
  output::ProgressReporter progress(style);
  progress.Start(name, steps, system.settings().t_end.value, system.settings().t_incr.value);

  bool stopped = false;
  kinematics::StepStatus stop_status;
  auto on_failure_step = [&](const kinematics::StepStatus& status) {
    const std::string group =
        status.group >= 0 ? system.groups()[static_cast<std::size_t>(status.group)].name : "";
    progress.Failure(status.step, status.time, group, output::FailureKindName(status.failure),
                     status.residual, status.Describe(system));
    if (stop) {
      stopped = true;
      stop_status = status;
    }
  };

  const kinematics::StepStatus initial = sim.Initialise();
  statistics.Observe(sim, initial);
  if (!initial.ok()) on_failure_step(initial);
  if (!stopped) recorder.Record(sim);
  const double initialise_s = Seconds(init_start);

  // The time-step loop: nothing in it allocates unless a step fails.
  const auto loop_start = Clock::now();
  for (int k = 1; k <= steps && !stopped; ++k) {
    const kinematics::StepStatus status = sim.Step();
    statistics.Observe(sim, status);
    if (!status.ok()) {
      on_failure_step(status);
      if (stopped) break;
    }
    recorder.Record(sim);
    progress.Update(k, sim.time());
  }
  const double loop_s = Seconds(loop_start);

  output::RunSummary summary = output::SummarizeRun(system, sim, statistics, file, used);
  summary.timings.check_s = check_s;
  summary.timings.initialise_s = initialise_s;
  summary.timings.loop_s = loop_s;

  if (stopped) {
    summary.status = "stopped";
    std::error_code ec;
    std::filesystem::remove(csv_path, ec);  // a stale trajectory must not pass for this run's
    output::WriteSummaryJson(summary, summary_path);
    progress.Done(summary.status, summary.steps_completed, summary.failures_total, Seconds(start),
                  dir);
    std::fprintf(stderr,
                 "%s: error: %s\n"
                 "the run stopped (onFailure: stop); %s records the failure, no trajectory was "
                 "written. Try a smaller tIncr, more maxIterations, a looser residualTolerance, "
                 "or --on-failure continue\n",
                 file.c_str(), stop_status.Describe(system).c_str(), summary_path.c_str());
    return kExitFailure;
  }

  const auto write_start = Clock::now();
  recorder.WriteCsv(csv_path);
  summary.timings.write_s = Seconds(write_start);
  summary.trajectory = "trajectory.csv";
  summary.status = summary.failures_total > 0 ? "failures" : "ok";
  output::WriteSummaryJson(summary, summary_path);
  progress.Done(summary.status, summary.steps_completed, summary.failures_total, Seconds(start),
                dir);

  if (style != output::ProgressStyle::kJsonl) {
    if (summary.failures_total > 0) {
      std::fprintf(stderr, "%s: warning: %ld failed step%s (first: %s); see %s\n", file.c_str(),
                   summary.failures_total, summary.failures_total == 1 ? "" : "s",
                   summary.failures.front().message.c_str(), summary_path.c_str());
    }
    std::fprintf(stderr, "gesim run: %s: %d steps in %.3g s (%.3g us/step); wrote %s, %s\n",
                 name.c_str(), summary.steps_completed, loop_s,
                 loop_s / std::max(1, summary.steps_completed) * 1e6, csv_path.c_str(),
                 summary_path.c_str());
  }
  return kExitOk;
}

}  // namespace gesim::cli
