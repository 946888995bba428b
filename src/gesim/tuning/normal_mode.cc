#include "gesim/tuning/normal_mode.h"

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

SweepOutcome RunNormalSweep(const RunnableModel& model, const ConfigurationSpace& space,
                            store::Database& database, const SweepOptions& options) {
  const auto start = SteadyClock::now();
  const int repetitions = std::max(1, options.repetitions);
  const int steps = options.steps < 0 ? model.step_count() : options.steps;
  SweepOutcome outcome;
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
  outcome.sweep = SweepId("normal", model.record().hash, scripts, repetitions, steps);
  outcome.planned = static_cast<int>(space.configurations.size()) * repetitions;
  database.StoreModel(model.record());

  SweepProgress progress;
  progress.planned = outcome.planned;
  for (int rep = 0; rep < repetitions && !outcome.cancelled; ++rep) {
    for (const auto& configuration : space.configurations) {
      if (options.cancel != nullptr && options.cancel->load()) {
        outcome.cancelled = true;
        break;
      }
      store::RunKey key;
      key.model_hash = model.record().hash;
      key.mode = "normal";
      key.configuration = configuration.Key();
      key.repetition = rep;
      key.sweep = outcome.sweep;
      progress.configuration = &configuration;
      progress.repetition = rep;
      progress.run = nullptr;
      if (database.HasRun(key)) {
        ++outcome.skipped;
        ++progress.done;
        progress.skipped = true;
        if (options.progress) options.progress(progress);
        continue;
      }
      store::RunRecord record;
      try {
        const auto workload = model.MakeWorkload();
        exec::ExecutionOptions run;
        run.configuration = configuration;
        run.allow_oversubscription = options.allow_oversubscription;
        run.steps = steps;
        run.cancel = options.cancel;
        run.progress = options.step_progress;
        const exec::ExecutionResult result = exec::Execute(*workload, run);
        if (result.cancelled) {
          outcome.cancelled = true;
          break;
        }
        record = MakeRunRecord(model, result, "normal", outcome.sweep, rep);
      } catch (const ArgumentError& e) {
        record = MakeRefusedRunRecord(model, configuration, "normal", outcome.sweep, rep, e.what());
      } catch (const InputError& e) {  // a backend that cannot serve a group
        record = MakeRefusedRunRecord(model, configuration, "normal", outcome.sweep, rep, e.what());
      } catch (const NumericalError& e) {
        record = MakeRefusedRunRecord(model, configuration, "normal", outcome.sweep, rep, e.what());
      }
      record.id = database.InsertRun(record);
      ++outcome.ran;
      if (!record.ok) ++outcome.failed;
      ++progress.done;
      progress.skipped = false;
      progress.run = &record;
      if (options.progress) options.progress(progress);
    }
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
