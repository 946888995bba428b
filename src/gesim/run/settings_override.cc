#include "gesim/run/settings_override.h"

#include <algorithm>
#include <cmath>

#include "gesim/core/argument_error.h"

namespace gesim::run {

namespace {

// Keeps where the setting was written, so that a diagnostic about it still names the line.
void Set(model::Scalar& scalar, double value) {
  scalar.value = value;
  scalar.text.clear();
}

}  // namespace

const std::vector<std::string>& SettingKeys() {
  static const std::vector<std::string> keys = {
      "tEnd",          "tIncr",     "absoluteTolerance", "relativeTolerance", "residualTolerance",
      "maxIterations", "onFailure", "trajectory"};
  return keys;
}

bool IsSettingKey(const std::string& key) {
  const auto& keys = SettingKeys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

bool IsNumericSetting(const std::string& key) {
  return IsSettingKey(key) && key != "onFailure" && key != "trajectory";
}

void SetNumericSetting(model::Settings& settings, const std::string& key, double value) {
  if (key == "tEnd") {
    Set(settings.t_end, value);
  } else if (key == "tIncr") {
    Set(settings.t_incr, value);
  } else if (key == "absoluteTolerance") {
    Set(settings.absolute_tolerance, value);
  } else if (key == "relativeTolerance") {
    Set(settings.relative_tolerance, value);
  } else if (key == "residualTolerance") {
    Set(settings.residual_tolerance, value);
  } else if (key == "maxIterations") {
    if (!(value >= 1.0) || value != std::floor(value) || value > 1e9) {
      throw ArgumentError("setting maxIterations: must be a whole number of at least 1, not " +
                          std::to_string(value));
    }
    settings.max_iterations = static_cast<int>(value);
  } else if (IsSettingKey(key)) {
    throw ArgumentError("setting " + key + ": takes a word, not a number");
  } else {
    throw ArgumentError("'" + key + "' is not a setting");
  }
}

}  // namespace gesim::run
