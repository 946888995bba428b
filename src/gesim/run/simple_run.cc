#include "gesim/run/simple_run.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "gesim/core/atomic_file.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/core/version.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/linalg/auto_solver.h"
#include "gesim/model/model_writer.h"
#include "gesim/output/background_trajectory_sink.h"
#include "gesim/output/machine_json.h"
#include "gesim/output/run_statistics.h"
#include "gesim/output/run_summary.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/output/trajectory_sampling.h"
#include "gesim/output/trajectory_sink.h"
#include "gesim/output/trajectory_writer.h"
#include "gesim/run/recorded_mechanism.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/run_record.h"

#ifndef GESIM_BUILD_TYPE
#define GESIM_BUILD_TYPE "unknown"
#endif

namespace gesim::run {

namespace {

// A trajectory kept in memory (for on_end) bigger than this is refused before anything is
// computed; a streamed one has no such limit.
constexpr double kMaxTrajectoryBytes = 4.0 * 1024 * 1024 * 1024;

void CreateFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir + ": cannot create the output folder: " +
                     (ec ? ec.message() : std::string("a file of that name exists")) + "; " +
                     kOutFolderAdvice);
  }
}

// Only a run that was not cancelled is stored: the database keeps complete runs.
bool Store(const tuning::RunnableModel& model, const exec::ExecutionResult& result,
           const SimpleRunOptions& options) {
  if (options.database.empty() || result.cancelled) return false;
  store::Database db = store::Database::Open(options.database, tuning::ThisMachineFingerprint());
  db.StoreModel(model.record());
  db.InsertRun(tuning::MakeRunRecord(model, result, "simple", "", 0));
  return true;
}

// The trajectory file of a run while it goes: abandoned (its temporary file removed) unless
// committed, also when an exception leaves RunMechanism.
class TrajectoryFile {
 public:
  explicit TrajectoryFile(std::unique_ptr<output::TrajectorySink> sink) : sink_(std::move(sink)) {}
  ~TrajectoryFile() {
    if (sink_ && !committed_) sink_->Abandon();
  }
  TrajectoryFile(const TrajectoryFile&) = delete;
  TrajectoryFile& operator=(const TrajectoryFile&) = delete;
  output::TrajectorySink* get() const { return sink_.get(); }
  void Commit(const std::string& summary_json) {
    sink_->Commit(summary_json);
    committed_ = true;
  }
  void Abandon() { sink_->Abandon(); }

 private:
  std::unique_ptr<output::TrajectorySink> sink_;
  bool committed_ = false;
};

