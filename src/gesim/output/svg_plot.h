// A chart (chart.h) as SVG text. Written here rather than through Cairo's SVG surface, which
// turns every label into glyph outlines: this SVG keeps its labels as <text> (searchable,
// selectable, drawn by the viewer's font) and names each series (data-name).
#ifndef GESIM_OUTPUT_SVG_PLOT_H_
#define GESIM_OUTPUT_SVG_PLOT_H_

#include <string>
#include <vector>

#include "gesim/output/chart.h"
#include "gesim/output/trajectory_table.h"

namespace gesim::output {

std::string RenderSvg(const Chart& chart);

// LayOutChart, then RenderSvg. Throws ArgumentError for a column the table lacks.
std::string RenderSvgPlot(const TrajectoryTable& table, const std::vector<std::string>& ys,
                          const PlotOptions& options = {});

// Writes RenderSvgPlot atomically; throws InputError when the file cannot be written.
void PlotSvg(const TrajectoryTable& table, const std::vector<std::string>& ys,
             const std::string& path, const PlotOptions& options = {});

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_SVG_PLOT_H_
