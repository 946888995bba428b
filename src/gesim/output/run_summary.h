// summary.json: what a run did (steps, per-group Newton iterations and residuals, failures),
// how long it took, with which configuration, on which machine, with which gesim.
// Field by field: docs/cli.md.
#ifndef GESIM_OUTPUT_RUN_SUMMARY_H_
#define GESIM_OUTPUT_RUN_SUMMARY_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/linalg/auto_solver.h"
#include "gesim/output/run_statistics.h"

namespace gesim::output {

struct GroupSummary {
  std::string name;
  int unknowns = 0;
  int equations = 0;
  int level = 0;
  bool terminal = false;
  std::vector<std::string> predecessors;
  // The linear-algebra backend that solved the group (linalg::BackendRegistry name); a
  // Simulation built without a SolverFactory gives every group dense-small.
  std::string backend = "dense-small";
  // Why `backend`, when the auto backend chose it (linalg/auto_solver.h); unset otherwise.
  std::optional<linalg::BackendDecision> backend_choice;
  long iterations_total = 0;
  double iterations_mean = 0.0;  // per position solve (the initial assembly included)
  int iterations_max = 0;        // the most any one step took
  double max_residual = 0.0;     // largest converged ||Phi_g||_inf
  int failures = 0;
};

struct FailureRecord {
  std::string group;  // "" when no group is to blame
  double time = 0.0;
  int step = 0;
  double residual = 0.0;
  int iterations = 0;
  std::string kind;     // singular-jacobian, no-convergence, branch-flip, non-finite
  std::string message;  // StepStatus::Describe
};

struct RunTimings {
  double check_s = 0.0;       // reading and the coherence check
  double initialise_s = 0.0;  // compile and the assembly at t = 0
  double loop_s = 0.0;        // the time-step loop (solve, record, progress)
  double write_s = 0.0;       // finishing the trajectory file (streamed during the loop)
};

struct RunConfiguration {
  std::string mode = "simple";
  int explicit_threads = 1;
  int implicit_threads = 1;
};

struct RunSummary {
  // "ok"; "failures" when the run continued past failed steps; "stopped" when a failure ended it.
  std::string status = "ok";
  std::string model_name;
  std::string model_file;
  int steps = 0;            // planned: round(tEnd / tIncr)
  int steps_completed = 0;  // time steps solved (failed ones included when continuing)
  double t_end = 0.0;
  double t_incr = 0.0;
  double absolute_tolerance = 0.0;
  double relative_tolerance = 0.0;
  double residual_tolerance = 0.0;
  int max_iterations = 0;
  bool stop_on_failure = true;
  int coordinates = 0;  // unknown coordinates
  int equations = 0;
  std::vector<std::string> outputs;
  std::vector<GroupSummary> groups;  // topological order
  double max_constraint_residual = 0.0;
  long failures_total = 0;
  std::vector<FailureRecord> failures;  // the first ones, up to the statistics' limit
  RunTimings timings;
  RunConfiguration configuration;
  std::string trajectory;  // "trajectory.csv", or "" when none was written
};

// "singular-jacobian", "no-convergence", "branch-flip", "non-finite" ("none" for success).
const char* FailureKindName(kinematics::StepStatus::Failure failure);

// The summary of a run so far: model, settings, groups and failures. Status, timings and the
// trajectory file are the caller's to set. `backends` names the backend of each group in
// System::groups() order (as the Simulation's SolverFactory made them); empty when the
// Simulation was built without a factory (every group dense-small). Throws InputError when it
// is neither empty nor one name per group.
RunSummary SummarizeRun(const kinematics::System& system, const kinematics::Simulation& simulation,
                        const RunStatistics& statistics, const std::string& model_file,
                        const std::vector<std::string>& backends = {});

// Why the auto backend chose a group's backend, as summary.json's configuration.backends[].choice
// writes it: {"reason": "small"}, or {"reason": "calibrated", "solve_us": {backend: the fastest
// factorise + solve on the group's first Jacobian, null where it failed}, "calibration_s": ...}.
nlohmann::ordered_json BackendChoiceJson(const linalg::BackendDecision& decision);

// The JSON text, with the machine (ThisMachine) and the gesim version. Numbers that are not
// finite are written as null.
std::string SummaryToJson(const RunSummary& summary);

// Writes SummaryToJson atomically; throws InputError.
void WriteSummaryJson(const RunSummary& summary, const std::string& path);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_RUN_SUMMARY_H_
