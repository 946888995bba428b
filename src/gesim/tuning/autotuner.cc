#include "gesim/tuning/autotuner.h"

#include <algorithm>
#include <map>

#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/schedule.h"
#include "gesim/tuning/run_record.h"
#include "gesim/tuning/step_overhead.h"
#include "gesim/tuning/training_mode.h"

namespace gesim::tuning {

namespace {

std::string Describe(const store::MachineFingerprint& m) {
  std::string text = "'" + m.cpu_model + "', " + std::to_string(m.logical_cores) + " cores";
  if (!m.gpus.empty()) text += ", " + m.gpus;
  if (!m.hostname.empty()) text += " (host " + m.hostname + ")";
  return text;
}

}  // namespace

std::vector<store::TrainingSample> UsableSamples(const store::Database& database,
                                                 const store::MachineFingerprint& this_machine,
                                                 bool allow_foreign, bool* used_foreign) {
  if (used_foreign != nullptr) *used_foreign = false;
  std::vector<store::TrainingSample> samples = database.TrainingSamples(false);
  if (!samples.empty()) return samples;
  std::vector<store::TrainingSample> all = database.TrainingSamples(true);
  if (all.empty()) {
    throw ArgumentError(database.path() + ": no training samples; run the training mode first",
                        "no-training-samples");
  }
  if (!allow_foreign) {
    std::string machines;
    for (const auto& m : database.ForeignMachines()) {
      machines += (machines.empty() ? "" : "; ") + Describe(m);
    }
    // The caller says how to train here or allow them (the CLI: --allow-foreign).
    throw ArgumentError(database.path() + ": the training samples come only from other machines (" +
                            machines + "), not from this one (" + Describe(this_machine) +
                            "); their timings would mislead the autotuner",
                        "foreign-samples");
  }
  if (used_foreign != nullptr) *used_foreign = true;
  return all;
}

std::vector<ConfigurationPrediction> PredictSpace(const RunnableModel& model,
                                                  const ConfigurationSpace& space,
                                                  const CostModel& cost, int steps) {
  const WorkloadShape shape = model.Shape(steps);
  const std::vector<std::string> gpu = GpuBackends();
  const auto& groups = model.groups();
  std::map<std::pair<int, int>, double> overheads;  // (E, G) -> seconds per step
  std::vector<ConfigurationPrediction> predictions;
  for (const auto& c : space.configurations) {
    ConfigurationPrediction p;
    p.configuration = c;
    try {
      const std::vector<std::string> backends =
          exec::BackendChoice::Parse({c.backend}).Assign(groups);
      std::vector<bool> on_gpu(groups.size(), false);
      for (std::size_t g = 0; g < groups.size(); ++g) {
        on_gpu[g] = std::find(gpu.begin(), gpu.end(), backends[g]) != gpu.end();
      }
      const exec::Schedule schedule =
          exec::MakeSchedule(groups, on_gpu, c.explicit_threads, c.gpus);
      const auto key = std::make_pair(c.explicit_threads, c.gpus);
      auto it = overheads.find(key);
      if (it == overheads.end()) {
        it = overheads.emplace(key, MeasureStepOverhead(model, c)).first;
      }
      p = PredictConfiguration(shape, c, backends, cost, it->second, gpu, schedule.threads());
    } catch (const ArgumentError& e) {
      p.ok = false;
      p.missing = e.what();
    }
    predictions.push_back(std::move(p));
  }
  std::stable_sort(predictions.begin(), predictions.end(),
                   [](const ConfigurationPrediction& a, const ConfigurationPrediction& b) {
                     if (a.ok != b.ok) return a.ok;
                     return a.ok && a.seconds < b.seconds;
                   });
  return predictions;
}

AutotuneOutcome Autotune(const RunnableModel& model, const ConfigurationSpace& space,
                         store::Database& database, const store::MachineFingerprint& this_machine,
                         const AutotuneOptions& options) {
  const auto start = SteadyClock::now();
  AutotuneOutcome outcome;
  const std::vector<store::TrainingSample> samples =
      UsableSamples(database, this_machine, options.allow_foreign, &outcome.used_foreign);
  outcome.samples = samples.size();
  const CostModel cost = CostModel::Fit(samples);
  const int steps = options.steps < 0 ? model.step_count() : options.steps;
  outcome.predictions = PredictSpace(model, space, cost, steps);
  outcome.training_free_seconds = SecondsSince(start);
  if (outcome.predictions.empty() || !outcome.predictions.front().ok) {
    const std::string why =
        outcome.predictions.empty() ? "the space is empty" : outcome.predictions.front().missing;
    throw ArgumentError("no configuration of " + model.name() +
                            " can be predicted from the training samples (" + why +
                            "); run the training mode on this model first",
                        "unpredictable");
  }
  outcome.chosen = outcome.predictions.front();
  if (!options.run) return outcome;

  const auto workload = model.MakeWorkload();
  exec::ExecutionOptions run;
  run.configuration = outcome.chosen.configuration;
  run.allow_oversubscription = options.allow_oversubscription;
  run.steps = steps;
  run.cancel = options.cancel;
  run.progress = options.step_progress;
  outcome.result = exec::Execute(*workload, run);
  outcome.ran = true;
  if (outcome.result.cancelled) return outcome;
  database.StoreModel(model.record());
  outcome.record = MakeRunRecord(model, outcome.result, "autotuning", "", 0);
  outcome.record.predicted_seconds = outcome.chosen.seconds;
  outcome.record.id = database.InsertRun(outcome.record);
  return outcome;
}

}  // namespace gesim::tuning
