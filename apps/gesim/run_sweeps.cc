// gesim run --mode normal|training|autotuning: the sweeps over the script space and the
// autotuner, with the results database. Progress on stderr (a line per run or job, or JSON
// lines with --progress=jsonl), results on stdout as markdown tables.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "exit_codes.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/run/run.h"
#include "gesim/tuning/autotuner.h"
#include "gesim/tuning/normal_mode.h"
#include "gesim/tuning/report.h"
#include "gesim/tuning/table.h"
#include "gesim/tuning/training_mode.h"
#include "interrupt.h"
#ifdef GESIM_HAVE_MPI
#include "gesim/distributed/distributed_sweep.h"
#include "gesim/distributed/mpi_session.h"
#endif
#include "run_modes.h"
#include "usage_error.h"

namespace gesim::cli {

namespace {

void Event(output::ProgressStyle style, const nlohmann::ordered_json& event,
           const std::string& text) {
  if (style == output::ProgressStyle::kJsonl) {
    std::fprintf(
        stderr, "%s\n",
        event.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  } else if (style != output::ProgressStyle::kNone) {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
}

// The sweep, over the ranks under mpirun (gesim/distributed/distributed_sweep.h), else here.
run::RunOutcome Execute(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
                        const run::RunObserver& observer) {
#ifdef GESIM_HAVE_MPI
  if (distributed::MpiSession* mpi = distributed::MpiSession::Current()) {
    return distributed::ExecuteRunOverRanks(*mpi, model, prepared, observer);
  }
#endif
  return run::ExecuteRun(model, prepared, observer);
}

// Under mpirun, a rank other than 0 runs its part of the sweep silently: rank 0 reports.
bool Reports() {
#ifdef GESIM_HAVE_MPI
  const distributed::MpiSession* mpi = distributed::MpiSession::Current();
  return mpi == nullptr || mpi->rank() == 0;
#else
  return true;
#endif
}

int Interrupted(const run::RunPlan& plan, const std::string& what) {
  std::fprintf(stderr, "%s: interrupted; %s is in %s: run the same command again to resume\n",
               plan.file.c_str(), what.c_str(), plan.database.c_str());
  return kExitFailure;
}

}  // namespace

int RunNormal(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
              output::ProgressStyle style) {
  const run::RunPlan& plan = prepared.plan;
  run::RunObserver observer;
  observer.cancel = &InterruptFlag();
  if (!Reports()) {
    Execute(model, prepared, observer);
    return kExitOk;
  }
  observer.on_run = [&](const tuning::SweepProgress& p) {
    char seconds[64] = "";
    if (p.run != nullptr) {
      std::snprintf(seconds, sizeof seconds, "%.4g s", p.run->wall_seconds);
    }
    const std::string status = p.skipped   ? "stored already, skipped"
                               : p.run->ok ? std::string(seconds)
                                           : "failed: " + p.run->failure;
    nlohmann::ordered_json event = {{"event", "run"},
                                    {"mode", "normal"},
                                    {"done", p.done},
                                    {"planned", p.planned},
                                    {"configuration", p.configuration->Key()},
                                    {"repetition", p.repetition},
                                    {"skipped", p.skipped}};
    if (p.run != nullptr) {
      event["ok"] = p.run->ok;
      event["seconds"] = p.run->wall_seconds;
    }
    Event(style, event,
          "normal [" + std::to_string(p.done) + "/" + std::to_string(p.planned) + "] " +
              p.configuration->Label() + ", repetition " + std::to_string(p.repetition + 1) + ": " +
              status);
  };
  // The points the space left out are known before the sweep: their notes come first, so that
  // `done` is the last event (docs/cli.md).
  for (const auto& note : prepared.space.notes) {
    Event(style, {{"event", "note"}, {"note", note}}, "note: " + note);
  }
  const tuning::SweepOutcome outcome = Execute(model, prepared, observer).normal;
  Event(style,
        {{"event", "done"},
         {"mode", "normal"},
         {"status", outcome.cancelled ? "cancelled" : "ok"},
         {"sweep", outcome.sweep},
         {"planned", outcome.planned},
         {"ran", outcome.ran},
         {"skipped", outcome.skipped},
         {"failed", outcome.failed},
         {"wall_s", outcome.seconds}},
        "normal: " + std::to_string(outcome.ran) + " runs now, " + std::to_string(outcome.skipped) +
            " stored already, " + std::to_string(outcome.failed) + " failed, of " +
            std::to_string(outcome.planned) + " (sweep " + outcome.sweep + ", " + plan.database +
            ")");
  if (outcome.cancelled) return Interrupted(plan, "every finished run");

  tuning::Table table = tuning::LowestTimeTable(outcome.runs);
  table.title = "normal mode: " + model.name() + " (" + std::to_string(outcome.planned) +
                " runs, sweep " + outcome.sweep + ")";
  std::string text = tuning::FormatTables({table}, tuning::TableFormat::kMarkdown);
  if (outcome.best) {
    char line[256];
    std::snprintf(line, sizeof line, "\nbest: %s, %.4g s (%d steps)\n",
                  tuning::ConfigurationLabel(*outcome.best).c_str(), outcome.best->wall_seconds,
                  outcome.best->steps);
    text += line;
  } else {
    text += "\nbest: none (every run failed)\n";
  }
  std::fputs(text.c_str(), stdout);
  return outcome.best ? kExitOk : kExitFailure;
}

int RunTraining(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
                output::ProgressStyle style) {
  const run::RunPlan& plan = prepared.plan;
  run::RunObserver observer;
  observer.cancel = &InterruptFlag();
  if (!Reports()) {
    Execute(model, prepared, observer);
    return kExitOk;
  }
  observer.on_job = [&](int done, int planned, const tuning::TrainingJob& job, bool skipped) {
    Event(style,
          {{"event", "job"},
           {"mode", "training"},
           {"done", done},
           {"planned", planned},
           {"job", job.key},
           {"skipped", skipped}},
          "training [" + std::to_string(done) + "/" + std::to_string(planned) + "] " + job.key +
              (skipped ? ": stored already, skipped" : ""));
  };
  const tuning::TrainingOutcome outcome = Execute(model, prepared, observer).training;
  for (const auto& note : outcome.notes) {
    Event(style, {{"event", "note"}, {"note", note}}, "note: " + note);
  }
  Event(style,
        {{"event", "done"},
         {"mode", "training"},
         {"status", outcome.cancelled ? "cancelled" : "ok"},
         {"planned", outcome.planned},
         {"ran", outcome.ran},
         {"skipped", outcome.skipped},
         {"too_slow", outcome.too_slow},
         {"samples", outcome.samples},
         {"wall_s", outcome.seconds}},
        "training: done");
  if (outcome.cancelled) return Interrupted(plan, "every finished job");
  std::printf(
      "training: %s: %d jobs planned, %d timed now (%d samples), %d stored already, %d left out "
      "as too slow; %.3g s; samples in %s\n",
      model.name().c_str(), outcome.planned, outcome.ran, outcome.samples, outcome.skipped,
      outcome.too_slow, outcome.seconds, plan.database.c_str());
  return kExitOk;
}

int RunAutotuning(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
                  output::ProgressStyle /*style*/) {  // its only progress is the final table
  const run::RunPlan& plan = prepared.plan;
  // Opening would create an empty database only to find no samples in it.
  if (!std::filesystem::exists(plan.database)) {
    throw UsageError(plan.database +
                     ": no such database, so no training samples; train first: "
                     "gesim run " +
                     plan.file + " --mode training --db " + plan.database);
  }
  run::RunObserver observer;
  observer.cancel = &InterruptFlag();
  tuning::AutotuneOutcome outcome;
  try {
    outcome = run::ExecuteRun(model, prepared, observer).autotuning;
  } catch (const ArgumentError& e) {
    // The library names what is missing; the command line says which command provides it.
    const std::string what = e.what();
    if (e.reason() == "foreign-samples") {
      throw UsageError(what +
                       ". Train here with --mode training, or pass --allow-foreign to use them "
                       "anyway");
    }
    if (e.reason() == "no-training-samples") {
      throw UsageError(what + " ('gesim run MODEL --mode training --db " + plan.database + "')");
    }
    if (e.reason() == "unpredictable") {
      throw UsageError(what + " ('gesim run " + plan.file + " --mode training')");
    }
    throw;
  }
  if (outcome.used_foreign) {
    std::fprintf(stderr,
                 "%s: warning: predicting from other machines' training samples "
                 "(--allow-foreign)\n",
                 plan.file.c_str());
  }
  if (outcome.result.cancelled) return Interrupted(plan, "nothing");

  tuning::Table predictions;
  predictions.name = "predictions";
  predictions.title = "autotuning: " + model.name() + ", predicted time of every configuration (" +
                      std::to_string(outcome.samples) + " training samples)";
  predictions.columns = {"rank",        "configuration", "predicted_s",
                         "per_step_us", "overhead_us",   "note"};
  int rank = 0;
  for (const auto& p : outcome.predictions) {
    ++rank;
    predictions.rows.push_back({p.ok ? std::to_string(rank) : "", p.configuration.Label(),
                                p.ok ? tuning::FormatSeconds(p.seconds) : "",
                                p.ok ? tuning::FormatSeconds(p.step_seconds * 1e6) : "",
                                p.ok ? tuning::FormatSeconds(p.overhead_step_seconds * 1e6) : "",
                                p.ok ? "" : p.missing});
  }
  std::string text = tuning::FormatTables({predictions}, tuning::TableFormat::kMarkdown);
  const exec::ExecutionResult& r = outcome.result;
  char line[512];
  if (!r.ok) {
    std::fputs(text.c_str(), stdout);
    std::fprintf(stderr, "%s: error: the autotuned run (%s) failed: %s\n", plan.file.c_str(),
                 outcome.chosen.configuration.Label().c_str(), r.failure.c_str());
    return kExitFailure;
  }
  const double error = 100.0 * (outcome.chosen.seconds - r.wall_seconds) / r.wall_seconds;
  std::snprintf(line, sizeof line,
                "\nautotuned: %s: predicted %.4g s, measured %.4g s (%+.1f %%), %d steps; "
                "stored in %s\n",
                outcome.chosen.configuration.Label().c_str(), outcome.chosen.seconds,
                r.wall_seconds, error, r.steps, plan.database.c_str());
  text += line;
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace gesim::cli
