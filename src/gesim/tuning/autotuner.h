// The autotuning mode (DESIGN.md §5): fit the cost model to this machine's training samples,
// predict every configuration of the script space for the model at hand (schedule_prediction.h:
// the routines' predicted call times composed along the executor's DAG schedule, plus the
// measured per-step overhead), run the predicted best, store it with its prediction, and report
// the prediction beside the measurement.
//
// Samples from other machines are never mixed in silently: when this machine has none but the
// database holds another machine's, the autotuner refuses (naming the machines) unless
// `allow_foreign` is set.
#ifndef GESIM_TUNING_AUTOTUNER_H_
#define GESIM_TUNING_AUTOTUNER_H_

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "gesim/exec/executor.h"
#include "gesim/store/database.h"
#include "gesim/tuning/configuration_space.h"
#include "gesim/tuning/cost_model.h"
#include "gesim/tuning/runnable_model.h"
#include "gesim/tuning/schedule_prediction.h"

namespace gesim::tuning {

struct AutotuneOptions {
  bool allow_foreign = false;
  bool allow_oversubscription = false;
  int steps = -1;   // -1: the model's tEnd / tIncr
  bool run = true;  // false: predict only
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int step, int steps)> step_progress;
};

struct AutotuneOutcome {
  std::vector<ConfigurationPrediction> predictions;  // ascending predicted time; failed last
  ConfigurationPrediction chosen;
  bool used_foreign = false;  // samples of other machines were used (--allow-foreign)
  std::size_t samples = 0;
  bool ran = false;
  exec::ExecutionResult result;        // the chosen configuration's run
  store::RunRecord record;             // as stored (mode autotuning, predicted_seconds set)
  double training_free_seconds = 0.0;  // predicting (fit, overheads, predictions)
};

// The samples the autotuner may use: this machine's; else, when only other machines have some,
// theirs if `allow_foreign`, otherwise ArgumentError "foreign-samples" naming them and this
// machine; ArgumentError "no-training-samples" when there are none at all.
std::vector<store::TrainingSample> UsableSamples(const store::Database& database,
                                                 const store::MachineFingerprint& this_machine,
                                                 bool allow_foreign, bool* used_foreign);

// Predictions for every configuration of `space` (needs the executor for the overheads and the
// static schedule). Never throws for a configuration without training: it has ok = false.
std::vector<ConfigurationPrediction> PredictSpace(const RunnableModel& model,
                                                  const ConfigurationSpace& space,
                                                  const CostModel& cost, int steps);

AutotuneOutcome Autotune(const RunnableModel& model, const ConfigurationSpace& space,
                         store::Database& database, const store::MachineFingerprint& this_machine,
                         const AutotuneOptions& options);

}  // namespace gesim::tuning

#endif  // GESIM_TUNING_AUTOTUNER_H_
