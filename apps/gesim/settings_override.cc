#include "settings_override.h"

#include "args.h"
#include "gesim/core/argument_error.h"
#include "usage_error.h"

namespace gesim::cli {

std::pair<std::string, std::string> SplitAssignment(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--set needs KEY=VALUE, not '" + text + "' (e.g. --set tEnd=2)");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Overrides ParseOverrides(const std::vector<std::string>& assignments) {
  Overrides out;
  for (const auto& a : assignments) {
    const auto [key, text] = SplitAssignment(a);
    const std::string option = "--set " + key;
    run::SettingValue value = text;  // a word, unless the key takes a number
    if (key == "maxIterations" || key == "trajectoryEvery") {
      value = static_cast<double>(ParseInt(option, text, 1));
    } else if (run::IsNumericSetting(key) || !run::IsSettingKey(key)) {
      value = ParseDouble(option, text);
    }
    try {
      run::AddOverride(out, key, value);
    } catch (const ArgumentError& e) {
      throw UsageError("--set " + std::string(e.what()));
    }
  }
  return out;
}

}  // namespace gesim::cli
