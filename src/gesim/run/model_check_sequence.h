// The full check of a model before it runs, as `gesim check`, `gesim run` and gesim-studio all do
// it: read the text, apply the caller's parameter values and settings, then the coherence check
// (structure, and numerics when the structure is clean and the model is a mechanism: a synthetic
// scenario's numbers are checked when it is compiled). Whatever the numeric check throws becomes
// a diagnostic, so a caller always gets findings, never an exception from the check itself.
#ifndef GESIM_RUN_MODEL_CHECK_SEQUENCE_H_
#define GESIM_RUN_MODEL_CHECK_SEQUENCE_H_

#include <functional>
#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"
#include "gesim/model/model_reader.h"

namespace gesim::run {

struct CheckedModel {
  model::Model model;
  Diagnostics diagnostics;  // reader, structure and numerics, in that order
  bool coherent() const { return !HasErrors(diagnostics); }
};

struct CheckOptions {
  // Values replacing the file's parameters (the model is read twice when there are any).
  model::ParameterOverrides parameters;
  // With `parameters`: called with the model as read before they apply, so that the caller can
  // refuse a name the file lacks in its own words (it throws).
  std::function<void(const model::Model&)> check_parameters;
  // Applied to the read model before the coherence check (settings the caller overrides).
  std::function<void(model::Model&)> adjust;
  bool numeric_check = true;
};

// Checks `text`; `file` names it in the diagnostics. Stops after the reader when it has errors.
CheckedModel CheckModelText(const std::string& text, const std::string& file,
                            const CheckOptions& options = {});

// Reads the file once (model::ReadModelFileText: throws InputError naming `path` when it is
// missing, unreadable, a folder or not a regular file), then CheckModelText.
CheckedModel CheckModelFile(const std::string& path, const CheckOptions& options = {});

}  // namespace gesim::run

#endif  // GESIM_RUN_MODEL_CHECK_SEQUENCE_H_
