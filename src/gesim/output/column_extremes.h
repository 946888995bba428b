// The smallest, largest and last value of some columns of a trajectory, accumulated row by row
// while the run goes (a design study's OUTPUT:min, :max, :final), so that no row has to stay
// in memory. Observe runs inside the time-step loop: it never allocates.
#ifndef GESIM_OUTPUT_COLUMN_EXTREMES_H_
#define GESIM_OUTPUT_COLUMN_EXTREMES_H_

#include <span>
#include <string>
#include <vector>

#include "gesim/output/study_table.h"

namespace gesim::output {

class ColumnExtremes {
 public:
  // The extremes of the columns called `wanted` among a trajectory's `names`; one that is not
  // among them stays kNotAvailable.
  ColumnExtremes(const std::vector<std::string>& names, const std::vector<std::string>& wanted);

  // One row of names.size() numbers, in time order.
  void Observe(std::span<const double> row);

  // One per wanted column (kNotAvailable everywhere before the first row).
  const std::vector<OutputExtremes>& extremes() const { return extremes_; }
  long rows() const { return rows_; }

 private:
  std::vector<int> columns_;  // per wanted column its index in the row, -1 when absent
  std::vector<OutputExtremes> extremes_;
  long rows_ = 0;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_COLUMN_EXTREMES_H_
