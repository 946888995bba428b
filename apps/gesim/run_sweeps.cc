// gesim run --mode normal|training|autotuning: the sweeps over the script space and the
// autotuner, with the results database. Progress on stderr (a line per run or job, or JSON
// lines with --progress=jsonl), results on stdout as markdown tables.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "exit_codes.h"
#include "gesim/core/error.h"
#include "gesim/store/database.h"
#include "gesim/tuning/autotuner.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/normal_mode.h"
#include "gesim/tuning/report.h"
#include "gesim/tuning/table.h"
#include "gesim/tuning/training_mode.h"
#include "interrupt.h"
#include "run_modes.h"

namespace gesim::cli {

namespace {

void Event(const RunRequest& request, const nlohmann::ordered_json& event,
           const std::string& text) {
  if (request.style == output::ProgressStyle::kJsonl) {
    std::fprintf(
        stderr, "%s\n",
        event.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  } else if (request.style != output::ProgressStyle::kNone) {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
}

int Interrupted(const RunRequest& request, const std::string& what) {
  std::fprintf(stderr, "%s: interrupted; %s is in %s: run the same command again to resume\n",
               request.file.c_str(), what.c_str(), request.database.c_str());
  return kExitFailure;
}

}  // namespace

int RunNormal(const tuning::RunnableModel& model, const tuning::ConfigurationSpace& space,
              const RunRequest& request) {
  store::Database db = store::Database::Open(request.database, tuning::ThisMachineFingerprint());
  tuning::SweepOptions options;
  options.repetitions = request.repetitions;
  options.allow_oversubscription = request.allow_oversubscription;
  options.cancel = &InterruptFlag();
  options.progress = [&](const tuning::SweepProgress& p) {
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
    Event(request, event,
          "normal [" + std::to_string(p.done) + "/" + std::to_string(p.planned) + "] " +
              p.configuration->Label() + ", repetition " + std::to_string(p.repetition + 1) + ": " +
              status);
  };
  // The points the space left out are known before the sweep: their notes come first, so that
  // `done` is the last event (docs/cli.md).
  for (const auto& note : space.notes) {
    Event(request, {{"event", "note"}, {"note", note}}, "note: " + note);
  }
  const tuning::SweepOutcome outcome = tuning::RunNormalSweep(model, space, db, options);
  Event(request,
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
            std::to_string(outcome.planned) + " (sweep " + outcome.sweep + ", " + request.database +
            ")");
  if (outcome.cancelled) return Interrupted(request, "every finished run");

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

int RunTraining(const tuning::RunnableModel& model, const tuning::ConfigurationSpace& space,
                const RunRequest& request) {
  store::Database db = store::Database::Open(request.database, tuning::ThisMachineFingerprint());
  tuning::TrainingOptions options;
  options.repetitions = request.repetitions;
  options.passes = request.training_passes;
  options.cancel = &InterruptFlag();
  options.progress = [&](int done, int planned, const tuning::TrainingJob& job, bool skipped) {
    Event(request,
          {{"event", "job"},
           {"mode", "training"},
           {"done", done},
           {"planned", planned},
           {"job", job.key},
           {"skipped", skipped}},
          "training [" + std::to_string(done) + "/" + std::to_string(planned) + "] " + job.key +
              (skipped ? ": stored already, skipped" : ""));
  };
  const tuning::TrainingOutcome outcome = tuning::RunTraining(model, space, db, options);
  for (const auto& note : outcome.notes) {
    Event(request, {{"event", "note"}, {"note", note}}, "note: " + note);
  }
  Event(request,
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
  if (outcome.cancelled) return Interrupted(request, "every finished job");
  std::printf(
      "training: %s: %d jobs planned, %d timed now (%d samples), %d stored already, %d left out "
      "as too slow; %.3g s; samples in %s\n",
      model.name().c_str(), outcome.planned, outcome.ran, outcome.samples, outcome.skipped,
      outcome.too_slow, outcome.seconds, request.database.c_str());
  return kExitOk;
}

int RunAutotuning(const tuning::RunnableModel& model, const tuning::ConfigurationSpace& space,
                  const RunRequest& request) {
  // Opening would create an empty database only to find no samples in it.
  if (!std::filesystem::exists(request.database)) {
    throw UsageError(request.database +
                     ": no such database, so no training samples; train first: "
                     "gesim run " +
                     request.file + " --mode training --db " + request.database);
  }
  store::Database db = store::Database::Open(request.database, tuning::ThisMachineFingerprint());
  tuning::AutotuneOptions options;
  options.allow_foreign = request.allow_foreign;
  options.allow_oversubscription = request.allow_oversubscription;
  options.cancel = &InterruptFlag();
  const tuning::AutotuneOutcome outcome =
      tuning::Autotune(model, space, db, tuning::ThisMachineFingerprint(), options);
  if (outcome.used_foreign) {
    std::fprintf(stderr,
                 "%s: warning: predicting from other machines' training samples "
                 "(--allow-foreign)\n",
                 request.file.c_str());
  }
  if (outcome.result.cancelled) return Interrupted(request, "nothing");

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
    std::fprintf(stderr, "%s: error: the autotuned run (%s) failed: %s\n", request.file.c_str(),
                 outcome.chosen.configuration.Label().c_str(), r.failure.c_str());
    return kExitFailure;
  }
  const double error = 100.0 * (outcome.chosen.seconds - r.wall_seconds) / r.wall_seconds;
  std::snprintf(line, sizeof line,
                "\nautotuned: %s: predicted %.4g s, measured %.4g s (%+.1f %%), %d steps; "
                "stored in %s\n",
                outcome.chosen.configuration.Label().c_str(), outcome.chosen.seconds,
                r.wall_seconds, error, r.steps, request.database.c_str());
  text += line;
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace gesim::cli
