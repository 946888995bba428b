#include "gesim/output/run_summary.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/core/version.h"
#include "gesim/output/machine_json.h"

#ifndef GESIM_BUILD_TYPE
#define GESIM_BUILD_TYPE "unknown"
#endif

namespace gesim::output {

namespace {

using json = nlohmann::ordered_json;

json Number(double value) { return std::isfinite(value) ? json(value) : json(); }

}  // namespace

const char* FailureKindName(kinematics::StepStatus::Failure failure) {
  using Failure = kinematics::StepStatus::Failure;
  switch (failure) {
    case Failure::kNone:
      return "none";
    case Failure::kSingularJacobian:
      return "singular-jacobian";
    case Failure::kNoConvergence:
      return "no-convergence";
    case Failure::kBranchFlip:
      return "branch-flip";
    case Failure::kNonFinite:
      return "non-finite";
    case Failure::kInconsistent:
      return "inconsistent";
  }
  return "unknown";
}

nlohmann::ordered_json BackendChoiceJson(const linalg::BackendDecision& d) {
  json out = {{"reason", d.reason}};
  if (d.reason != "calibrated") return out;
  json times = json::object();
  for (const auto& c : d.candidates) {
    times[c.backend] = c.failed ? json() : Number(c.solve_seconds * 1e6);
  }
  out["solve_us"] = times;
  out["calibration_s"] = Number(d.calibration_seconds);
  return out;
}

RunSummary SummarizeRun(const kinematics::System& system, const kinematics::Simulation& simulation,
                        const RunStatistics& statistics, const std::string& model_file,
                        const std::vector<std::string>& backends) {
  if (!backends.empty() && backends.size() != system.groups().size()) {
    throw InputError("run summary of '" + model_file + "': " + std::to_string(backends.size()) +
                     " backend names for " + std::to_string(system.groups().size()) +
                     " groups; give one per group, or none for the default dense-small");
  }
  RunSummary s;
  const model::Settings& settings = system.settings();
  s.model_name = system.name();
  s.model_file = model_file;
  s.steps = simulation.step_count();
  s.steps_completed = std::max(0, statistics.observed() - 1);
  s.t_end = settings.t_end.value;
  s.t_incr = settings.t_incr.value;
  s.absolute_tolerance = settings.absolute_tolerance.value;
  s.relative_tolerance = settings.relative_tolerance.value;
  s.residual_tolerance = settings.residual_tolerance.value;
  s.max_iterations = settings.max_iterations;
  s.stop_on_failure = settings.stop_on_failure;
  s.coordinates =
      static_cast<int>(std::count_if(system.coordinates().begin(), system.coordinates().end(),
                                     [](const kinematics::Coordinate& c) { return !c.fixed; }));
  s.equations = static_cast<int>(system.equations().size());
  for (int i = 0; i < system.output_count(); ++i) s.outputs.push_back(system.output_name(i));

  const auto& groups = system.groups();
  const auto& stats = simulation.group_stats();
  const int solves = std::max(1, statistics.observed());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    GroupSummary gs;
    gs.name = groups[g].name;
    gs.unknowns = static_cast<int>(groups[g].unknowns.size());
    gs.equations = static_cast<int>(groups[g].equations.size());
    gs.level = groups[g].level;
    gs.terminal = groups[g].terminal;
    for (int p : groups[g].predecessors) gs.predecessors.push_back(groups[p].name);
    if (!backends.empty()) gs.backend = backends[g];
    // The auto backend names its choice only once the run has calibrated it.
    if (const auto* chosen =
            dynamic_cast<const linalg::AutoSolver*>(&simulation.solver(static_cast<int>(g)));
        chosen != nullptr && !chosen->decision().backend.empty()) {
      gs.backend = chosen->decision().backend;
      gs.backend_choice = chosen->decision();
    }
    if (g < stats.size()) {
      gs.iterations_total = stats[g].total_iterations;
      gs.iterations_mean = static_cast<double>(stats[g].total_iterations) / solves;
      gs.max_residual = stats[g].max_residual;
      gs.failures = stats[g].failures;
    }
    gs.iterations_max = statistics.max_iterations(static_cast<int>(g));
    s.groups.push_back(std::move(gs));
  }

