// The four execution modes of `gesim run` (docs/cli.md, docs/tuning.md): what command_run.cc
// dispatches to once the model is read, checked and compiled and the options are resolved
// (the command line over the model's config section).
#ifndef GESIM_APPS_GESIM_RUN_MODES_H_
#define GESIM_APPS_GESIM_RUN_MODES_H_

#include <string>

#include "gesim/exec/configuration.h"
#include "gesim/output/progress.h"
#include "gesim/tuning/configuration_space.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::cli {

struct RunRequest {
  std::string file;
  std::string out_dir;  // simple mode's results folder
  output::ProgressStyle style = output::ProgressStyle::kBar;
  exec::Configuration configuration;  // simple mode
  bool allow_oversubscription = false;
  bool allow_foreign = false;
  int repetitions = 3;
  int training_passes = 1;
  std::string database;  // "" in simple mode without --db or config.database: nothing stored
  double check_seconds = 0.0;
  double compile_seconds = 0.0;
};

// One run of request.configuration through tuning::RunSimple (gesim/tuning/simple_run.h). A
// mechanism writes DIR/trajectory.csv and DIR/summary.json, a synthetic scenario DIR/summary.json.
// Exit code 0, or 1 for a failure that stopped the run (or an interrupt: nothing is stored).
int RunSimple(const tuning::RunnableModel& model, const RunRequest& request);

// The sweeps; they need the database. Results go to stdout as markdown tables.
int RunNormal(const tuning::RunnableModel& model, const tuning::ConfigurationSpace& space,
              const RunRequest& request);
int RunTraining(const tuning::RunnableModel& model, const tuning::ConfigurationSpace& space,
                const RunRequest& request);
int RunAutotuning(const tuning::RunnableModel& model, const tuning::ConfigurationSpace& space,
                  const RunRequest& request);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_RUN_MODES_H_
