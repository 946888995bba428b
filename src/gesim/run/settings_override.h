// The run settings a caller may replace over the model file's `settings` map, by the names the
// file uses (tEnd, tIncr, the tolerances, maxIterations, onFailure, trajectory): `gesim run
// --set` and a design study's varied quantities (design_study.h) both name them so.
#ifndef GESIM_RUN_SETTINGS_OVERRIDE_H_
#define GESIM_RUN_SETTINGS_OVERRIDE_H_

#include <string>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::run {

// The setting keys, spelled as in the model file's `settings` map.
const std::vector<std::string>& SettingKeys();
bool IsSettingKey(const std::string& key);

// The settings that take a number (every key but onFailure and trajectory).
bool IsNumericSetting(const std::string& key);

// Sets a numeric setting. Throws ArgumentError naming the key when it is not a numeric setting
// or when maxIterations is not a whole number of at least 1.
void SetNumericSetting(model::Settings& settings, const std::string& key, double value);

}  // namespace gesim::run

#endif  // GESIM_RUN_SETTINGS_OVERRIDE_H_