  s.max_constraint_residual = statistics.max_constraint_residual();
  s.failures_total = statistics.failure_count();
  for (const auto& f : statistics.failures()) {
    FailureRecord r;
    if (f.group >= 0 && static_cast<std::size_t>(f.group) < groups.size()) {
      r.group = groups[f.group].name;
    }
    r.time = f.time;
    r.step = f.step;
    r.residual = f.residual;
    r.iterations = f.iterations;
    r.kind = FailureKindName(f.failure);
    r.message = f.Describe(system);
    s.failures.push_back(std::move(r));
  }
  return s;
}

std::string SummaryToJson(const RunSummary& s) {
  json groups = json::array();
  json backends = json::array();
  for (const auto& g : s.groups) {
    groups.push_back({{"name", g.name},
                      {"unknowns", g.unknowns},
                      {"equations", g.equations},
                      {"level", g.level},
                      {"terminal", g.terminal},
                      {"predecessors", g.predecessors},
                      {"iterations",
                       {{"total", g.iterations_total},
                        {"mean", Number(g.iterations_mean)},
                        {"max", g.iterations_max}}},
                      {"max_residual", Number(g.max_residual)},
                      {"failures", g.failures}});
    json entry = {{"group", g.name}, {"backend", g.backend}};
    if (g.backend_choice) entry["choice"] = BackendChoiceJson(*g.backend_choice);
    backends.push_back(std::move(entry));
  }
  json failures = json::array();
  for (const auto& f : s.failures) {
    failures.push_back({{"group", f.group},
                        {"time", Number(f.time)},
                        {"step", f.step},
                        {"residual", Number(f.residual)},
                        {"iterations", f.iterations},
                        {"kind", f.kind},
                        {"message", f.message}});
  }
  const double steps = std::max(1, s.steps_completed);
  const double per_step_us = s.timings.loop_s / steps * 1e6;
  const MachineInfo& machine = ThisMachine();
  json out = {
      {"gesim", {{"version", kVersion}, {"build_type", GESIM_BUILD_TYPE}}},
      {"status", s.status},
      {"model", {{"name", s.model_name}, {"file", s.model_file}}},
      {"steps", s.steps},
      {"steps_completed", s.steps_completed},
      {"t_end", Number(s.t_end)},
      {"t_incr", Number(s.t_incr)},
      {"settings",
       {{"absolute_tolerance", Number(s.absolute_tolerance)},
        {"relative_tolerance", Number(s.relative_tolerance)},
        {"residual_tolerance", Number(s.residual_tolerance)},
        {"max_iterations", s.max_iterations},
        {"on_failure", s.stop_on_failure ? "stop" : "continue"}}},
      {"coordinates", s.coordinates},
      {"equations", s.equations},
      {"outputs", s.outputs},
      {"groups", groups},
      {"max_constraint_residual", Number(s.max_constraint_residual)},
      {"failures_total", s.failures_total},
      {"failures", failures},
      {"timings",
       {{"check_s", Number(s.timings.check_s)},
        {"initialise_s", Number(s.timings.initialise_s)},
        {"loop_s", Number(s.timings.loop_s)},
        {"us_per_step", Number(per_step_us)},
        {"steps_per_second", Number(s.timings.loop_s > 0.0 ? steps / s.timings.loop_s : 0.0)},
        {"write_s", Number(s.timings.write_s)}}},
      {"configuration",
       {{"mode", s.configuration.mode},
        {"explicit_threads", s.configuration.explicit_threads},
        {"implicit_threads", s.configuration.implicit_threads},
        {"backends", backends}}},
      {"machine", MachineJson(machine)},
      {"trajectory", s.trajectory.empty() ? json() : json(s.trajectory)},
  };
  // A path that is not UTF-8 (the model file as the user named it) becomes U+FFFD: the summary
  // is written whatever bytes the command line held (the model's own text is UTF-8, checked).
  return out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

void WriteSummaryJson(const RunSummary& summary, const std::string& path) {
  WriteFileAtomically(path, SummaryToJson(summary));
}

}  // namespace gesim::output
