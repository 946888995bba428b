// `--set KEY=VALUE` on the command line: a run setting (tEnd, tIncr, tolerances, maxIterations,
// onFailure, trajectory) or, for any other key, a parameter of the model file.
#ifndef GESIM_APPS_GESIM_SETTINGS_OVERRIDE_H_
#define GESIM_APPS_GESIM_SETTINGS_OVERRIDE_H_

#include <string>
#include <utility>
#include <vector>

#include "gesim/model/model.h"
#include "gesim/model/model_reader.h"

namespace gesim::cli {

// The setting keys, spelled as in the model file's `settings` map.
const std::vector<std::string>& SettingKeys();
bool IsSettingKey(const std::string& key);

// "KEY=VALUE" -> {KEY, VALUE}; throws UsageError when there is no '=' or no key.
std::pair<std::string, std::string> SplitAssignment(const std::string& text);

// Applies one setting; throws UsageError naming the key when the value does not fit.
void ApplySetting(model::Settings& settings, const std::string& key, const std::string& value);

struct Overrides {
  std::vector<std::pair<std::string, std::string>> settings;  // in command-line order
  model::ParameterOverrides parameters;
};

// Sorts --set assignments into settings and parameters (whose values must be numbers).
// Throws UsageError.
Overrides ParseOverrides(const std::vector<std::string>& assignments);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_SETTINGS_OVERRIDE_H_
