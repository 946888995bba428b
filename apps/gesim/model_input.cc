#include "model_input.h"

#include <cstdio>

#include "gesim/core/error.h"
#include "usage_error.h"

namespace gesim::cli {

run::CheckedModel ReadAndCheck(const std::string& path, const Overrides& overrides,
                               bool numeric_check) {
  run::CheckOptions options;
  options.numeric_check = numeric_check;
  options.parameters = overrides.parameters;
  options.check_parameters = [&](const model::Model& read) {
    for (const auto& [key, value] : overrides.parameters) {
      bool found = false;
      for (const auto& p : read.parameters) found = found || p.name == key;
      if (found) continue;
      std::string known;
      for (const auto& p : read.parameters) known += (known.empty() ? "" : ", ") + p.name;
      std::string settings;
      for (const auto& k : SettingKeys()) settings += (settings.empty() ? "" : ", ") + k;
      throw UsageError("--set " + key + ": '" + key + "' is neither a setting (" + settings +
                       ") nor a parameter of " + path +
                       (known.empty() ? " (it has none)" : " (" + known + ")"));
    }
  };
  options.adjust = [&](model::Model& m) {
    for (const auto& [key, value] : overrides.settings) ApplySetting(m.settings, key, value);
  };
  return run::CheckModelFile(path, options);
}

void PrintDiagnostics(const Diagnostics& diagnostics, const std::string& file) {
  for (const auto& d : diagnostics) std::fprintf(stderr, "%s\n", d.Format(file).c_str());
}

}  // namespace gesim::cli
