#include "gesim/run/run.h"

#include <algorithm>
#include <filesystem>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"

namespace gesim::run {

namespace {

// Before any matrix is generated: the largest estimate over the configurations to run (they
// differ in their threads only) against this machine's memory.
void RefuseWhatDoesNotFit(const tuning::RunnableModel& model,
                          const std::vector<exec::Configuration>& configurations, bool allow_large,
                          bool rows_in_memory) {
  if (allow_large) return;
  MemoryEstimate largest;
  for (const auto& c : configurations) {
    // Above the thread limit the executor refuses the configuration, saying why.
    if (static_cast<long>(c.explicit_threads) * c.implicit_threads > model::kMaxThreads) continue;
    const MemoryEstimate e = EstimateMemory(model, c, rows_in_memory);
    if (e.total() > largest.total()) largest = e;
  }
  CheckMemoryFits(model, largest, allow_large);
}

}  // namespace

std::string ModelName(const model::Model& model, const std::string& file) {
  return !model.name.empty() ? model.name : std::filesystem::path(file).stem().string();
}

std::string BesideModel(const std::string& file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(file).parent_path() / p).string();
}

RunPlan PlanRun(const model::Model& model, const std::string& file, const RunChoices& choices) {
  RunPlan plan;
  plan.file = file;
  plan.name = ModelName(model, file);
  plan.mode = choices.mode ? *choices.mode
                           : ParseMode(model.config.mode.empty() ? "simple" : model.config.mode,
                                       " in the config section of " + file);
  if (!choices.database.empty()) {
    plan.database = choices.database;
  } else if (!model.config.database.empty()) {
    plan.database = BesideModel(file, model.config.database);
  } else if (plan.mode != Mode::kSimple || choices.store_simple) {
    plan.database = BesideModel(file, "gesim.db");
  }
  plan.out_dir = !choices.out_dir.empty()
                     ? choices.out_dir
                     : BesideModel(file, (std::filesystem::path("out") / plan.name).string());
  plan.repetitions =
      choices.repetitions ? *choices.repetitions : std::max(1, model.config.repetitions);
  plan.training_passes = choices.training_passes ? *choices.training_passes : 1;
  plan.choices = choices;
  return plan;
}

PreparedRun PrepareRun(const tuning::RunnableModel& model, const RunPlan& plan) {
  PreparedRun run;
  run.plan = plan;
  const RunChoices& choices = plan.choices;
  if (plan.mode == Mode::kSimple) {
    if (choices.threads.size() > 1) {
      throw ArgumentError(
          "a simple run runs one thread pair, not " + std::to_string(choices.threads.size()),
          "simple-threads");
    }
    SimpleChoices simple;
    if (!choices.threads.empty()) simple.threads = choices.threads.front();
    simple.backends = choices.backends;
    simple.gpus = choices.gpus;
    simple.gpu_interface = choices.gpu_interface;
    run.configuration = SimpleConfiguration(model, simple);
    // A simple run streams its trajectory to its file; without files it keeps the rows for
    // the caller.
    RefuseWhatDoesNotFit(model, {run.configuration}, choices.allow_large, !choices.write_files);
    return run;
  }
  model::Scripts scripts = model.model().scripts;
  if (!choices.threads.empty()) scripts.threads = choices.threads;
  if (!choices.backends.empty()) scripts.backends = choices.backends;
  run.space = tuning::EnumerateConfigurations(scripts, tuning::MachineSpaceContext());
  for (const auto& c : run.space.configurations) {
    exec::BackendChoice::Parse({c.backend}).Validate(model.groups());
  }
  // The sweeps' runs record no trajectory.
  RefuseWhatDoesNotFit(model, run.space.configurations, choices.allow_large, false);
  return run;
}

tuning::SweepOptions NormalSweepOptions(const PreparedRun& run, const RunObserver& observer) {
  tuning::SweepOptions options;
  options.repetitions = run.plan.repetitions;
  options.allow_oversubscription = run.plan.choices.allow_oversubscription;
  options.cancel = observer.cancel;
  options.progress = observer.on_run;
  return options;
}

tuning::TrainingOptions TrainingRunOptions(const PreparedRun& run, const RunObserver& observer) {
  tuning::TrainingOptions options;
  options.repetitions = run.plan.repetitions;
  options.passes = run.plan.training_passes;
  options.cancel = observer.cancel;
  options.progress = observer.on_job;
  return options;
}

RunOutcome ExecuteRun(const tuning::RunnableModel& model, const PreparedRun& run,
                      const RunObserver& observer) {
  const RunPlan& plan = run.plan;
  RunOutcome out;
  out.mode = plan.mode;
  if (plan.mode == Mode::kSimple) {
    SimpleRunOptions options;
    options.configuration = run.configuration;
    options.allow_oversubscription = plan.choices.allow_oversubscription;
    options.out_dir = plan.out_dir;
    options.database = plan.database;
    options.check_seconds = run.check_seconds;
    options.compile_seconds = run.compile_seconds;
    options.cancel = observer.cancel;
    options.on_start = observer.on_start;
    options.on_step = observer.on_step;
    options.on_failure = observer.on_failure;
    options.on_end = observer.on_end;
    options.write_files = plan.choices.write_files;
    options.synthetic_executor = observer.synthetic_executor;
    out.simple = RunSimple(model, options);
    out.cancelled = out.simple.cancelled;
    out.ok = out.simple.ok();
    return out;
  }
  store::Database db = store::Database::Open(plan.database, tuning::ThisMachineFingerprint());
  switch (plan.mode) {
    case Mode::kNormal: {
      out.normal = tuning::RunNormalSweep(model, run.space, db, NormalSweepOptions(run, observer));
      out.cancelled = out.normal.cancelled;
      out.ok = !out.cancelled && out.normal.best.has_value();
      break;
    }
    case Mode::kTraining: {
      out.training = tuning::RunTraining(model, run.space, db, TrainingRunOptions(run, observer));
      out.cancelled = out.training.cancelled;
      out.ok = !out.cancelled;
      break;
    }
    case Mode::kAutotuning:
    case Mode::kSimple: {
      tuning::AutotuneOptions options;
      options.allow_foreign = plan.choices.allow_foreign;
      options.allow_oversubscription = plan.choices.allow_oversubscription;
      options.cancel = observer.cancel;
      options.step_progress = observer.on_autotune_step;
      out.autotuning =
          tuning::Autotune(model, run.space, db, tuning::ThisMachineFingerprint(), options);
      out.cancelled = out.autotuning.result.cancelled;
      out.ok = out.autotuning.result.ok && !out.cancelled;
      break;
    }
  }
  return out;
}

}  // namespace gesim::run
