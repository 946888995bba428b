// Axis ticks at "nice" values (1, 2 or 5 times a power of ten), as a person would draw them.
#ifndef GESIM_OUTPUT_NICE_TICKS_H_
#define GESIM_OUTPUT_NICE_TICKS_H_

#include <string>
#include <vector>

namespace gesim::output {

struct Ticks {
  double min = 0.0;  // the axis range: [lo, hi] widened to whole steps when expanded
  double max = 1.0;
  double step = 0.1;
  std::vector<double> values;  // ticks in [min, max], ascending
};

// About `target` ticks covering [lo, hi]. With `expand` the range grows to the enclosing
// multiples of the step; without, it stays [lo, hi] and only the ticks inside are listed.
// An empty range (lo == hi) is widened around its value.
Ticks NiceTicks(double lo, double hi, int target = 6, bool expand = true);

// A tick label with just the decimals the step needs ("0.25", "-3", "1e-06").
std::string FormatTick(double value, double step);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_NICE_TICKS_H_
