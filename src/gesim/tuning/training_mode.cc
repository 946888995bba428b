#include "gesim/tuning/training_mode.h"

#include <algorithm>
#include <map>
#include <set>

#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/executor.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/tuning/cost_model.h"
#include "gesim/tuning/routine_training.h"
#include "gesim/tuning/schedule_prediction.h"

namespace gesim::tuning {

namespace {

std::string RoutineList(const RunnableModel& model) {
  std::string list;
  for (const auto& r : model.synthetic_system()->scenario().routines) {
    list += (list.empty() ? "" : ",") + r;
  }
  return list;
}

std::string KernelKey(const TrainingJob& j, const std::string& routines) {
  return "kernel n=" + std::to_string(j.size) + " zeros=" + std::to_string(j.sparsity) +
         " pattern=" + j.pattern + " routines=" + routines + " backend=" + j.backend +
         " I=" + std::to_string(j.implicit_threads) + " c=" + std::to_string(j.concurrent);
}

}  // namespace

std::vector<std::string> GpuBackends() {
  std::vector<std::string> names;
  for (const auto& b : linalg::BackendRegistry::Instance().backends()) {
    if (std::find(b.devices.begin(), b.devices.end(), "gpu") != b.devices.end()) {
      names.push_back(b.name);
    }
  }
  return names;
}

std::vector<TrainingJob> PlanTraining(const RunnableModel& model, const ConfigurationSpace& space,
                                      const TrainingOptions& options) {
  std::vector<TrainingJob> jobs;
  std::set<std::string> keys;
  const WorkloadShape shape = model.Shape(-1);
  const std::vector<std::string> gpu = GpuBackends();
  const std::string routines = model.synthetic() ? RoutineList(model) : "";
  for (const auto& configuration : space.configurations) {
    if (!model.synthetic()) {
      TrainingJob j;
      j.mechanism = true;
      j.configuration = configuration;
      j.steps = std::max(1, std::min(model.step_count(), options.mechanism_steps));
      j.key = "mechanism model=" + model.record().hash.substr(0, 16) +
              " steps=" + std::to_string(j.steps) + " " + configuration.Key();
      if (keys.insert(j.key).second) jobs.push_back(j);
      continue;
    }
    const exec::BackendChoice choice = exec::BackendChoice::Parse({configuration.backend});
    const auto calls = GroupCalls(shape, configuration, choice.Assign(model.groups()), gpu);
    for (const auto& group : calls) {
      if (group.empty()) continue;
      const RoutineQuery& q = group.front().query;
      TrainingJob j;
      j.size = q.size;
      j.sparsity = q.sparsity;
      j.pattern = q.pattern;
      j.backend = q.backend;
      j.implicit_threads = q.implicit_threads;
      j.concurrent = q.concurrent;
      j.key = KernelKey(j, routines);
      if (keys.insert(j.key).second) jobs.push_back(j);
    }
  }
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const TrainingJob& a, const TrainingJob& b) { return a.size < b.size; });
  const std::size_t one_pass = jobs.size();
  for (int pass = 2; pass <= options.passes; ++pass) {
    for (std::size_t k = 0; k < one_pass; ++k) {
      TrainingJob j = jobs[k];
      j.key += " pass=" + std::to_string(pass);
      jobs.push_back(std::move(j));
    }
  }
  return jobs;
}

std::optional<std::string> TooSlowNote(const RunnableModel& model, const TrainingJob& job,
                                       const CostModel& guard, const TrainingOptions& options) {
  if (job.mechanism) return std::nullopt;
  // A call predicted from the smaller sizes timed so far.
  double predicted = 0.0;
  RoutineQuery q;
  q.backend = job.backend;
  q.pattern = job.pattern;
  q.size = job.size;
  q.sparsity = job.sparsity;
  q.implicit_threads = job.implicit_threads;
  q.concurrent = job.concurrent;
  for (Routine r : model.synthetic_system()->routines()) {
    q.routine = ToString(r);
    predicted += guard.Predict(q).value_or(0.0);
  }
  if (predicted <= options.max_call_seconds) return std::nullopt;
  return job.key + ": left out, predicted " + std::to_string(predicted) + " s per call (above " +
         std::to_string(options.max_call_seconds) + " s)";
}

