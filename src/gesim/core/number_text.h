// Numbers as text in the files gesim reads and writes (models, scenarios, CSV, JSON): always
// with a '.', whatever the process locale says. The studio runs under the user's locale (Qt calls
// setlocale(LC_ALL, "")), where printf's "%g" writes 0,5 under de_DE and strtod stops at the '.';
// std::to_chars and std::from_chars never look at the locale.
#ifndef GESIM_CORE_NUMBER_TEXT_H_
#define GESIM_CORE_NUMBER_TEXT_H_

#include <optional>
#include <string>
#include <string_view>

namespace gesim {

// The shortest text that reads back as exactly `x` ("0.5", "1e-07", "-3"); "nan", "inf" and
// "-inf" for the non-finite values.
std::string NumberText(double x);

// The number `text` spells in full (no spaces, no trailing characters; a leading '+' is
// accepted as strtod accepts it); nullopt when it spells none or is out of range.
std::optional<double> ParseNumber(std::string_view text);

}  // namespace gesim

#endif  // GESIM_CORE_NUMBER_TEXT_H_
