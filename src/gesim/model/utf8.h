// UTF-8 validation of the text a model carries into results: names and descriptions end up in
// summary.json, the JSON progress events and the database, and JSON is UTF-8 only, so a byte
// that is not UTF-8 must be refused when the model is read, not found when a run is written.
#ifndef GESIM_MODEL_UTF8_H_
#define GESIM_MODEL_UTF8_H_

#include <cstddef>
#include <string_view>

namespace gesim::model {

// The offset of the first byte that does not belong to well-formed UTF-8 (RFC 3629: no overlong
// forms, no surrogates, nothing above U+10FFFF), or text.size() when the whole text is UTF-8.
std::size_t FirstInvalidUtf8(std::string_view text);

inline bool IsValidUtf8(std::string_view text) { return FirstInvalidUtf8(text) == text.size(); }

}  // namespace gesim::model

#endif  // GESIM_MODEL_UTF8_H_
