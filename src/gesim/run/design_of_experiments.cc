#include "gesim/run/design_of_experiments.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>

#include "gesim/core/argument_error.h"

namespace gesim::run {

namespace {

constexpr const char* kReason = "variation";

[[noreturn]] void Refuse(const std::string& text, const std::string& why) {
  throw ArgumentError("variation '" + text + "': " + why, kReason);
}

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

void RequireDistinctNames(const std::vector<Variation>& variations) {
  std::set<std::string> seen;
  for (const auto& v : variations) {
    if (!seen.insert(v.name).second) {
      throw ArgumentError("variation '" + v.name + "': the quantity is varied twice", kReason);
    }
  }
}

// A uniform draw in [0, 1) from the generator's 53 high bits: std::mt19937_64 is specified to
// the bit, unlike the standard distributions.
double Uniform(std::mt19937_64& generator) {
  return static_cast<double>(generator() >> 11) * 0x1.0p-53;
}

// A uniform whole number in [0, n) by rejection, for the same reason.
std::uint64_t Below(std::mt19937_64& generator, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  while (true) {
    const std::uint64_t x = generator();
    if (x < limit) return x % n;
  }
}

}  // namespace

std::optional<Design> ParseDesign(const std::string& text) {
  if (text == "grid") return Design::kGrid;
  if (text == "lhs") return Design::kLatinHypercube;
  return std::nullopt;
}

const char* ToString(Design design) { return design == Design::kGrid ? "grid" : "lhs"; }

Variation ParseVariation(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    Refuse(text, "needs NAME=FROM:TO:COUNT (e.g. l=0.05:0.2:16)");
  }
  Variation v;
  v.name = text.substr(0, eq);
  if (v.name.empty()) Refuse(text, "names no quantity before '='");
  std::vector<std::string> parts;
  std::string rest = text.substr(eq + 1);
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = rest.find(':', start);
    parts.push_back(rest.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() < 2 || parts.size() > 3) {
    Refuse(text, "needs FROM:TO:COUNT after '=' (e.g. " + v.name + "=0.05:0.2:16)");
  }
  if (!ParseNumber(parts[0], &v.from)) Refuse(text, "FROM '" + parts[0] + "' is not a number");
  if (!ParseNumber(parts[1], &v.to)) Refuse(text, "TO '" + parts[1] + "' is not a number");
  if (parts.size() == 3) {
    double count = 0.0;
    if (!ParseNumber(parts[2], &count) || count != std::floor(count) || count < 1 || count > 1e6) {
      Refuse(text, "COUNT '" + parts[2] + "' must be a whole number from 1 to 1000000");
    }
    v.count = static_cast<int>(count);
    if (v.count > 1 && v.from == v.to) {
      Refuse(text, "FROM equals TO: " + std::to_string(v.count) + " values would all be the same");
    }
  }
  return v;
}

std::vector<std::vector<double>> GridPoints(const std::vector<Variation>& variations,
                                            long max_points) {
  RequireDistinctNames(variations);
  long total = 1;
  for (const auto& v : variations) {
    if (v.count < 1) {
      throw ArgumentError("variation '" + v.name + "': a grid needs a COUNT (NAME=FROM:TO:COUNT)",
                          kReason);
    }
    total *= v.count;
    if (total > max_points) {
      throw ArgumentError("the grid has more than " + std::to_string(max_points) +
                              " points; use fewer values or a Latin hypercube",
                          kReason);
    }
  }
  if (variations.empty()) return {};
  std::vector<std::vector<double>> points;
  points.reserve(static_cast<std::size_t>(total));
  std::vector<int> index(variations.size(), 0);
  for (long k = 0; k < total; ++k) {
    std::vector<double> point(variations.size());
    for (std::size_t i = 0; i < variations.size(); ++i) {
      const Variation& v = variations[i];
      point[i] = v.count == 1              ? v.from
                 : index[i] == v.count - 1 ? v.to  // the end as written, not as the sum rounds it
                                           : v.from + index[i] * (v.to - v.from) / (v.count - 1);
    }
    points.push_back(std::move(point));
    for (std::size_t i = variations.size(); i-- > 0;) {
      if (++index[i] < variations[i].count) break;
      index[i] = 0;
    }
  }
  return points;
}

std::vector<std::vector<double>> LatinHypercubePoints(const std::vector<Variation>& variations,
                                                      int samples, std::uint64_t seed) {
  RequireDistinctNames(variations);
  if (samples < 1) {
    throw ArgumentError("a Latin hypercube needs at least 1 sample, not " + std::to_string(samples),
                        kReason);
  }
  if (samples > kMaxDesignPoints) {
    throw ArgumentError("a Latin hypercube of " + std::to_string(samples) +
                            " samples has more than " + std::to_string(kMaxDesignPoints) +
                            " points; use fewer samples",
                        kReason);
  }
  std::mt19937_64 generator(seed);
  const auto n = static_cast<std::size_t>(samples);
  std::vector<std::vector<double>> points(n, std::vector<double>(variations.size()));
  std::vector<std::size_t> strata(n);
  for (std::size_t i = 0; i < variations.size(); ++i) {
    const Variation& v = variations[i];
    for (std::size_t s = 0; s < n; ++s) strata[s] = s;
    for (std::size_t s = n; s > 1; --s) {  // Fisher-Yates
      std::swap(strata[s - 1], strata[Below(generator, s)]);
    }
    const double width = (v.to - v.from) / samples;
    for (std::size_t k = 0; k < n; ++k) {
      points[k][i] = v.from + (static_cast<double>(strata[k]) + Uniform(generator)) * width;
    }
  }
  return points;
}

int Stratum(const Variation& v, int samples, double value) {
  if (v.to == v.from) return 0;
  const double u = (value - v.from) / (v.to - v.from) * samples;
  return std::clamp(static_cast<int>(std::floor(u)), 0, samples - 1);
}

}  // namespace gesim::run