SimpleRunOutcome RunMechanism(const tuning::RunnableModel& model, const SimpleRunOptions& options) {
  const kinematics::System& system = *model.system();
  const model::Settings& settings = system.settings();
  const std::string& file = model.file();
  const std::string& dir = options.out_dir;
  const std::string trajectory_name = output::TrajectoryFileName(settings.trajectory_format);
  const std::string trajectory_path = (std::filesystem::path(dir) / trajectory_name).string();
  const std::string summary_path = (std::filesystem::path(dir) / "summary.json").string();
  const bool write = options.write_files;
  // A format this gesim cannot write is refused before the folder is made. The file is
  // formatted and written on a thread of its own, beside the steps.
  TrajectoryFile sink(
      write ? std::make_unique<output::BackgroundTrajectorySink>(
                  output::MakeTrajectoryWriter(settings.trajectory_format, trajectory_path))
            : nullptr);
  if (write) CreateFolder(dir);

  const bool stop = settings.stop_on_failure;
  RecordedMechanism workload(system, stop);
  const int steps = workload.step_count();
  const output::TrajectorySampling sampling(steps, settings.trajectory_every);
  // Rows stay in memory only for an on_end that wants them; a file is written while the run
  // goes, so its memory does not depend on the number of steps.
  const bool keep = options.on_end && options.keep_rows;
  int kept_rows = 0;
  if (keep) {
    kept_rows = sampling.KeptRows();
    const output::TrajectoryRecorder probe = output::TrajectoryRecorder::Keeping(system, 0);
    const double bytes = 8.0 * kept_rows * probe.columns();
    if (bytes > kMaxTrajectoryBytes) {
      throw Error(file + ": the trajectory would take " + std::to_string(bytes / 1e9) +
                  " GB of memory; " + kTrajectoryAdvice);
    }
  }
  output::TrajectoryRecorder recorder = output::TrajectoryRecorder::Keeping(system, kept_rows);
  output::RunStatistics statistics(system);
  if (sink.get() != nullptr) {
    output::TrajectoryHeader header = recorder.Header();
    header.model_name = model.name();
    header.model_text = model::WriteModelText(model.model());
    sink.get()->Begin(header);
  }
  if (options.on_start) {
    options.on_start(steps, settings.t_end.value, settings.t_incr.value);
  }

  bool stopped = false;
  kinematics::StepStatus stop_status;
  auto on_failure_step = [&](const kinematics::StepStatus& status) {
    if (options.on_failure) {
      SimpleRunFailure f;
      f.step = status.step;
      f.time = status.time;
      f.group =
          status.group >= 0 ? system.groups()[static_cast<std::size_t>(status.group)].name : "";
      f.kind = output::FailureKindName(status.failure);
      f.residual = status.residual;
      f.message = status.Describe(system);
      options.on_failure(f);
    }
    if (stop) {
      stopped = true;
      stop_status = status;
    }
  };
  // One kept row: assembled once, then to the file, the memory and on_row. Never allocates.
  output::TrajectorySink* const out = sink.get();
  auto record = [&](int step) {
    if (!sampling.Keeps(step)) return;
    const std::span<const double> row = recorder.Record(workload.simulation());
    if (out != nullptr) out->Append(row);
    if (options.on_row) options.on_row(step, row);
  };
  bool initialised = false;
  workload.after_initialise = [&](const kinematics::StepStatus& status) {
    initialised = true;
    statistics.Observe(workload.simulation(), status);
    if (!status.ok()) on_failure_step(status);
    if (!stopped) record(0);
  };

  exec::ExecutionOptions exec_options;
  exec_options.configuration = options.configuration;
  exec_options.allow_oversubscription = options.allow_oversubscription;
  exec_options.cancel = options.cancel;
  // After every step, on the calling thread: nothing here allocates unless a step fails.
  exec_options.after_step = [&](int step) {
    const kinematics::Simulation& sim = workload.simulation();
    const kinematics::StepStatus& status = workload.step_status();
    statistics.Observe(sim, status);
    if (!status.ok()) on_failure_step(status);
    record(step);
    if (options.on_step) options.on_step(step, sim.time());
  };
  const exec::ExecutionResult result = exec::Execute(workload, exec_options);
  if (!result.ok && !stopped) {
    const kinematics::StepStatus status = workload.stop_status();
    statistics.Observe(workload.simulation(), status);
    on_failure_step(status);
    stopped = true;
    stop_status = status;
  }

  if (options.on_end) options.on_end(recorder, statistics);

  // A cancel before the workload was prepared (Ctrl-C during the set-up) leaves it without a
  // simulation: the summary then describes one that never stepped.
  std::optional<kinematics::Simulation> unprepared;
  const kinematics::Simulation& final_state =
      initialised ? workload.simulation() : unprepared.emplace(system);
  output::RunSummary summary =
      output::SummarizeRun(system, final_state, statistics, file, workload.solver_names());
  summary.timings.check_s = options.check_seconds;
  summary.timings.initialise_s = options.compile_seconds + result.initialise_seconds;
  summary.timings.loop_s = result.wall_seconds;
  summary.configuration.mode = "simple";
  summary.configuration.explicit_threads = result.explicit_threads_used;
  summary.configuration.implicit_threads = result.implicit_threads_used;

  SimpleRunOutcome outcome;
  outcome.cancelled = result.cancelled;
  outcome.steps_planned = steps;
  if (write) outcome.summary_path = summary_path;

  if (stopped || result.cancelled) {
    summary.status = "stopped";
    if (write) {
      sink.Abandon();
      RemoveEarlierResult(trajectory_path);  // a stale trajectory must not pass for this run's
    }
    if (stopped && !result.cancelled) outcome.failure = stop_status.Describe(system);
  } else {
    summary.status = summary.failures_total > 0 ? "failures" : "ok";
    if (write) {
      summary.trajectory = trajectory_name;
      // The rows are in the file already: what is left is its last buffer, the sync and the
      // rename. The summary it keeps (where the format can) lacks only this time.
      const auto write_start = SteadyClock::now();
      sink.Commit(output::SummaryToJson(summary));
      summary.timings.write_s = SecondsSince(write_start);
      outcome.trajectory_path = trajectory_path;
    }
    if (summary.failures_total > 0) outcome.first_failure = summary.failures.front().message;
  }
  outcome.summary_json = output::SummaryToJson(summary);
  if (write) WriteFileAtomically(summary_path, outcome.summary_json);
  // Stored only once its files are written: a run whose results could not be written is not
  // in the database either (one transaction per run, docs/reliability.md).
  outcome.stored = Store(model, result, options);
  outcome.status = summary.status;
  outcome.steps_completed = summary.steps_completed;
  outcome.failures = summary.failures_total;
  outcome.result = result;
  return outcome;
}

