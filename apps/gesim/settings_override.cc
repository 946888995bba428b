#include "settings_override.h"

#include "args.h"
#include "gesim/core/error.h"
#include "gesim/run/settings_override.h"
#include "usage_error.h"

namespace gesim::cli {

// The keys and numeric settings are the library's (gesim/run/settings_override.h), which a
// design study varies by the same names; the parsing and its messages are the CLI's.
const std::vector<std::string>& SettingKeys() { return run::SettingKeys(); }

bool IsSettingKey(const std::string& key) { return run::IsSettingKey(key); }

std::pair<std::string, std::string> SplitAssignment(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--set needs KEY=VALUE, not '" + text + "' (e.g. --set tEnd=2)");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

void ApplySetting(model::Settings& settings, const std::string& key, const std::string& value) {
  const std::string option = "--set " + key;
  if (key == "maxIterations") {
    settings.max_iterations = ParseInt(option, value, 1);
  } else if (run::IsNumericSetting(key)) {
    run::SetNumericSetting(settings, key, ParseDouble(option, value));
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
