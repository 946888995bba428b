#include "gesim/model/structure_report.h"

#include <algorithm>
#include <cctype>
#include <utility>

namespace gesim::model {

Diagnostic MakeDiagnostic(const Location& where, const std::string& element,
                          const std::string& message, const std::string& hint,
                          Diagnostic::Severity severity) {
  Diagnostic d;
  d.severity = severity;
  d.line = where.line;
  d.column = where.column;
  d.element = element;
  d.message = message;
  d.hint = hint;
  return d;
}

void StructureReport::Add(const Location& where, const std::string& element,
                          const std::string& message, const std::string& hint,
                          Diagnostic::Severity severity) {
  out_.push_back(MakeDiagnostic(where, element, message, hint, severity));
}

bool StructureReport::InRange(int value, int low, int high, const KeyLocations& keys,
                              const Location& section, const std::string& element,
                              const std::string& key, const std::string& hint) {
  if (value >= low && (high < 0 || value <= high)) return true;
  const std::string range = high < 0
                                ? "at least " + std::to_string(low)
                                : "from " + std::to_string(low) + " to " + std::to_string(high);
  Add(At(keys, key, section), element, key + " must be " + range + ", not " + std::to_string(value),
      hint);
  return false;
}

Location StructureReport::At(const KeyLocations& keys, const std::string& key,
                             const Location& fallback) {
  auto it = keys.find(key);
  return it != keys.end() && it->second.line > 0 ? it->second : fallback;
}

bool StructureReport::Blank(const std::string& s) {
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });
}

Diagnostics StructureReport::Finish() {
  std::stable_sort(out_.begin(), out_.end(),
                   [](const Diagnostic& a, const Diagnostic& b) { return a.line < b.line; });
  return std::move(out_);
}

}  // namespace gesim::model
