// trajectory.csv: a header line of column names, then one line per recorded time step, numbers
// printed as the shortest text that reads back to the same double bit for bit (std::to_chars).
// Every CSV gesim writes (this, the streaming writer, study.csv) formats its numbers here.
#ifndef GESIM_OUTPUT_TRAJECTORY_CSV_H_
#define GESIM_OUTPUT_TRAJECTORY_CSV_H_

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gesim/output/trajectory_table.h"

namespace gesim::output {

// The most characters AppendCsvNumber writes ("-2.2250738585072014e-308").
inline constexpr std::size_t kMaxCsvNumberChars = 24;

// Writes the shortest round-trip text of `value` at `out` (room for kMaxCsvNumberChars) and
// returns the end. Never allocates: the streaming writer calls it inside the time-step loop.
char* AppendCsvNumber(char* out, double value);

// The header line: the names separated by commas (quoted as RFC 4180 wants), then '\n'.
std::string CsvHeaderLine(const std::vector<std::string>& names);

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
