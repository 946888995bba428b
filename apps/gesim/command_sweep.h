// gesim sweep FILE --vary NAME=FROM:TO:COUNT ... --out DIR: a design study of a mechanism model
// through the library's design study (gesim/run/design_study.h); here only the options, the
// progress on stderr and the closing message (docs/cli.md, docs/design-studies.md).
#ifndef GESIM_APPS_GESIM_COMMAND_SWEEP_H_
#define GESIM_APPS_GESIM_COMMAND_SWEEP_H_

#include "commands.h"

namespace gesim::cli {

int CommandSweep(const Arguments& args);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_COMMAND_SWEEP_H_
