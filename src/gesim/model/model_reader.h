// Reads a model file (YAML, format v1) into a Model. Structural problems found while reading
// (malformed YAML, wrong types, unknown keys, bad expressions) become diagnostics with the line.
#ifndef GESIM_MODEL_MODEL_READER_H_
#define GESIM_MODEL_MODEL_READER_H_

#include <cstddef>
#include <map>
#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"

namespace gesim::model {

// Limits of the format (docs/model-format.md, "Limits"), so that a file from an untrusted source
// costs bounded time and memory to read and check. Each refusal is a diagnostic.
inline constexpr std::size_t kMaxModelFileBytes = 64u << 20;   // 64 MiB
inline constexpr std::size_t kMaxElementsPerSection = 100000;  // points, constraints, ...
// YAML values (scalars, lists and maps; an alias counts as the values it stands for): what the
// YAML parser's memory and the reader's time grow with, about 0.5 KB and a few microseconds each.
inline constexpr std::size_t kMaxYamlValues = 1000000;

struct ReadResult {
  Model model;
  Diagnostics diagnostics;  // empty when the file read cleanly
  bool ok() const { return !HasErrors(diagnostics); }
};

// Values that replace parameters of the file before any expression is evaluated
// (`gesim run --set L1=0.3`). An override of a parameter the file lacks is a diagnostic.
using ParameterOverrides = std::map<std::string, double>;

// Parses YAML text. `file` only names the source in diagnostics. Text over kMaxModelFileBytes, or
// not UTF-8, is refused before it is parsed.
ReadResult ReadModelText(const std::string& text, const std::string& file = "<text>",
                         const ParameterOverrides& overrides = {});

// Reads `text` as one item of the element section `section` ("parameters", "points",
// "vectors", "constraints", "drivers", "groups", "connections" or "outputs"), e.g.
// "{name: B1, at: [0.5, 0, 1]}", with the rules and messages of that item in a file whose
// dimension, kind (mechanism or scenario) and parameters are `context`'s (its expressions may
// use them). The model returned holds that item alone, in its section; lines count from the
// text's first. Another `section` is a bug (Error).
ReadResult ReadElementText(const Model& context, const std::string& section,
                           const std::string& text);

// The bytes of a model file, read once and at most kMaxModelFileBytes + 1 of them (so that a file
// over the limit is refused without reading it all). Throws InputError naming the path when it
// is missing or unreadable, or is not a regular file (a folder, a FIFO, a device such as
// /dev/zero): such a file could block or never end. A symbolic link to a regular file is read.
std::string ReadModelFileText(const std::string& path);

// Reads a file; a file that cannot be opened gives one diagnostic (line 0).
ReadResult ReadModelFile(const std::string& path, const ParameterOverrides& overrides = {});

// Reads a file and throws ModelError (first problem, with file and line) when it does not read
// cleanly; InputError when it cannot be opened.
Model LoadModel(const std::string& path, const ParameterOverrides& overrides = {});

}  // namespace gesim::model

#endif  // GESIM_MODEL_MODEL_READER_H_
