#include "gesim/core/number_text.h"

#include <charconv>
#include <system_error>

namespace gesim {

std::string NumberText(double x) {
  char buffer[32];  // the longest shortest double, "-2.2250738585072014e-308", is 24
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

std::optional<double> ParseNumber(std::string_view text) {
  if (text.starts_with('+') && !text.starts_with("+-")) text.remove_prefix(1);
  double value = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace gesim
