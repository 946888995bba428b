// The coherence check as the studio runs it: the library's full check, as `gesim check` runs it
// (gesim/run/model_check_sequence.h), on the text the
// diagnostics' lines refer to: the file itself while the document is unmodified, else the text
// Save would write (so a line always points into a file the user can open).
#ifndef GESIM_APPS_STUDIO_MODEL_CHECKER_H_
#define GESIM_APPS_STUDIO_MODEL_CHECKER_H_

#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"

namespace gesim::studio {

struct CheckResult {
  Diagnostics diagnostics;  // reader, structure, numerics, in that order
  std::string checked;      // what the lines refer to: the file, or "the model as saved"
  bool coherent() const { return !HasErrors(diagnostics); }
};

// `text` is the YAML the lines refer to; `file` names it in the result.
CheckResult CheckModelText(const std::string& text, const std::string& file);

// Writes `model` and checks the written text.
CheckResult CheckModel(const model::Model& model);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MODEL_CHECKER_H_
