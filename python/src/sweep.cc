// gesim._gesim.Model.sweep: the design study of `gesim sweep` (run::DesignStudy, run::RunStudy)
// on the model's text, with the GIL released while it runs. The study runs on a thread of its
// own (and its worker threads); the calling thread waits for it without the GIL and takes the
// GIL every kSignalPeriod, or when a variant has ended, to call the progress function and, on
// the main thread, let Python see its signals: a KeyboardInterrupt or an exception of the
// progress function sets the cancel flag, the study stops between steps and writes no table, and
// the exception is raised once the study has returned.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/output/study_table.h"
#include "gesim/run/design_of_experiments.h"
#include "gesim/run/design_study.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

// As Model.run's: a prompt KeyboardInterrupt, no measurable cost.
constexpr auto kSignalPeriod = std::chrono::milliseconds(5);

py::object Number(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

// The table's columns in study.csv's order (output/study_table.h).
std::vector<std::string> Columns(const output::StudyTable& t) {
  std::vector<std::string> columns = {"variant"};
  columns.insert(columns.end(), t.quantities.begin(), t.quantities.end());
  for (const char* c : {"status", "group", "time", "step", "kind", "reason", "max_residual"}) {
    columns.emplace_back(c);
  }
  for (const auto& o : t.outputs) {
    for (const char* suffix : {":min", ":max", ":final"}) columns.push_back(o + suffix);
  }
  return columns;
}

// One row as study.csv holds it, a value per column: None where the CSV is empty.
py::list Row(const output::StudyTable& t, const output::StudyRow& r) {
  py::list row;
  row.append(r.variant);
  for (std::size_t i = 0; i < t.quantities.size(); ++i) {
    row.append(i < r.values.size() ? Number(r.values[i]) : py::object(py::none()));
  }
  row.append(r.assembled ? "assembled" : "failed");
  row.append(r.group);
  row.append(Number(r.time));
  row.append(r.step >= 0 ? py::object(py::int_(r.step)) : py::object(py::none()));
  row.append(r.kind);
  row.append(r.reason);
  row.append(Number(r.max_residual));
  for (std::size_t i = 0; i < t.outputs.size(); ++i) {
    const output::OutputExtremes e = i < r.outputs.size() ? r.outputs[i] : output::OutputExtremes{};
    row.append(Number(e.min));
    row.append(Number(e.max));
    row.append(Number(e.final));
  }
  return row;
}

struct SweepArguments {
  std::vector<std::string> variations;  // "NAME=FROM:TO[:COUNT]", parsed by the library
  std::vector<std::string> limits;      // "OUTPUT=MIN:MAX"
  std::string design;
  int samples = 0;
  std::uint64_t seed = 1;
  std::vector<std::string> backends;
  int threads = 1;
  std::string out_dir;
  bool trajectories = false;
  py::object progress;
  bool check_signals = false;
};

py::dict Sweep(const PyModel& self, const SweepArguments& a) {
  run::StudySpec spec;
  const auto design = run::ParseDesign(a.design);
  if (!design) throw ArgumentError("unknown design '" + a.design + "'; designs: grid, lhs");
  spec.design = *design;
  for (const auto& text : a.variations) spec.variations.push_back(run::ParseVariation(text));
  for (const auto& text : a.limits) spec.limits.push_back(run::ParseOutputLimit(text));
  spec.samples = a.samples;
  spec.seed = a.seed;
  spec.backends = a.backends;
  // Copies: another Python thread may edit or save the model while this one runs.
  const std::string file = self.file;
  const std::string text = self.Text();

  py::dict out;
  run::DesignStudy study;
  {
    py::gil_scoped_release release;
    study = run::DesignStudy::Prepare(file, text, spec);
  }
  out["diagnostics"] = DiagnosticList(study.base().diagnostics, file);
  out["coherent"] = study.base().coherent();
  if (!study.base().coherent()) return out;

  std::atomic<bool> cancel{false};
  std::mutex mutex;  // guards done and finished, which the waiting thread reads
  std::condition_variable changed;
  int done = 0;
  bool finished = false;
  run::StudyOptions options;
  options.threads = a.threads;
  options.out_dir = a.out_dir;
  options.trajectories = a.trajectories;
  options.cancel = &cancel;
  options.on_variant = [&](int variants_done, int, const output::StudyRow&) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      done = variants_done;
    }
    changed.notify_one();
  };

  const int total = static_cast<int>(study.variants().size());
  run::StudyOutcome outcome;
  std::exception_ptr failure;
  std::optional<py::error_already_set> pending;
  {
    py::gil_scoped_release release;
    std::thread runner([&] {
      try {
        outcome = run::RunStudy(study, options);
      } catch (...) {
        failure = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        finished = true;
      }
      changed.notify_one();
    });
    int reported = 0;
    bool stop = false;
    while (!stop) {
      int now = 0;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait_for(lock, kSignalPeriod, [&] { return finished || done != reported; });
        stop = finished;
        now = done;
      }
      const bool call = !pending && !a.progress.is_none() && now != reported;
      reported = now;
      if (pending || (!call && !a.check_signals)) continue;
      py::gil_scoped_acquire gil;
      try {
        if (a.check_signals && PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (call) a.progress(now, total, py::none());
      } catch (py::error_already_set& e) {
        pending.emplace(std::move(e));
        cancel.store(true);
      }
    }
    runner.join();
  }
  if (pending) {
    py::error_already_set e = std::move(*pending);
    pending.reset();
    throw e;  // KeyboardInterrupt, or the progress function's exception
  }
  if (failure) std::rethrow_exception(failure);

  out["cancelled"] = outcome.cancelled;
  out["columns"] = Columns(outcome.table);
  py::list rows;
  for (const auto& r : outcome.table.rows) rows.append(Row(outcome.table, r));
  out["rows"] = rows;
  out["assembled"] = outcome.assembled;
  out["failed"] = outcome.failed;
  out["csv_path"] = outcome.csv_path;
  out["json_path"] = outcome.json_path;
  return out;
}

}  // namespace

void RegisterSweep(py::module_& m) {
  py::class_<PyModel> cls = py::reinterpret_borrow<py::class_<PyModel>>(m.attr("Model"));
  cls.def(
      "sweep",
      [](const PyModel& self, std::vector<std::string> variations, std::vector<std::string> limits,
         std::string design, int samples, std::uint64_t seed, std::vector<std::string> backends,
         int threads, std::string out_dir, bool trajectories, py::object progress,
         bool check_signals) {
        SweepArguments a;
        a.variations = std::move(variations);
        a.limits = std::move(limits);
        a.design = std::move(design);
        a.samples = samples;
        a.seed = seed;
        a.backends = std::move(backends);
        a.threads = threads;
        a.out_dir = std::move(out_dir);
        a.trajectories = trajectories;
        a.progress = std::move(progress);
        a.check_signals = check_signals;
        return Sweep(self, a);
      },
      py::arg("variations"), py::arg("limits"), py::arg("design"), py::arg("samples"),
      py::arg("seed"), py::arg("backends"), py::arg("threads"), py::arg("out_dir"),
      py::arg("trajectories"), py::arg("progress"), py::arg("check_signals"),
      "runs a design study of the model (gesim.Model.sweep is the documented interface)");
}

}  // namespace gesim::python