// summary.json of a synthetic run: the scenario, per group its matrices, backend and routine
// timings, the configuration and the machine (docs/cli.md).
std::string SyntheticSummary(const tuning::RunnableModel& model, const SimpleRunOptions& options,
                             const exec::ExecutionResult& r, const std::string& status,
                             const std::vector<double>& checksums,
                             const std::string& distribution_json) {
  using nlohmann::ordered_json;
  const synthetic::SyntheticSystem& system = *model.synthetic_system();
  const model::Scenario& s = system.scenario();
  ordered_json groups = ordered_json::array();
  const auto& nodes = model.groups();
  for (std::size_t g = 0; g < nodes.size(); ++g) {
    ordered_json predecessors = ordered_json::array();
    for (int p : nodes[g].predecessors) {
      predecessors.push_back(nodes[static_cast<std::size_t>(p)].name);
    }
    ordered_json routines = ordered_json::object();
    if (g < r.group_times.size()) {
      for (int k = 0; k < kRoutineCount; ++k) {
        const auto i = static_cast<std::size_t>(k);
        if (r.group_times[g].calls[i] == 0) continue;
        routines[ToString(static_cast<Routine>(k))] = {{"seconds", r.group_times[g].seconds[i]},
                                                       {"calls", r.group_times[g].calls[i]}};
      }
    }
    groups.push_back({{"name", nodes[g].name},
                      {"size", nodes[g].size},
                      {"sparsity", nodes[g].sparsity},
                      {"level", nodes[g].level},
                      {"terminal", nodes[g].terminal},
                      {"predecessors", predecessors},
                      {"backend", g < r.backends.size() ? r.backends[g] : ""},
                      {"wall_s", g < r.group_wall_seconds.size() ? r.group_wall_seconds[g] : 0.0},
                      {"routines", routines},
                      // A digest of the group's final x and C: equal runs give equal bits.
                      {"checksum", g < checksums.size() ? ordered_json(checksums[g]) : nullptr}});
  }
  ordered_json backends = ordered_json::array();
  for (std::size_t g = 0; g < nodes.size() && g < r.backends.size(); ++g) {
    backends.push_back({{"group", nodes[g].name}, {"backend", r.backends[g]}});
  }
  const double per_step = r.steps > 0 ? r.wall_seconds / r.steps : 0.0;
  ordered_json routines = ordered_json::array();
  for (const auto& name : s.routines) routines.push_back(name);
  ordered_json out = {
      {"gesim", {{"version", kVersion}, {"build_type", GESIM_BUILD_TYPE}}},
      {"status", status},
      {"model", {{"name", model.name()}, {"file", model.file()}, {"synthetic", true}}},
      {"scenario",
       {{"numSG", s.num_sg},
        {"dimT", s.dim_t},
        {"dimSG", s.dim_sg},
        {"sparsity", s.sparsity},
        {"nIntIter", s.n_int_iter},
        {"pattern", synthetic::ToString(s.pattern)},
        {"routines", routines},
        {"seed", s.seed}}},
      {"steps", model.step_count()},
      {"steps_completed", r.steps},
      {"t_end", system.settings().t_end.value},
      {"t_incr", system.settings().t_incr.value},
      {"groups", groups},
      {"failure", r.ok ? nullptr : ordered_json(r.failure)},
      {"timings",
       {{"check_s", options.check_seconds},
        {"initialise_s", options.compile_seconds + r.initialise_seconds},
        {"loop_s", r.wall_seconds},
        {"us_per_step", per_step * 1e6},
        {"steps_per_second", per_step > 0.0 ? 1.0 / per_step : 0.0}}},
      {"configuration",
       {{"mode", "simple"},
        {"key", r.configuration.Key()},
        {"explicit_threads", r.configuration.explicit_threads},
        {"implicit_threads", r.configuration.implicit_threads},
        {"explicit_threads_used", r.explicit_threads_used},
        {"implicit_threads_used", r.implicit_threads_used},
        {"backend", r.configuration.backend},
        {"gpus", r.configuration.gpus},
        {"backends", backends}}},
      {"machine", output::MachineJson()},
      {"trajectory", nullptr}};
  if (!distribution_json.empty()) out["distribution"] = ordered_json::parse(distribution_json);
  // A path that is not UTF-8 (as the user named the file) becomes U+FFFD instead of an
  // exception that would leave no summary; the model's own text is UTF-8 (checked on reading).
  return out.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

SimpleRunOutcome RunSynthetic(const tuning::RunnableModel& model, const SimpleRunOptions& options) {
  const std::string summary_path =
      (std::filesystem::path(options.out_dir) / "summary.json").string();
  if (options.write_files) CreateFolder(options.out_dir);
  const synthetic::SyntheticSystem& system = *model.synthetic_system();
  const int steps = model.step_count();
  const double t_incr = system.settings().t_incr.value;
  if (options.on_start) options.on_start(steps, system.settings().t_end.value, t_incr);

  const auto workload = model.MakeWorkload();
  exec::ExecutionOptions exec_options;
  exec_options.configuration = options.configuration;
  exec_options.allow_oversubscription = options.allow_oversubscription;
  exec_options.cancel = options.cancel;
  exec_options.after_step = [&](int step) {
    if (options.on_step) options.on_step(step, step * t_incr);
  };
  SyntheticExecution execution;
  if (options.synthetic_executor) {
    execution = options.synthetic_executor(*workload, exec_options);
  } else {
    execution.result = exec::Execute(*workload, exec_options);
  }
  if (execution.checksums.empty()) execution.checksums = workload->State();
  const exec::ExecutionResult& result = execution.result;
  const std::string status = result.ok && !result.cancelled ? "ok" : "stopped";
  if (!result.ok && options.on_failure) {
    SimpleRunFailure f;
    f.step = result.steps + 1;
    f.time = (result.steps + 1) * t_incr;
    f.kind = "failure";
    f.message = result.failure;
    options.on_failure(f);
  }
  SimpleRunOutcome outcome;
  outcome.summary_json = SyntheticSummary(model, options, result, status, execution.checksums,
                                          execution.distribution_json);
  outcome.note = execution.note;
  if (options.write_files) WriteFileAtomically(summary_path, outcome.summary_json);
  outcome.status = status;
  outcome.cancelled = result.cancelled;
  if (!result.ok) outcome.failure = result.failure;
  outcome.steps_planned = steps;
  outcome.steps_completed = result.steps;
  outcome.failures = result.ok ? 0 : 1;
  if (options.write_files) outcome.summary_path = summary_path;
  outcome.stored = Store(model, result, options);
  outcome.result = result;
  return outcome;
}

}  // namespace

