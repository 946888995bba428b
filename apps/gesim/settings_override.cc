#include "settings_override.h"

#include <algorithm>

#include "args.h"
#include "gesim/core/error.h"
#include "usage_error.h"

namespace gesim::cli {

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

std::pair<std::string, std::string> SplitAssignment(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--set needs KEY=VALUE, not '" + text + "' (e.g. --set tEnd=2)");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

void ApplySetting(model::Settings& settings, const std::string& key, const std::string& value) {
  const std::string option = "--set " + key;
  if (key == "tEnd") {
    Set(settings.t_end, ParseDouble(option, value));
  } else if (key == "tIncr") {
    Set(settings.t_incr, ParseDouble(option, value));
  } else if (key == "absoluteTolerance") {
    Set(settings.absolute_tolerance, ParseDouble(option, value));
  } else if (key == "relativeTolerance") {
    Set(settings.relative_tolerance, ParseDouble(option, value));
  } else if (key == "residualTolerance") {
    Set(settings.residual_tolerance, ParseDouble(option, value));
  } else if (key == "maxIterations") {
    settings.max_iterations = ParseInt(option, value, 1);
  } else if (key == "onFailure") {
    if (value != "stop" && value != "continue") {
      throw UsageError(option + " must be stop or continue, not '" + value + "'");
    }
    settings.stop_on_failure = value == "stop";
  } else if (key == "trajectory") {
    if (value != "coordinates" && value != "outputs") {
      throw UsageError(option + " must be coordinates or outputs, not '" + value + "'");
    }
    settings.write_coordinates = value == "coordinates";
  } else {
    throw UsageError("--set: '" + key + "' is not a setting");
  }
}

Overrides ParseOverrides(const std::vector<std::string>& assignments) {
  Overrides out;
  for (const auto& a : assignments) {
    auto [key, value] = SplitAssignment(a);
    if (IsSettingKey(key)) {
      model::Settings probe;
      ApplySetting(probe, key, value);  // reject a bad value before anything is read
      out.settings.emplace_back(key, value);
    } else {
      out.parameters[key] = ParseDouble("--set " + key, value);
    }
  }
  return out;
}

}  // namespace gesim::cli
