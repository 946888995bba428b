// A finding of the coherence check: where it is, what is wrong, how to fix it.
#ifndef GESIM_CORE_DIAGNOSTIC_H_
#define GESIM_CORE_DIAGNOSTIC_H_

#include <string>
#include <vector>

namespace gesim {

struct Diagnostic {
  enum class Severity { kError, kWarning };
  Severity severity = Severity::kError;
  int line = 0;         // 1-based line in the model file; 0 when unknown
  int column = 0;       // 1-based column; 0 when unknown
  std::string element;  // name of the element at fault ("" for the whole model)
  std::string message;  // what is wrong
  std::string hint;     // how to fix it

  // "FILE:LINE: error: MESSAGE; HINT" (the compiler convention editors understand).
  std::string Format(const std::string& file) const;
};

using Diagnostics = std::vector<Diagnostic>;

// True when any diagnostic is an error.
bool HasErrors(const Diagnostics& diagnostics);

}  // namespace gesim

#endif  // GESIM_CORE_DIAGNOSTIC_H_
