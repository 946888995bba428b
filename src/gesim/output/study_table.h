// A design study's table (docs/design-studies.md), as DIR/study.csv holds it: one row per
// variant with the values of the varied quantities, whether the variant assembled over the whole
// run or failed (the group, time, step, kind and reason of the first failure), the largest
// constraint residual and, for each output, its minimum, maximum and final value. The writer
// (gesim/run/design_study.h) and the plot (study_plot.h) share this one definition of the format.
#ifndef GESIM_OUTPUT_STUDY_TABLE_H_
#define GESIM_OUTPUT_STUDY_TABLE_H_

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace gesim::output {

inline constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();

struct OutputExtremes {
  double min = kNotAvailable;
  double max = kNotAvailable;
  double final = kNotAvailable;
};

struct StudyRow {
  int variant = 0;             // 0-based, the order of the design
  std::vector<double> values;  // one per varied quantity
  bool assembled = false;      // every step solved
  // The first failure (empty / NaN when assembled): the group ("" when none is to blame), the
  // time and step, the kind (singular-jacobian, no-convergence, branch-flip, non-finite,
  // incoherent, error) and the message.
  std::string group;
  double time = kNotAvailable;
  int step = -1;
  std::string kind;
  std::string reason;
  double max_residual = kNotAvailable;
  std::vector<OutputExtremes> outputs;  // one per output when assembled, else empty
};

struct StudyTable {
  std::vector<std::string> quantities;  // the varied quantities' names
  std::vector<std::string> outputs;     // the model's outputs
  std::vector<StudyRow> rows;
};

// The CSV text: variant, each quantity, status (assembled|failed), group, time, step, kind,
// reason, max_residual, then OUTPUT:min, OUTPUT:max, OUTPUT:final for each output. Numbers as
// the shortest text that reads back to the same double (trajectory_csv.h), empty where not
// available; a text with a comma, quote or line break is quoted.
std::string FormatStudyCsv(const StudyTable& table);

// Parses what FormatStudyCsv writes; throws InputError naming `file` and the line otherwise.
StudyTable ParseStudyCsv(std::string_view text, const std::string& file);

// Reads and parses; throws InputError.
StudyTable ReadStudyCsv(const std::string& path);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_STUDY_TABLE_H_
