// `--set KEY=VALUE` on the command line: a run setting (tEnd, tIncr, tolerances, maxIterations,
// onFailure, trajectory) or, for any other key, a parameter of the model file. What the keys
// mean and how they apply is the library's (gesim/run/settings_override.h); the CLI adds the
// KEY=VALUE syntax, its number parsing and "--set" in the messages.
#ifndef GESIM_APPS_GESIM_SETTINGS_OVERRIDE_H_
#define GESIM_APPS_GESIM_SETTINGS_OVERRIDE_H_

#include <string>
#include <utility>
#include <vector>

#include "gesim/run/settings_override.h"

namespace gesim::cli {

using run::Overrides;

// "KEY=VALUE" -> {KEY, VALUE}; throws UsageError when there is no '=' or no key.
std::pair<std::string, std::string> SplitAssignment(const std::string& text);

// Sorts --set assignments into settings and parameters (whose values must be numbers); every
// value is checked here, before anything is read. Throws UsageError.
Overrides ParseOverrides(const std::vector<std::string>& assignments);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_SETTINGS_OVERRIDE_H_
