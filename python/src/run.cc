// gesim._gesim.Model.run: the run of `gesim run` through the library's run facade (run::PlanRun,
// PrepareRun, ExecuteRun) with the GIL released while the engine runs. The observer's callbacks
// take the GIL only to call the caller's progress function and, on the main thread, to let
// Python see its signals (PyErr_CheckSignals, at most every kSignalPeriod): a KeyboardInterrupt
// or an exception of the progress function sets the cancel flag, the run stops between steps
// and stores nothing unfinished, and the exception is raised once the engine has returned.
#include "gesim/run/run.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/run/mode.h"
#include "gesim/tuning/report.h"
#include "gesim/tuning/runnable_model.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

// How often a run on the main thread lets Python handle its signals (Ctrl-C): often enough for
// a prompt KeyboardInterrupt, rarely enough that taking the GIL costs nothing measurable.
constexpr auto kSignalPeriod = std::chrono::milliseconds(5);
constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();

// The Python side of a run's observer: the progress function, the signal check and the first
// Python exception, which cancels the run.
class PythonObserver {
 public:
  PythonObserver(py::object progress, bool check_signals)
      : progress_(std::move(progress)), check_signals_(check_signals) {}
  ~PythonObserver() {
    py::gil_scoped_acquire gil;  // the callable and the pending error are Python objects
    progress_ = py::object();
    pending_.reset();
  }

  const std::atomic<bool>* cancel() const { return &cancel_; }
  bool has_progress() const { return !progress_.is_none(); }

