// A trajectory as named columns of numbers: what trajectory.csv holds, column by column.
#ifndef GESIM_OUTPUT_TRAJECTORY_TABLE_H_
#define GESIM_OUTPUT_TRAJECTORY_TABLE_H_

#include <cstddef>
#include <string>
#include <vector>

namespace gesim::output {

struct TrajectoryTable {
  std::vector<std::string> names;            // "t", "q:B.x", "v:leg1_length", ...
  std::vector<std::vector<double>> columns;  // one per name, all of rows() entries

  // Index of the column called `name`, or -1 when there is none.
  int Find(const std::string& name) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_TABLE_H_
