// Text helpers that several modules print with: items joined by a separator, and one CSV field
// quoted as RFC 4180 asks.
#ifndef GESIM_CORE_TEXT_H_
#define GESIM_CORE_TEXT_H_

#include <string>
#include <string_view>
#include <vector>

namespace gesim {

// "a, b, c" for {"a", "b", "c"} and ", "; "" for no items.
std::string Join(const std::vector<std::string>& items, std::string_view separator = ", ");

// `field` as one CSV field: unchanged unless it holds a comma, a quote, \n or \r; then in
// quotes, with each quote doubled (so a reader that follows RFC 4180 gets `field` back).
std::string CsvField(std::string_view field);

}  // namespace gesim

#endif  // GESIM_CORE_TEXT_H_
