#include "model_input.h"

#include <cstdio>

#include "gesim/core/argument_error.h"
#include "usage_error.h"

namespace gesim::cli {

run::CheckedModel ReadAndCheck(const std::string& path, const Overrides& overrides,
                               bool numeric_check) {
  run::CheckOptions options = run::OverrideCheckOptions(overrides, path);
  options.numeric_check = numeric_check;
  try {
    return run::CheckModelFile(path, options);
  } catch (const ArgumentError& e) {
    if (e.reason() != "unknown-override") throw;
    throw UsageError("--set: " + std::string(e.what()));
  }
}

void PrintDiagnostics(const Diagnostics& diagnostics, const std::string& file) {
  for (const auto& d : diagnostics) std::fprintf(stderr, "%s\n", d.Format(file).c_str());
}

}  // namespace gesim::cli
