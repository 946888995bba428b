// Reads a model file (YAML, format v1) into a Model. Structural problems found while reading
// (malformed YAML, wrong types, unknown keys, bad expressions) become diagnostics with the line.
#ifndef GESIM_MODEL_MODEL_READER_H_
#define GESIM_MODEL_MODEL_READER_H_

#include <map>
#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"

namespace gesim::model {

struct ReadResult {
  Model model;
  Diagnostics diagnostics;  // empty when the file read cleanly
  bool ok() const { return !HasErrors(diagnostics); }
};

// Values that replace parameters of the file before any expression is evaluated
// (`gesim run --set L1=0.3`). An override of a parameter the file lacks is a diagnostic.
using ParameterOverrides = std::map<std::string, double>;

// Parses YAML text. `file` only names the source in diagnostics.
ReadResult ReadModelText(const std::string& text, const std::string& file = "<text>",
                         const ParameterOverrides& overrides = {});

// Reads a file; a file that cannot be opened gives one diagnostic (line 0).
ReadResult ReadModelFile(const std::string& path, const ParameterOverrides& overrides = {});

// Reads a file and throws ModelError (first problem, with file and line) when it does not read
// cleanly; InputError when it cannot be opened.
Model LoadModel(const std::string& path, const ParameterOverrides& overrides = {});

}  // namespace gesim::model

#endif  // GESIM_MODEL_MODEL_READER_H_