exec::Configuration SimpleConfiguration(const tuning::RunnableModel& model,
                                        const SimpleChoices& choices) {
  const model::RunConfig& config = model.model().config;
  exec::Configuration c;
  c.explicit_threads =
      choices.threads ? choices.threads->first : std::max(1, config.explicit_threads);
  c.implicit_threads =
      choices.threads ? choices.threads->second : std::max(1, config.implicit_threads);
  // Neither the caller nor the config names one: a mechanism's groups each get the auto
  // backend's choice; a synthetic scenario keeps dense-small (its backends are what it studies).
  std::vector<std::string> texts = choices.backends;
  if (texts.empty() && !config.backend.empty()) texts = {config.backend};
  if (texts.empty() && !model.synthetic()) texts = {linalg::kAutoBackend};
  const exec::BackendChoice choice = exec::BackendChoice::Parse(texts);
  choice.Validate(model.groups());
  c.backend = choice.ToString();
  c.gpus = choices.gpus ? *choices.gpus : config.gpus;
  exec::GpuInterface interface = exec::GpuInterface::kDevice;
  if (choices.gpu_interface) {
    interface = *choices.gpu_interface;
  } else if (!exec::ParseGpuInterface(config.gpu_interface, &interface)) {
    interface = exec::GpuInterface::kDevice;
  }
  c.gpu_interface = interface;
  return c;
}

SimpleRunOutcome RunSimple(const tuning::RunnableModel& model, const SimpleRunOptions& options) {
  return model.synthetic() ? RunSynthetic(model, options) : RunMechanism(model, options);
}

}  // namespace gesim::run
