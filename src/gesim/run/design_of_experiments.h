// The design of experiments of a design study (docs/design-studies.md): the quantities varied,
// each over [from, to], and the points at which the study runs its variants. A full grid takes
// `count` evenly spaced values of each quantity and every combination of them; a Latin hypercube
// of N samples cuts each range into N equal strata and hits each stratum of each quantity exactly
// once, at a point drawn from a seeded generator, so that the same seed gives the same samples on
// every machine and compiler (the generator and its draws are spelled out here, not left to the
// standard library's distributions).
#ifndef GESIM_RUN_DESIGN_OF_EXPERIMENTS_H_
#define GESIM_RUN_DESIGN_OF_EXPERIMENTS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gesim::run {

// One varied quantity: a model parameter or a numeric setting (settings_override.h).
struct Variation {
  std::string name;
  double from = 0.0;
  double to = 0.0;
  int count = 0;  // grid values; 0 when not given (a Latin hypercube takes its samples instead)
};

enum class Design { kGrid, kLatinHypercube };

// "grid" or "lhs"; nullopt otherwise.
std::optional<Design> ParseDesign(const std::string& text);
const char* ToString(Design design);

// "NAME=FROM:TO:COUNT", or "NAME=FROM:TO" (`count` 0). Throws ArgumentError whose message starts
// with "variation 'TEXT': " and says what is wrong (reason "variation"): no name, not numbers,
// a count below 1 or not whole, FROM equal to TO with more than one value.
Variation ParseVariation(const std::string& text);

// The most points a design may have (a grid's product of counts, a hypercube's samples).
inline constexpr long kMaxDesignPoints = 1000000;

// The grid's points: the count values of each variation (from + i (to - from) / (count - 1); one
// value: from), every combination, the last variation varying fastest. Throws ArgumentError
// (reason "variation") when a variation has no count, when the names repeat or when the grid
// would exceed `max_points`.
std::vector<std::vector<double>> GridPoints(const std::vector<Variation>& variations,
                                            long max_points = kMaxDesignPoints);

// `samples` points of a Latin hypercube over the variations' ranges (their counts are ignored):
// for each variation a random permutation of the strata, and in each stratum a uniformly drawn
// point. Throws ArgumentError for `samples` below 1 or above kMaxDesignPoints (a grid's limit
// too) or repeated names.
std::vector<std::vector<double>> LatinHypercubePoints(const std::vector<Variation>& variations,
                                                      int samples, std::uint64_t seed);

// The stratum of `value` in the range of `v` cut into `samples` strata (0 .. samples - 1).
int Stratum(const Variation& v, int samples, double value);

}  // namespace gesim::run

#endif  // GESIM_RUN_DESIGN_OF_EXPERIMENTS_H_
