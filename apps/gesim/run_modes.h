// The four execution modes of `gesim run` (docs/cli.md, docs/tuning.md) as the command line shows
// them: command_run.cc plans and prepares the run through the library (gesim/run/run.h); these
// execute it (run::ExecuteRun) with the progress on stderr in `style`, print the outcome and
// return the exit code.
#ifndef GESIM_APPS_GESIM_RUN_MODES_H_
#define GESIM_APPS_GESIM_RUN_MODES_H_

#include "gesim/output/progress.h"
#include "gesim/run/run.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::cli {

// One run of the prepared configuration. A mechanism writes DIR/trajectory.csv and
// DIR/summary.json, a synthetic scenario DIR/summary.json. Exit code 0, or 1 for a failure that
// stopped the run (or an interrupt: nothing is stored). `executor`, when set, runs a synthetic
// scenario's steps (distributed levels); its note is printed after the run.
int RunSimple(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
              output::ProgressStyle style, const run::SyntheticExecutor& executor = {});

// The sweeps; they need the database. Results go to stdout as markdown tables.
int RunNormal(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
              output::ProgressStyle style);
int RunTraining(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
                output::ProgressStyle style);
int RunAutotuning(const tuning::RunnableModel& model, const run::PreparedRun& prepared,
                  output::ProgressStyle style);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_RUN_MODES_H_
