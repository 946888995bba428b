// gesim run --mode simple: one run of one configuration through the library's simple mode
// through the run facade (gesim/run/run.h, which gesim-studio's Execute also calls); here only
// the progress on stderr and the closing messages.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "exit_codes.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/output/progress.h"
#include "gesim/run/run.h"
#include "interrupt.h"
#include "run_modes.h"

namespace gesim::cli {

namespace {

// After a run that failed with an exception (an I/O error on --out, say), the folder must not
// hold files that pass for this run's result: the results of an earlier run there are removed
// too (docs/cli.md, "Output files"). Best effort: the error being reported matters more.
void RemoveResults(const std::string& dir) {
  for (const char* name : {"summary.json", "trajectory.csv", "trajectory.h5"}) {
    RemoveEarlierResult((std::filesystem::path(dir) / name).string());
  }
}

// Replaces `end` at the end of `text` by `with`; false when `text` does not end so.
bool ReplaceEnd(std::string* text, const std::string& end, const std::string& with) {
  if (text->size() < end.size() || text->compare(text->size() - end.size(), end.size(), end) != 0) {
    return false;
  }
  *text = text->substr(0, text->size() - end.size()) + with;
  return true;
}

std::string Where(const run::RunPlan& plan) {
  return plan.database.empty() ? std::string() : "; stored in " + plan.database;
}

}  // namespace

int RunSimple(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
              output::ProgressStyle style, const run::SyntheticExecutor& executor) {
  const auto start = SteadyClock::now();
  const run::RunPlan& plan = prepared.plan;
  const std::string& file = plan.file;
  output::ProgressReporter progress(style);
  run::RunObserver observer;
  observer.cancel = &InterruptFlag();
  observer.synthetic_executor = executor;
  observer.on_start = [&](int steps, double t_end, double t_incr) {
    progress.Start(model.name(), steps, t_end, t_incr);
  };
  observer.on_failure = [&](const run::SimpleRunFailure& f) {
    progress.Failure(f.step, f.time, f.group, f.kind, f.residual, f.message);
  };
  int steps_done = 0;
  observer.on_step = [&](int step, double t) {
    steps_done = step;
    progress.Update(step, t);
  };
  run::SimpleRunOutcome outcome;
  try {
    outcome = run::ExecuteRun(model, prepared, observer).simple;
  } catch (const ArgumentError&) {
    progress.Done("error", steps_done, 0, SecondsSince(start));  // refused before anything ran
    throw;
  } catch (const Error& e) {
    RemoveResults(plan.out_dir);
    // The event stream still ends with its `done`; the error goes to stderr from main.
    progress.Done("error", steps_done, 0, SecondsSince(start));
    // The library's advice in this command's options.
    std::string text = e.what();
    if (ReplaceEnd(&text, run::kOutFolderAdvice, "choose another with --out DIR")) {
      throw InputError(text);
    }
    if (ReplaceEnd(&text, run::kTrajectoryAdvice,
                   "write only the outputs (--set trajectory=outputs), or fewer steps (--set "
                   "tIncr=...)")) {
      throw Error(text);
    }
    throw;
  } catch (...) {
    RemoveResults(plan.out_dir);
    progress.Done("error", steps_done, 0, SecondsSince(start));
    throw;
  }
  progress.Done(outcome.status, outcome.steps_completed, outcome.failures, SecondsSince(start),
                plan.out_dir);
  // What distributed levels predicted and did (summary.json's "distribution" holds it too).
  if (!outcome.note.empty() && style != output::ProgressStyle::kJsonl) {
    std::fprintf(stderr, "gesim run: %s\n", outcome.note.c_str());
  }

  const exec::ExecutionResult& result = outcome.result;
  if (outcome.cancelled) {
    std::fprintf(stderr, "%s: interrupted after %d steps; %s records it%s\n", file.c_str(),
                 result.steps, outcome.summary_path.c_str(),
                 model.synthetic() ? "" : ", no trajectory was written");
    return kExitFailure;
  }
  if (!outcome.ok()) {
    if (model.synthetic()) {
      std::fprintf(stderr, "%s: error: %s; %s records it\n", file.c_str(), outcome.failure.c_str(),
                   outcome.summary_path.c_str());
    } else {
      std::fprintf(stderr,
                   "%s: error: %s\n"
                   "the run stopped (onFailure: stop); %s records the failure, no trajectory "
                   "was written. Try a smaller tIncr, more maxIterations, a looser "
                   "residualTolerance, or --on-failure continue\n",
                   file.c_str(), outcome.failure.c_str(), outcome.summary_path.c_str());
    }
    return kExitFailure;
  }
  if (style == output::ProgressStyle::kJsonl) return kExitOk;
  // The auto backend's choice, only when some group asked for it.
  std::string chosen = exec::AutoChoiceText(result.backends, result.chosen_backends);
  if (!chosen.empty()) chosen = ", " + chosen;
  if (model.synthetic()) {
    std::fprintf(stderr, "gesim run: %s: %d steps in %.3g s (%.3g us/step, %s%s); wrote %s%s\n",
                 model.name().c_str(), result.steps, result.wall_seconds,
                 result.wall_seconds / std::max(1, result.steps) * 1e6,
                 result.configuration.Key().c_str(), chosen.c_str(), outcome.summary_path.c_str(),
                 Where(plan).c_str());
    return kExitOk;
  }
  if (outcome.failures > 0) {
    std::fprintf(stderr, "%s: warning: %ld failed step%s (first: %s); see %s\n", file.c_str(),
                 outcome.failures, outcome.failures == 1 ? "" : "s", outcome.first_failure.c_str(),
                 outcome.summary_path.c_str());
  }
  std::fprintf(stderr,
               "gesim run: %s: %d steps in %.3g s (%.3g us/step, E=%d I=%d%s); wrote %s, "
               "%s%s\n",
               model.name().c_str(), outcome.steps_completed, result.wall_seconds,
               result.wall_seconds / std::max(1, outcome.steps_completed) * 1e6,
               result.explicit_threads_used, result.implicit_threads_used, chosen.c_str(),
               outcome.trajectory_path.c_str(), outcome.summary_path.c_str(), Where(plan).c_str());
  return kExitOk;
}

}  // namespace gesim::cli
