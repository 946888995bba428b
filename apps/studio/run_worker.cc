#include "run_worker.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <utility>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/tuning/report.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::studio {

namespace {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace

run::RunPlan PlanRun(const model::Model& model, const std::string& file, const std::string& mode) {
  return PlanRun(model, file, mode, RunOptions{});
}

run::RunPlan PlanRun(const model::Model& model, const std::string& file, const std::string& mode,
                     const RunOptions& options) {
  run::RunChoices choices;
  if (!mode.empty()) choices.mode = run::ParseMode(mode);
  choices.store_simple = true;
  choices.threads = options.threads;
  choices.backends = options.backends;
  choices.gpus = options.gpus;
  choices.gpu_interface = options.gpu_interface;
  choices.allow_oversubscription = options.allow_oversubscription;
  choices.allow_foreign = options.allow_foreign;
  choices.allow_large = options.allow_large;
  return run::PlanRun(model, file, choices);
}

RunWorker::~RunWorker() {
  cancel_ = true;
  if (thread_.joinable()) thread_.join();
}

bool RunWorker::Start(model::Model model, std::string file, run::RunPlan plan,
                      std::function<void()> wake) {
  if (running_) return false;
  if (thread_.joinable()) thread_.join();  // the previous run, finished but not polled yet
  model_ = std::move(model);
  file_ = std::move(file);
  plan_ = std::move(plan);
  wake_ = std::move(wake);
  cancel_ = false;
  done_ = 0;
  planned_ = 0;
  step_time_ = 0.0;
  progress_tenths_ = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = false;
    ok_ = false;
    cancelled_ = false;
  }
  running_ = true;
  thread_ = std::thread([this] { Run(); });
  return true;
}

RunWorker::Snapshot RunWorker::Poll() {
  Snapshot s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.new_lines.swap(lines_);
    s.finished = finished_;
    s.ok = ok_;
    s.cancelled = cancelled_;
    finished_ = false;
  }
  s.done = done_;
  s.planned = planned_;
  // A simple run's progress line at each tenth of its steps it has passed since the last Poll
  // (composed here, so the step loop only stores two numbers).
  if (plan_.mode == run::Mode::kSimple && s.planned > 0 &&
      s.done * 10 >= (progress_tenths_ + 1) * s.planned) {
    progress_tenths_ = s.done * 10 / s.planned;
    // Before the worker's lines of this Poll: the last of them may be the run's end.
    s.new_lines.insert(s.new_lines.begin(),
                       "simple [" + std::to_string(s.done) + "/" + std::to_string(s.planned) +
                           "] t = " + Format("%.6g", step_time_.load(std::memory_order_relaxed)));
  }
  if (s.finished && thread_.joinable()) thread_.join();
  s.running = running_;
  return s;
}

void RunWorker::Log(std::string line) {
  std::lock_guard<std::mutex> lock(mutex_);
  lines_.push_back(std::move(line));
}

void RunWorker::Finish(bool ok) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
    ok_ = ok;
    cancelled_ = cancel_;
  }
  running_ = false;
  if (wake_) wake_();
}

namespace {

// The library's refusals in the studio's words: it has no command line to point at.
std::string InStudioTerms(const std::exception& e) {
  const auto* argument = dynamic_cast<const ArgumentError*>(&e);
  std::string text = e.what();
  if (dynamic_cast<const run::MemoryRefusalError*>(&e) != nullptr) {
    return text + " (make the model smaller, or tick allow large in the Execution panel)";
  }
  if (argument == nullptr) return text;
  if (argument->reason() == "foreign-samples") {
    return text + ". Run the training mode on this machine first, or tick allow foreign samples";
  }
  if (argument->reason() == "no-training-samples" || argument->reason() == "unpredictable") {
    return text + " (run the training mode first)";
  }
  return text;
}

}  // namespace