TrainingJobResult RunTrainingJob(const RunnableModel& model, const TrainingJob& job,
                                 const TrainingOptions& options) {
  TrainingJobResult out;
  if (!job.mechanism) {
    KernelTiming timing;
    timing.size = job.size;
    timing.sparsity = job.sparsity;
    synthetic::ParsePattern(job.pattern, &timing.pattern);
    timing.routines = model.synthetic_system()->routines();
    timing.backend = job.backend;
    timing.implicit_threads = job.implicit_threads;
    timing.concurrent = job.concurrent;
    timing.repetitions = options.repetitions;
    timing.min_seconds = options.min_seconds;
    try {
      out.samples = TimeKernel(timing);
    } catch (const NumericalError& e) {
      out.note = job.key + ": " + e.what();
    }
    return out;
  }
  const WorkloadShape shape = model.Shape(-1);
  const exec::BackendChoice choice = exec::BackendChoice::Parse({job.configuration.backend});
  const auto calls =
      GroupCalls(shape, job.configuration, choice.Assign(model.groups()), GpuBackends());
  exec::ExecutionResult result;
  try {
    const auto workload = model.MakeWorkload();
    exec::ExecutionOptions run;
    run.configuration = job.configuration;
    run.steps = job.steps;
    run.cancel = options.cancel;
    result = exec::Execute(*workload, run);
  } catch (const ArgumentError& e) {
    result.ok = false;
    result.failure = e.what();
  }
  if (result.cancelled) {
    out.cancelled = true;
    return out;
  }
  if (!result.ok || result.steps < 1) {
    out.note = job.key + ": " + result.failure;
    return out;
  }
  const auto& groups = model.groups();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const RoutineTimes& times = result.group_times[g];
    for (int k = 0; k < kRoutineCount; ++k) {
      if (times.calls[static_cast<std::size_t>(k)] == 0) continue;
      store::TrainingSample s;
      s.routine = ToString(static_cast<Routine>(k));
      s.size = groups[g].size;
      s.sparsity = groups[g].sparsity;
      s.pattern = model.SamplePattern();
      s.backend = result.backends[g];
      s.implicit_threads = job.configuration.implicit_threads;
      s.concurrent = calls[g].front().query.concurrent;
      s.seconds = times.seconds[static_cast<std::size_t>(k)] / result.steps;
      s.calls = result.steps;
      out.samples.push_back(std::move(s));
    }
  }
  return out;
}

TrainingOutcome RunTraining(const RunnableModel& model, const ConfigurationSpace& space,
                            store::Database& database, const TrainingOptions& options) {
  const auto start = SteadyClock::now();
  TrainingOutcome outcome;
  const std::vector<TrainingJob> jobs = PlanTraining(model, space, options);
  outcome.planned = static_cast<int>(jobs.size());
  database.StoreModel(model.record());
  std::vector<store::TrainingSample> known = database.TrainingSamples(false);
  CostModel guard = CostModel::Fit(known);

  int done = 0;
  for (const TrainingJob& job : jobs) {
    if (options.cancel != nullptr && options.cancel->load()) {
      outcome.cancelled = true;
      break;
    }
    ++done;
    if (database.HasTrainingJob(job.key)) {
      ++outcome.skipped;
      if (options.progress) options.progress(done, outcome.planned, job, true);
      continue;
    }
    if (std::optional<std::string> note = TooSlowNote(model, job, guard, options)) {
      ++outcome.too_slow;
      outcome.notes.push_back(std::move(*note));
      if (options.progress) options.progress(done, outcome.planned, job, false);
      continue;
    }
    TrainingJobResult result = RunTrainingJob(model, job, options);
    if (result.cancelled) {
      outcome.cancelled = true;
      break;
    }
    if (!result.note.empty()) outcome.notes.push_back(std::move(result.note));
    if (!result.samples.empty()) {
      database.InsertTrainingSamples(job.key, result.samples);
      ++outcome.ran;
      outcome.samples += static_cast<int>(result.samples.size());
      known.insert(known.end(), result.samples.begin(), result.samples.end());
      guard = CostModel::Fit(known);
    }
    if (options.progress) options.progress(done, outcome.planned, job, false);
  }
  outcome.seconds = SecondsSince(start);
  return outcome;
}

}  // namespace gesim::tuning
