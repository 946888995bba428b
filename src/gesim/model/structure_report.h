// The diagnostics the structural check (model_check.h) gathers, and the helpers every part of it
// reports through: the mechanism's checks in model_check*.cc, the synthetic scenario's and the
// run sections' in model_check_run_sections.cc.
#ifndef GESIM_MODEL_STRUCTURE_REPORT_H_
#define GESIM_MODEL_STRUCTURE_REPORT_H_

#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"

namespace gesim::model {

// One finding at `where` (a zero line: a model built in code), as every part of the reader and
// the structural check reports it.
Diagnostic MakeDiagnostic(const Location& where, const std::string& element,
                          const std::string& message, const std::string& hint,
                          Diagnostic::Severity severity = Diagnostic::Severity::kError);

class StructureReport {
 public:
  // One finding at `where` (a zero line: a model built in code).
  void Add(const Location& where, const std::string& element, const std::string& message,
           const std::string& hint, Diagnostic::Severity severity = Diagnostic::Severity::kError);
  void Add(Diagnostic d) { out_.push_back(std::move(d)); }

  // `value` in [low, high] (high < 0: no upper bound); otherwise an error at `key`, or at
  // `section` when the key has no location.
  bool InRange(int value, int low, int high, const KeyLocations& keys, const Location& section,
               const std::string& element, const std::string& key, const std::string& hint);

  // Where `key` was written, else `fallback`.
  static Location At(const KeyLocations& keys, const std::string& key, const Location& fallback);

  // Empty or only white space.
  static bool Blank(const std::string& s);

  // The findings in file order; those without a line (models built in code) first.
  Diagnostics Finish();

 private:
  Diagnostics out_;
};

}  // namespace gesim::model

#endif  // GESIM_MODEL_STRUCTURE_REPORT_H_
