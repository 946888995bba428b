// The run settings a caller may replace over the model file's `settings` map, by the names the
// file uses (tEnd, tIncr, the tolerances, maxIterations, onFailure, trajectory and the
// trajectory's trajectoryEvery, trajectoryLevels, trajectoryFormat), and the
// parameter values it may replace: `gesim run --set`, the Python module's `set={...}` and a
// design study's varied quantities (design_study.h) all name them so. Each front end turns its
// own syntax into a SettingValue and adds its own prefix to the messages ("--set KEY", "set").
#ifndef GESIM_RUN_SETTINGS_OVERRIDE_H_
#define GESIM_RUN_SETTINGS_OVERRIDE_H_

#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "gesim/model/model.h"
#include "gesim/model/model_reader.h"
#include "gesim/run/model_check_sequence.h"

namespace gesim::run {

// The setting keys, spelled as in the model file's `settings` map.
const std::vector<std::string>& SettingKeys();
bool IsSettingKey(const std::string& key);

// The settings that take a number (every key but onFailure, trajectory, trajectoryLevels and
// trajectoryFormat).
bool IsNumericSetting(const std::string& key);

// Sets a numeric setting. Throws ArgumentError naming the key when it is not a numeric setting
// or when maxIterations is not a whole number of at least 1.
void SetNumericSetting(model::Settings& settings, const std::string& key, double value);

// A value as a caller gives it: a number, or a word (onFailure, trajectory, trajectoryLevels
// "q,v", trajectoryFormat).
using SettingValue = std::variant<double, std::string>;

// Sets any setting. Throws ArgumentError (reason "setting-value") whose message starts with the
// key: "onFailure must be stop or continue, not 'retry'", "tEnd takes a number, not a word".
void ApplySetting(model::Settings& settings, const std::string& key, const SettingValue& value);

// What a caller replaces over a model file: settings in the caller's order, parameter values.
struct Overrides {
  std::vector<std::pair<std::string, SettingValue>> settings;
  model::ParameterOverrides parameters;
};

// KEY is a setting (its value checked now, before anything is read) or else a parameter, whose
// value must be a number. Throws ArgumentError (reason "setting-value" or "parameter-value";
// the message starts with the key).
void AddOverride(Overrides& overrides, const std::string& key, const SettingValue& value);

// The check options that apply `overrides` to the model read from `file`: the parameters
// replaced, the settings applied, and a parameter the file lacks refused with ArgumentError
// (reason "unknown-override": "'K' is neither a setting (...) nor a parameter of FILE (...)").
CheckOptions OverrideCheckOptions(const Overrides& overrides, const std::string& file);

}  // namespace gesim::run

#endif  // GESIM_RUN_SETTINGS_OVERRIDE_H_
