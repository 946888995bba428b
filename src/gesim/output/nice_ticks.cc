#include "gesim/output/nice_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gesim::output {

namespace {

// The nice number (1, 2, 5 or 10 times a power of ten) closest to x (Heckbert, Graphics Gems).
double NiceNumber(double x) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  double nice = 10.0;
  if (fraction < 1.5) {
    nice = 1.0;
  } else if (fraction < 3.0) {
    nice = 2.0;
  } else if (fraction < 7.0) {
    nice = 5.0;
  }
  return nice * std::pow(10.0, exponent);
}

}  // namespace

Ticks NiceTicks(double lo, double hi, int target, bool expand) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double pad = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  target = std::max(2, target);
  Ticks t;
  t.step = NiceNumber((hi - lo) / (target - 1));
  const double first = std::ceil(lo / t.step - 1e-9) * t.step;
  if (expand) {
    t.min = std::floor(lo / t.step + 1e-9) * t.step;
    t.max = std::ceil(hi / t.step - 1e-9) * t.step;
  } else {
    t.min = lo;
    t.max = hi;
  }
  const double start = expand ? t.min : first;
  const int count = static_cast<int>(std::floor((t.max - start) / t.step + 1e-9)) + 1;
  for (int i = 0; i < count; ++i) {
    double v = start + i * t.step;
    if (std::abs(v) < t.step * 1e-9) v = 0.0;  // no "-0" or "1e-17" at the origin
    t.values.push_back(v);
  }
  return t;
}

std::string FormatTick(double value, double step) {
  char buffer[64];
  const double magnitude = std::max(std::abs(value), step);
  if (magnitude >= 1e6 || step < 1e-5) {
    std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  } else {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  }
  std::string text = buffer;
  if (text == "-0" || text.find_first_not_of("-0.") == std::string::npos) {
    if (text.front() == '-') text.erase(0, 1);
  }
  return text;
}

}  // namespace gesim::output
