// gesim bench model FILE: times the time-step loop alone (no recording, no files).
// gesim bench solvers: arrives with the backend registry (issue #3).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/core/version.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "model_input.h"

namespace gesim::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Repeat {
  long steps = 0;
  int passes = 0;
  double seconds = 0.0;
  double us_per_step() const {
    return steps > 0 ? seconds / static_cast<double>(steps) * 1e6 : 0.0;
  }
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One pass: assemble at t = 0 (untimed), then `steps` timed steps. Returns the seconds.
double Pass(const kinematics::System& system, kinematics::Simulation& sim, int steps,
            const std::string& file) {
  const kinematics::StepStatus initial = sim.Initialise();
  if (!initial.ok()) {
    throw NumericalError(file + ": " + initial.Describe(system) +
                         "; bench needs a model that runs cleanly ('gesim run' shows more)");
  }
  const auto start = Clock::now();
  for (int k = 0; k < steps; ++k) {
    const kinematics::StepStatus status = sim.Step();
    if (!status.ok()) {
      throw NumericalError(file + ": " + status.Describe(system) +
                           "; bench needs a model that runs cleanly (fewer --steps, or see "
                           "'gesim run')");
    }
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int BenchModel(const Arguments& arguments) {
  ArgParser parser(
      "gesim bench model", "FILE [--steps N] [--repeat R] [--format md|json|csv]",
      "Times the time-step loop alone (positions, velocities, accelerations; no recording and "
      "no file output): assembles at t = 0, then runs N steps, in passes repeated until each "
      "of the R repeats has run for at least MIN_TIME / R seconds. Reports microseconds per "
      "step and steps per second (median of the repeats, with min and max), the configuration "
      "and the machine. Data on stdout.");
  parser.Option("steps", 0, "N", "steps per pass (default: the model's tEnd / tIncr)")
      .Option("repeat", 0, "R", "repeats to take the median of (default 5)")
      .Option("min-time", 0, "SECONDS", "total time to measure for at least (default 0.5)")
      .Option("format", 0, "md|json|csv", "output format (default md)")
      .Option("set", 0, "KEY=VALUE", "override a setting or a parameter, as 'gesim run' does", true)
      .Positionals(1, 1, "FILE (the model file to time)")
      .Epilog("example:\n  gesim bench model stewart.yaml --format json");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const std::string format = args.Value("format", "md");
  if (format != "md" && format != "json" && format != "csv") {
    throw UsageError("gesim bench model: --format must be md, json or csv, not '" + format + "'");
  }
  const int repeats = args.Has("repeat") ? ParseInt("--repeat", args.Value("repeat"), 1) : 5;
  const double min_time =
      args.Has("min-time") ? ParseDouble("--min-time", args.Value("min-time")) : 0.5;
  const Overrides overrides = ParseOverrides(args.Values("set"));
  const std::string file = args.positional.front();

  const CheckedModel checked = ReadAndCheck(file, overrides);
  PrintDiagnostics(checked.diagnostics, file);
  if (!checked.coherent()) return kExitIncoherent;
  const kinematics::System system = kinematics::System::Compile(checked.model, file);
  kinematics::Simulation sim(system);
  const int steps = args.Has("steps") ? ParseInt("--steps", args.Value("steps"), 1)
                                      : std::max(1, sim.step_count());

  Pass(system, sim, steps, file);  // warm-up: caches, branch predictors, page faults
  std::vector<Repeat> results(static_cast<std::size_t>(repeats));
  const double target = min_time / repeats;
  for (auto& r : results) {
    do {
      r.seconds += Pass(system, sim, steps, file);
      r.steps += steps;
      ++r.passes;
    } while (r.seconds < target);
  }
  std::vector<double> us;
  for (const auto& r : results) us.push_back(r.us_per_step());
  const double median = Median(us);
  const double lo = *std::min_element(us.begin(), us.end());
  const double hi = *std::max_element(us.begin(), us.end());
  const double per_second = median > 0.0 ? 1e6 / median : 0.0;
  int unknowns = 0;
  for (const auto& c : system.coordinates()) unknowns += c.fixed ? 0 : 1;
  const MachineInfo& machine = ThisMachine();
  const std::string name = system.name();

  if (format == "json") {
    nlohmann::ordered_json repeats_json = nlohmann::ordered_json::array();
    for (const auto& r : results) {
      repeats_json.push_back({{"steps", r.steps},
                              {"passes", r.passes},
                              {"seconds", r.seconds},
                              {"us_per_step", r.us_per_step()}});
    }
    nlohmann::ordered_json backends = nlohmann::ordered_json::array();
    for (const auto& g : system.groups()) {
      backends.push_back({{"group", g.name}, {"backend", "dense-small"}});
    }
    const nlohmann::ordered_json out = {
        {"model", {{"name", name}, {"file", file}}},
        {"coordinates", unknowns},
        {"groups", system.groups().size()},
        {"steps_per_pass", steps},
        {"repeats", repeats_json},
        {"us_per_step", {{"median", median}, {"min", lo}, {"max", hi}}},
        {"steps_per_second", per_second},
        {"configuration",
         {{"mode", "simple"},
          {"explicit_threads", 1},
          {"implicit_threads", 1},
          {"backends", backends}}},
        {"machine",
         {{"cpu", machine.cpu_model},
          {"logical_cores", machine.logical_cores},
          {"os", machine.os},
          {"compiler", machine.compiler},
          {"hostname", machine.hostname}}},
        {"gesim", {{"version", kVersion}, {"build", BuildDescription()}}}};
    std::printf("%s\n", out.dump(2).c_str());
  } else if (format == "csv") {
    std::printf(
        "model,file,coordinates,groups,steps_per_pass,repeats,us_per_step_median,"
        "us_per_step_min,us_per_step_max,steps_per_second,backend,explicit_threads,"
        "implicit_threads,cpu,logical_cores\n");
    std::printf("%s,%s,%d,%zu,%d,%d,%.6g,%.6g,%.6g,%.6g,dense-small,1,1,\"%s\",%d\n", name.c_str(),
                file.c_str(), unknowns, system.groups().size(), steps, repeats, median, lo, hi,
                per_second, machine.cpu_model.c_str(), machine.logical_cores);
  } else {
    std::printf(
        "| model | coordinates | groups | steps/pass | repeats | us/step (median) | "
        "min | max | steps/s | backend | threads (E x I) |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n");
    std::printf("| %s | %d | %zu | %d | %d | %.3f | %.3f | %.3f | %.0f | dense-small | 1 x 1 |\n",
                name.c_str(), unknowns, system.groups().size(), steps, repeats, median, lo, hi,
                per_second);
    std::printf("\nmachine: %s, %d logical cores, %s; gesim %s (%s)\n", machine.cpu_model.c_str(),
                machine.logical_cores, machine.os.c_str(), kVersion, BuildDescription().c_str());
  }
  return kExitOk;
}

}  // namespace

int CommandBench(const Arguments& arguments) {
  const std::string usage =
      "usage: gesim bench model FILE [--steps N] [--repeat R] [--format md|json|csv]\n"
      "       gesim bench solvers   (arrives with issue #3)\n";
  if (arguments.empty()) {
    throw UsageError(
        "gesim bench: say what to time: 'gesim bench model FILE' ('gesim bench "
        "solvers' arrives with issue #3); see 'gesim bench --help'");
  }
  const std::string what = arguments.front();
  if (what == "-h" || what == "--help") {
    std::fputs(usage.c_str(), stdout);
    return kExitOk;
  }
  if (what == "model") return BenchModel(Arguments(arguments.begin() + 1, arguments.end()));
  if (what == "solvers") {
    throw UsageError(
        "gesim bench solvers: arrives with the backend registry (issue #3); for "
        "now time a whole model with 'gesim bench model FILE'");
  }
  throw UsageError("gesim bench: unknown benchmark '" + what +
                   "'; use 'gesim bench model FILE' ('solvers' arrives with issue #3)");
}

}  // namespace gesim::cli
