// trajectory.csv: a header line of column names, then one line per recorded time step, numbers
// printed with %.17g so that reading them back gives the same doubles bit for bit.
#ifndef GESIM_OUTPUT_TRAJECTORY_CSV_H_
#define GESIM_OUTPUT_TRAJECTORY_CSV_H_

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gesim/output/trajectory_table.h"

namespace gesim::output {

// The CSV text of `rows` rows of names.size() numbers each, stored row after row in `values`.
std::string FormatCsv(const std::vector<std::string>& names, std::span<const double> values);

// Writes a table as CSV, atomically (a reader never sees half a file). Throws InputError.
void WriteTrajectoryCsv(const TrajectoryTable& table, const std::string& path);

// Parses CSV text (`file` names it in errors). Throws InputError "FILE:LINE: what is wrong" for
// an empty file, a header without a column 't', duplicate or empty column names, a line with
// the wrong number of fields, or a field that is not a number.
TrajectoryTable ParseTrajectoryCsv(std::string_view text, const std::string& file);

// Reads and parses a CSV file; throws InputError naming the path when it cannot be read.
TrajectoryTable ReadTrajectoryCsv(const std::string& path);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_CSV_H_