  // Called without the GIL: progress(done, total, time), time None when `time` is NaN (the
  // sweeps). `force`: check the signals now (between a sweep's runs).
  void Report(bool force, int done, int total, double time) {
    if (cancel_.load(std::memory_order_relaxed)) return;
    const bool call = has_progress();
    bool signals = false;
    if (check_signals_) {
      const auto now = SteadyClock::now();
      if (force || now - last_check_ >= kSignalPeriod) {
        signals = true;
        last_check_ = now;
      }
    }
    if (!call && !signals) return;
    py::gil_scoped_acquire gil;
    try {
      if (signals && PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (call) {
        progress_(done, total,
                  std::isnan(time) ? py::object(py::none()) : py::object(py::float_(time)));
      }
    } catch (py::error_already_set& e) {
      pending_.emplace(std::move(e));
      cancel_.store(true);
    }
  }

  // With the GIL: raises what a callback raised.
  void RaisePending() {
    if (pending_) {
      py::error_already_set e = std::move(*pending_);
      pending_.reset();
      throw e;
    }
  }

 private:
  py::object progress_;
  bool check_signals_;
  std::atomic<bool> cancel_{false};
  SteadyClock::time_point last_check_ = SteadyClock::now();
  std::optional<py::error_already_set> pending_;
};

// What a mode's outcome says, as fields of the dict Model.run returns: every mode's block is one
// list of names and values.
using Fields = std::initializer_list<std::pair<const char*, py::object>>;
void Put(py::dict& out, Fields fields) {
  for (const auto& [key, value] : fields) out[key] = value;
}

py::dict Failure(const run::SimpleRunFailure& f) {
  py::dict d;
  d["step"] = f.step;
  d["time"] = f.time;
  d["group"] = f.group;
  d["kind"] = f.kind;
  d["residual"] = f.residual;
  d["message"] = f.message;
  return d;
}

py::dict Record(const store::RunRecord& r) {
  py::dict d;
  d["id"] = r.id;
  d["configuration"] = tuning::ConfigurationLabel(r);
  d["explicit_threads"] = r.explicit_threads;
  d["implicit_threads"] = r.implicit_threads;
  d["backend"] = r.backend;
  d["gpus"] = r.gpus;
  d["steps"] = r.steps;
  d["wall_seconds"] = r.wall_seconds;
  d["ok"] = r.ok;
  d["failure"] = r.failure;
  d["predicted_seconds"] = std::isnan(r.predicted_seconds)
                               ? py::object(py::none())
                               : py::object(py::float_(r.predicted_seconds));
  return d;
}

// The rows a mechanism's run recorded, copied out of the recorder once the steps are done.
struct Trajectory {
  std::vector<std::string> names;
  std::vector<double> data;
  py::ssize_t rows = 0;
};

py::array_t<double> ToArray(Trajectory& t) {
  const auto cols = static_cast<py::ssize_t>(t.names.size());
  auto owned = std::make_unique<std::vector<double>>(std::move(t.data));
  double* data = owned->data();
  // The capsule owns the rows from here on (released only once it exists: no leak if it throws).
  py::capsule free(owned.get(), [](void* p) { delete static_cast<std::vector<double>*>(p); });
  owned.release();
  return py::array_t<double>(
      {t.rows, cols},
      {cols * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
      data, free);
}

struct RunArguments {
  py::dict set;
  std::optional<std::string> mode;
  std::vector<std::pair<int, int>> threads;
  std::vector<std::string> backends;
  std::optional<int> gpus;
  std::string out_dir;
  bool write_files = true;
  std::string database;
  bool store = false;
  std::optional<int> repetitions;
  std::optional<int> passes;
  std::optional<bool> stop_on_failure;
  py::object progress;
  bool check_signals = false;
  bool allow_oversubscription = false;
  bool allow_foreign = false;
  bool allow_large = false;
};

py::dict Run(const PyModel& self, const RunArguments& a) {
  py::dict out;
  run::RunChoices choices;
  if (a.mode) {
    choices.mode = run::FindMode(*a.mode);
    if (!choices.mode) {
      throw ArgumentError("mode: unknown mode '" + *a.mode + "'; modes: " + run::ModeList());
    }
  }
  const run::Overrides overrides = SplitOverrides(a.set, "set");
  const auto start = SteadyClock::now();
  run::CheckedModel checked = CheckWithOverrides(self, overrides, true);
  // A copy: another Python thread may save (rename) the model while this one runs.
  const std::string file = self.file;
  out["diagnostics"] = DiagnosticList(checked.diagnostics, file);
  out["coherent"] = checked.coherent();
  if (!checked.coherent()) return out;

  model::Model& m = checked.model;
  if (a.stop_on_failure) m.settings.stop_on_failure = *a.stop_on_failure;
  choices.database = a.database;
  choices.store_simple = a.store;
  choices.out_dir = a.out_dir;
  choices.write_files = a.write_files;
  choices.repetitions = a.repetitions;
  choices.training_passes = a.passes;
  choices.threads = a.threads;
  choices.backends = a.backends;
  choices.gpus = a.gpus;
  choices.allow_oversubscription = a.allow_oversubscription;
  choices.allow_foreign = a.allow_foreign;
  choices.allow_large = a.allow_large;

  PythonObserver py_observer(a.progress, a.check_signals);
  std::vector<run::SimpleRunFailure> failures;
  Trajectory trajectory;
  run::RunOutcome outcome;
  run::PreparedRun prepared;
  std::optional<tuning::RunnableModel> runnable;
  {
    py::gil_scoped_release release;
    const run::RunPlan plan = run::PlanRun(m, file, choices);
    const auto compile_start = SteadyClock::now();
    const double check_seconds = SecondsSince(start);
    runnable.emplace(tuning::RunnableModel::Compile(m, file));
    const double compile_seconds = SecondsSince(compile_start);
    prepared = run::PrepareRun(*runnable, plan);
    prepared.check_seconds = check_seconds;
    prepared.compile_seconds = compile_seconds;

    run::RunObserver observer;
    observer.cancel = py_observer.cancel();
    int steps_planned = 0;
    observer.on_start = [&](int steps, double, double) { steps_planned = steps; };
    observer.on_step = [&](int step, double t) {
      py_observer.Report(false, step, steps_planned, t);
    };
    observer.on_failure = [&](const run::SimpleRunFailure& f) { failures.push_back(f); };
    observer.on_end = [&](const output::TrajectoryRecorder& r, const output::RunStatistics&) {
      trajectory.names = r.column_names();
      trajectory.rows = r.rows();
      trajectory.data.reserve(static_cast<std::size_t>(r.rows()) *
                              static_cast<std::size_t>(r.columns()));
      for (int i = 0; i < r.rows(); ++i) {
        const auto row = r.row(i);
        trajectory.data.insert(trajectory.data.end(), row.begin(), row.end());
      }
    };
    observer.on_run = [&](const tuning::SweepProgress& p) {
      py_observer.Report(true, p.done, p.planned, kNoTime);
    };
    observer.on_job = [&](int done, int planned, const tuning::TrainingJob&, bool) {
      py_observer.Report(true, done, planned, kNoTime);
    };
    observer.on_autotune_step = [&](int step, int steps) {
      py_observer.Report(false, step, steps, kNoTime);
    };
    outcome = run::ExecuteRun(*runnable, prepared, observer);
  }
  py_observer.RaisePending();  // KeyboardInterrupt, or the progress function's exception

  const run::RunPlan& plan = prepared.plan;
  out["mode"] = std::string(run::ModeName(plan.mode));
  out["database"] = plan.database;
  out["out_dir"] = plan.out_dir;
  out["cancelled"] = outcome.cancelled;
  out["ok"] = outcome.ok;
  py::list failure_list;
  for (const auto& f : failures) failure_list.append(Failure(f));
  out["failure_list"] = failure_list;
  switch (plan.mode) {
    case run::Mode::kSimple: {
      const run::SimpleRunOutcome& s = outcome.simple;
      std::vector<std::string> output_names;
      for (const auto& o : m.outputs) output_names.push_back(o.name);
      Put(out, {{"status", py::cast(s.status)},
                {"failure", py::cast(s.failure)},
                {"steps_planned", py::cast(s.steps_planned)},
                {"steps_completed", py::cast(s.steps_completed)},
                {"failures", py::cast(s.failures)},
                {"summary_path", py::cast(s.summary_path)},
                {"summary_json", py::cast(s.summary_json)},
                {"trajectory_path", py::cast(s.trajectory_path)},
                {"stored", py::cast(s.stored)},
                {"configuration", py::cast(s.result.configuration.Key())},
                {"wall_seconds", py::cast(s.result.wall_seconds)},
                {"columns", py::cast(trajectory.names)},
                {"output_names", py::cast(output_names)}});
      if (!runnable->synthetic()) out["data"] = ToArray(trajectory);
      break;
    }
    case run::Mode::kNormal: {
      const tuning::SweepOutcome& n = outcome.normal;
      py::list runs;
      for (const auto& r : n.runs) runs.append(Record(r));
      Put(out, {{"planned", py::cast(n.planned)},
                {"ran", py::cast(n.ran)},
                {"skipped", py::cast(n.skipped)},
                {"failed", py::cast(n.failed)},
                {"seconds", py::cast(n.seconds)},
                {"runs", runs},
                {"best", n.best ? py::object(Record(*n.best)) : py::object(py::none())}});
      break;
    }
    case run::Mode::kTraining: {
      const tuning::TrainingOutcome& t = outcome.training;
      Put(out, {{"planned", py::cast(t.planned)},
                {"ran", py::cast(t.ran)},
                {"skipped", py::cast(t.skipped)},
                {"too_slow", py::cast(t.too_slow)},
                {"samples", py::cast(t.samples)},
                {"seconds", py::cast(t.seconds)},
                {"notes", py::cast(t.notes)}});
      break;
    }
    case run::Mode::kAutotuning: {
      const tuning::AutotuneOutcome& at = outcome.autotuning;
      py::list predictions;
      for (const auto& p : at.predictions) {
        py::dict d;
        Put(d, {{"configuration", py::cast(p.configuration.Key())},
                {"ok", py::cast(p.ok)},
                {"seconds", py::cast(p.seconds)},
                {"missing", py::cast(p.missing)}});
        predictions.append(d);
      }
      Put(out, {{"chosen", py::cast(at.chosen.configuration.Key())},
                {"predicted_seconds", py::cast(at.chosen.seconds)},
                {"samples", py::cast(at.samples)},
                {"used_foreign", py::cast(at.used_foreign)},
                {"ran", py::cast(at.ran)},
                {"wall_seconds", py::cast(at.result.wall_seconds)},
                {"failure", py::cast(at.result.failure)},
                {"record", Record(at.record)},
                {"predictions", predictions}});
      break;
    }
  }
  return out;
}

}  // namespace

void RegisterRun(py::module_& m) {
  py::class_<PyModel> cls = py::reinterpret_borrow<py::class_<PyModel>>(m.attr("Model"));
  cls.def(
      "run",
      [](const PyModel& self, const py::dict& set, std::optional<std::string> mode,
         std::vector<std::pair<int, int>> threads, std::vector<std::string> backends,
         std::optional<int> gpus, std::string out_dir, bool write_files, std::string db, bool store,
         std::optional<int> repetitions, std::optional<int> passes,
         std::optional<bool> stop_on_failure, py::object progress, bool check_signals,
         bool allow_oversubscription, bool allow_foreign, bool allow_large) {
        RunArguments a;
        a.set = set;
        a.mode = std::move(mode);
        a.threads = std::move(threads);
        a.backends = std::move(backends);
        a.gpus = gpus;
        a.out_dir = std::move(out_dir);
        a.write_files = write_files;
        a.database = std::move(db);
        a.store = store;
        a.repetitions = repetitions;
        a.passes = passes;
        a.stop_on_failure = stop_on_failure;
        a.progress = std::move(progress);
        a.check_signals = check_signals;
        a.allow_oversubscription = allow_oversubscription;
        a.allow_foreign = allow_foreign;
        a.allow_large = allow_large;
        return Run(self, a);
      },
      py::arg("set"), py::arg("mode"), py::arg("threads"), py::arg("backends"), py::arg("gpus"),
      py::arg("out_dir"), py::arg("write_files"), py::arg("db"), py::arg("store"),
      py::arg("repetitions"), py::arg("passes"), py::arg("stop_on_failure"), py::arg("progress"),
      py::arg("check_signals"), py::arg("allow_oversubscription"), py::arg("allow_foreign"),
      py::arg("allow_large"), "runs the model (gesim.Model.run is the documented interface)");
}

}  // namespace gesim::python