void RunWorker::Run() {
  bool ok = false;
  const std::string mode = run::ModeName(plan_.mode);
  try {
    Log(mode + ": " + (model_.name.empty() ? file_ : model_.name) + " (" + file_ + ")");
    const tuning::RunnableModel runnable = tuning::RunnableModel::Compile(model_, file_);
    const run::PreparedRun prepared = run::PrepareRun(runnable, plan_);
    run::RunObserver observer;
    observer.cancel = &cancel_;
    switch (plan_.mode) {
      case run::Mode::kSimple: {
        Log("simple: " + prepared.configuration.Label() + ", results in " + plan_.out_dir);
        observer.on_start = [&](int steps, double, double) { planned_ = steps; };
        // Inside the step loop: atomic stores only (no lock, no allocation); Poll writes the
        // progress lines on the GUI thread.
        observer.on_step = [&](int step, double t) {
          step_time_.store(t, std::memory_order_relaxed);
          done_.store(step, std::memory_order_release);
        };
        observer.on_failure = [&](const run::SimpleRunFailure& f) {
          Log("failure at step " + std::to_string(f.step) +
              (f.group.empty() ? std::string() : " (group " + f.group + ")") + ": " + f.message);
        };
        const run::SimpleRunOutcome outcome = run::ExecuteRun(runnable, prepared, observer).simple;
        const exec::ExecutionResult& r = outcome.result;
        if (outcome.cancelled) {
          Log("simple: cancelled after " + std::to_string(r.steps) + " steps; nothing stored");
        } else if (!outcome.ok()) {
          Log("simple: error: " + outcome.failure + "; " + outcome.summary_path + " records it");
        } else {
          Log("simple: " + outcome.status + ", " + std::to_string(outcome.steps_completed) +
              " steps in " + Format("%.4g s", r.wall_seconds) + " (" +
              Format("%.4g us/step", r.wall_seconds / std::max(1, r.steps) * 1e6) + "); wrote " +
              (outcome.trajectory_path.empty() ? "" : outcome.trajectory_path + ", ") +
              outcome.summary_path + "; stored in " + plan_.database);
          if (outcome.failures > 0) {
            Log("simple: " + std::to_string(outcome.failures) +
                " failed steps, the first: " + outcome.first_failure);
          }
        }
        ok = outcome.ok();
        break;
      }
      case run::Mode::kNormal: {
        for (const auto& note : prepared.space.notes) Log("note: " + note);
        observer.on_run = [&](const tuning::SweepProgress& p) {
          done_ = p.done;
          planned_ = p.planned;
          const std::string status = p.skipped   ? std::string("stored already, skipped")
                                     : p.run->ok ? Format("%.4g s", p.run->wall_seconds)
                                                 : "failed: " + p.run->failure;
          Log("normal [" + std::to_string(p.done) + "/" + std::to_string(p.planned) + "] " +
              p.configuration->Label() + ", repetition " + std::to_string(p.repetition + 1) + ": " +
              status);
        };
        const tuning::SweepOutcome outcome = run::ExecuteRun(runnable, prepared, observer).normal;
        Log("normal: " + std::to_string(outcome.ran) + " runs now, " +
            std::to_string(outcome.skipped) + " stored already, " + std::to_string(outcome.failed) +
            " failed, of " + std::to_string(outcome.planned) + " (sweep " + outcome.sweep + ", " +
            plan_.database + ")");
        if (outcome.cancelled) {
          Log("normal: cancelled; every finished run is stored, Execute again resumes");
        } else if (outcome.best) {
          Log("normal: best " + tuning::ConfigurationLabel(*outcome.best) + ", " +
              Format("%.4g s", outcome.best->wall_seconds));
        } else {
          Log("normal: every run failed");
        }
        ok = !outcome.cancelled && outcome.best.has_value();
        break;
      }
      case run::Mode::kTraining: {
        for (const auto& note : prepared.space.notes) Log("note: " + note);
        observer.on_job = [&](int done, int planned, const tuning::TrainingJob& job, bool skipped) {
          done_ = done;
          planned_ = planned;
          Log("training [" + std::to_string(done) + "/" + std::to_string(planned) + "] " + job.key +
              (skipped ? ": stored already, skipped" : ""));
        };
        const tuning::TrainingOutcome outcome =
            run::ExecuteRun(runnable, prepared, observer).training;
        for (const auto& note : outcome.notes) Log("note: " + note);
        Log("training: " + std::to_string(outcome.planned) + " jobs planned, " +
            std::to_string(outcome.ran) + " timed now (" + std::to_string(outcome.samples) +
            " samples), " + std::to_string(outcome.skipped) + " stored already" +
            (outcome.cancelled ? "; cancelled" : ""));
        ok = !outcome.cancelled;
        break;
      }
      case run::Mode::kAutotuning: {
        for (const auto& note : prepared.space.notes) Log("note: " + note);
        observer.on_autotune_step = [&](int step, int steps) {
          done_ = step;
          planned_ = steps;
        };
        const tuning::AutotuneOutcome outcome =
            run::ExecuteRun(runnable, prepared, observer).autotuning;
        const exec::ExecutionResult& r = outcome.result;
        if (r.cancelled) {
          Log("autotuning: cancelled; nothing stored");
        } else if (!r.ok) {
          Log("autotuning: error: the autotuned run (" + outcome.chosen.configuration.Label() +
              ") failed: " + r.failure);
        } else {
          Log("autotuning: " + outcome.chosen.configuration.Label() + ": predicted " +
              Format("%.4g s", outcome.chosen.seconds) + ", measured " +
              Format("%.4g s", r.wall_seconds) + ", " + std::to_string(r.steps) +
              " steps; stored in " + plan_.database);
        }
        ok = r.ok && !r.cancelled;
        break;
      }
    }
  } catch (const std::exception& e) {
    Log(mode + ": error: " + InStudioTerms(e));
    ok = false;
  }
  Finish(ok);
}

}  // namespace gesim::studio
