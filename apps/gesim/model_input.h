// Reading a model file for a command through the library's full check
// (gesim/run/model_check_sequence.h): the file must be readable (else InputError, exit 1);
// --set overrides apply (an unknown key is a UsageError, exit 2); then the coherence check
// (structure, and numerics when the structure is clean) gives the diagnostics.
#ifndef GESIM_APPS_GESIM_MODEL_INPUT_H_
#define GESIM_APPS_GESIM_MODEL_INPUT_H_

#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/run/model_check_sequence.h"
#include "settings_override.h"

namespace gesim::cli {

// The commands' name for the library's checked model (command_bench.cc, command_decompose.cc).
using run::CheckedModel;

// Reads the file once: throws InputError naming `path` when it is missing, unreadable, a folder
// or not a regular file.
CheckedModel ReadAndCheck(const std::string& path, const Overrides& overrides,
                          bool numeric_check = true);

// Every diagnostic as FILE:LINE: error: ...; hint, one per line, on stderr.
void PrintDiagnostics(const Diagnostics& diagnostics, const std::string& file);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_MODEL_INPUT_H_
