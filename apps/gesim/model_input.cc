#include "model_input.h"

#include <cstdio>

#include "gesim/core/error.h"
#include "gesim/kinematics/model_check_numeric.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"

namespace gesim::cli {

CheckedModel ReadAndCheck(const std::string& path, const Overrides& overrides, bool numeric_check) {
  // Read once: a second open could find another file, or block (issue 16).
  const std::string text = model::ReadModelFileText(path);
  CheckedModel out;
  model::ReadResult read = model::ReadModelText(text, path);
  if (!read.ok()) {
    out.model = std::move(read.model);
    out.diagnostics = std::move(read.diagnostics);
    return out;
  }
  if (!overrides.parameters.empty()) {
    for (const auto& [key, value] : overrides.parameters) {
      bool found = false;
      for (const auto& p : read.model.parameters) found = found || p.name == key;
      if (found) continue;
      std::string known;
      for (const auto& p : read.model.parameters) known += (known.empty() ? "" : ", ") + p.name;
      std::string settings;
      for (const auto& k : SettingKeys()) settings += (settings.empty() ? "" : ", ") + k;
      throw UsageError("--set " + key + ": '" + key + "' is neither a setting (" + settings +
                       ") nor a parameter of " + path +
                       (known.empty() ? " (it has none)" : " (" + known + ")"));
    }
    read = model::ReadModelText(text, path, overrides.parameters);
    if (!read.ok()) {
      out.model = std::move(read.model);
      out.diagnostics = std::move(read.diagnostics);
      return out;
    }
  }
  out.model = std::move(read.model);
  out.diagnostics = std::move(read.diagnostics);  // warnings only
  for (const auto& [key, value] : overrides.settings) {
    ApplySetting(out.model.settings, key, value);
  }
  Diagnostics structure = model::CheckStructure(out.model);
  const bool clean = !HasErrors(structure);
  out.diagnostics.insert(out.diagnostics.end(), structure.begin(), structure.end());
  // A synthetic scenario has no coordinates: its numbers are checked when it is compiled.
  if (clean && numeric_check && !out.model.is_synthetic()) {
    Diagnostics numerics = kinematics::CheckNumerics(out.model);
    out.diagnostics.insert(out.diagnostics.end(), numerics.begin(), numerics.end());
  }
  return out;
}

void PrintDiagnostics(const Diagnostics& diagnostics, const std::string& file) {
  for (const auto& d : diagnostics) std::fprintf(stderr, "%s\n", d.Format(file).c_str());
}

}  // namespace gesim::cli
