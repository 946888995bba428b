#include "gesim/output/column_extremes.h"

#include <algorithm>
#include <cstddef>

namespace gesim::output {

ColumnExtremes::ColumnExtremes(const std::vector<std::string>& names,
                               const std::vector<std::string>& wanted)
    : extremes_(wanted.size()) {
  for (const auto& w : wanted) {
    const auto it = std::find(names.begin(), names.end(), w);
    columns_.push_back(it == names.end() ? -1 : static_cast<int>(it - names.begin()));
  }
}

void ColumnExtremes::Observe(std::span<const double> row) {
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    if (columns_[k] < 0) continue;
    const double v = row[static_cast<std::size_t>(columns_[k])];
    OutputExtremes& e = extremes_[k];
    if (rows_ == 0) {
      e.min = e.max = v;
    } else {
      e.min = std::min(e.min, v);
      e.max = std::max(e.max, v);
    }
    e.final = v;
  }
  ++rows_;
}

}  // namespace gesim::output
