#include "gesim/core/diagnostic.h"

#include <algorithm>

namespace gesim {

std::string Diagnostic::Format(const std::string& file) const {
  std::string out = file.empty() ? std::string("<model>") : file;
  if (line > 0) out += ":" + std::to_string(line);
  if (line > 0 && column > 0) out += ":" + std::to_string(column);
  out += severity == Severity::kError ? ": error: " : ": warning: ";
  if (!element.empty()) out += "'" + element + "': ";
  out += message;
  if (!hint.empty()) out += "; " + hint;
  return out;
}

bool HasErrors(const Diagnostics& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Diagnostic::Severity::kError; });
}

}  // namespace gesim
