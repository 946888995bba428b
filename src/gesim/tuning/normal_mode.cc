#include "gesim/tuning/normal_mode.h"

#include <algorithm>

#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/exec/executor.h"
#include "gesim/tuning/run_record.h"

namespace gesim::tuning {

std::optional<store::RunRecord> BestRun(const std::vector<store::RunRecord>& runs) {
  std::optional<store::RunRecord> best;
  for (const auto& r : runs) {
    if (r.ok && (!best || r.wall_seconds < best->wall_seconds)) best = r;
  }
  return best;
}

SweepPlan PlanNormalSweep(const RunnableModel& model, const ConfigurationSpace& space,
                          const SweepOptions& options) {
  const int repetitions = std::max(1, options.repetitions);
  SweepPlan plan;
  plan.steps = options.steps < 0 ? model.step_count() : options.steps;
  model::Scripts scripts;  // the space as enumerated identifies the sweep
  scripts.max_threads = space.max_threads;
  scripts.threads = space.thread_pairs;
  scripts.gpus.clear();
  for (const auto& c : space.configurations) {
    if (std::find(scripts.gpus.begin(), scripts.gpus.end(), c.gpus) == scripts.gpus.end()) {
      scripts.gpus.push_back(c.gpus);
    }
    if (std::find(scripts.backends.begin(), scripts.backends.end(), c.backend) ==
        scripts.backends.end()) {
      scripts.backends.push_back(c.backend);
    }
  }
  plan.sweep = SweepId("normal", model.record().hash, scripts, repetitions, plan.steps);
  for (int rep = 0; rep < repetitions; ++rep) {
    for (std::size_t c = 0; c < space.configurations.size(); ++c) {
      SweepJob job;
      job.configuration = static_cast<int>(c);
      job.repetition = rep;
      job.key.model_hash = model.record().hash;
      job.key.mode = "normal";
      job.key.configuration = space.configurations[c].Key();
      job.key.repetition = rep;
      job.key.sweep = plan.sweep;
      plan.jobs.push_back(std::move(job));
    }
  }
  return plan;
}

std::optional<store::RunRecord> RunSweepJob(const RunnableModel& model,
                                            const ConfigurationSpace& space, const SweepPlan& plan,
                                            const SweepJob& job, const SweepOptions& options) {
  const exec::Configuration& configuration =
      space.configurations.at(static_cast<std::size_t>(job.configuration));
  const int rep = job.repetition;
  try {
    const auto workload = model.MakeWorkload();
    exec::ExecutionOptions run;
    run.configuration = configuration;
    run.allow_oversubscription = options.allow_oversubscription;
    run.steps = plan.steps;
    run.cancel = options.cancel;
    run.progress = options.step_progress;
    const exec::ExecutionResult result = exec::Execute(*workload, run);
    if (result.cancelled) return std::nullopt;
    return MakeRunRecord(model, result, "normal", plan.sweep, rep);
  } catch (const ArgumentError& e) {
    return MakeRefusedRunRecord(model, configuration, "normal", plan.sweep, rep, e.what());
  } catch (const InputError& e) {  // a backend that cannot serve a group
    return MakeRefusedRunRecord(model, configuration, "normal", plan.sweep, rep, e.what());
  } catch (const NumericalError& e) {
    return MakeRefusedRunRecord(model, configuration, "normal", plan.sweep, rep, e.what());
  }
}

SweepOutcome RunNormalSweep(const RunnableModel& model, const ConfigurationSpace& space,
                            store::Database& database, const SweepOptions& options) {
  const auto start = SteadyClock::now();
  SweepOutcome outcome;
  const SweepPlan plan = PlanNormalSweep(model, space, options);
  outcome.sweep = plan.sweep;
  outcome.planned = static_cast<int>(plan.jobs.size());
  database.StoreModel(model.record());

  SweepProgress progress;
  progress.planned = outcome.planned;
  for (const SweepJob& job : plan.jobs) {
    if (options.cancel != nullptr && options.cancel->load()) {
      outcome.cancelled = true;
      break;
    }
    progress.configuration = &space.configurations[static_cast<std::size_t>(job.configuration)];
    progress.repetition = job.repetition;
    progress.run = nullptr;
    if (database.HasRun(job.key)) {
      ++outcome.skipped;
      ++progress.done;
      progress.skipped = true;
      if (options.progress) options.progress(progress);
      continue;
    }
    std::optional<store::RunRecord> record = RunSweepJob(model, space, plan, job, options);
    if (!record) {
      outcome.cancelled = true;
      break;
    }
    record->id = database.InsertRun(*record);
    ++outcome.ran;
    if (!record->ok) ++outcome.failed;
    ++progress.done;
    progress.skipped = false;
    progress.run = &*record;
    if (options.progress) options.progress(progress);
  }
  store::RunFilter filter;
  filter.sweep = outcome.sweep;
  filter.model_hash = model.record().hash;
  outcome.runs = database.Runs(filter);
  outcome.best = BestRun(outcome.runs);
  outcome.seconds = SecondsSince(start);
  return outcome;
}

}  // namespace gesim::tuning
