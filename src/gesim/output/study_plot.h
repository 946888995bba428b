// The chart of a design study (study_table.h): one column of the table (an output's min, max or
// final value, or max_residual) against the varied quantity as a line when one quantity was
// varied, or as a heat map over the two quantities when two were; the variants that failed are
// marked with red crosses (on the line chart's bottom edge; on their grey heat-map cells).
#ifndef GESIM_OUTPUT_STUDY_PLOT_H_
#define GESIM_OUTPUT_STUDY_PLOT_H_

#include <string>
#include <vector>

#include "gesim/output/chart.h"
#include "gesim/output/study_table.h"

namespace gesim::output {

// The table's plottable columns: OUTPUT:min, OUTPUT:max, OUTPUT:final for each output, then
// max_residual.
std::vector<std::string> StudyColumns(const StudyTable& table);

// The values of `column` (StudyColumns), one per row; NaN where a row has none (a failed one).
// Throws ArgumentError naming the column and the available ones.
std::vector<double> StudyColumn(const StudyTable& table, const std::string& column);

// The chart of `columns` (a line each against one quantity; exactly one for a heat map):
// options.x_column and x_label are ignored (the quantities are the axes); an empty title becomes
// the columns' names. Throws ArgumentError when the table has no rows, when it varies neither
// one nor two quantities, for no column or more than one on a heat map, and for an unknown one.
Chart LayOutStudyChart(const StudyTable& table, const std::vector<std::string>& columns,
                       const PlotOptions& options = {});
Chart LayOutStudyChart(const StudyTable& table, const std::string& column,
                       const PlotOptions& options = {});

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_STUDY_PLOT_H_
