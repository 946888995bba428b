// A chart (chart.h) as a PNG image, drawn by the anti-aliased rasteriser (raster_canvas.h).
#ifndef GESIM_OUTPUT_PNG_PLOT_H_
#define GESIM_OUTPUT_PNG_PLOT_H_

#include <string>
#include <vector>

#include "gesim/output/chart.h"
#include "gesim/output/raster_canvas.h"
#include "gesim/output/trajectory_table.h"

namespace gesim::output {

Canvas RasteriseChart(const Chart& chart);

// The PNG bytes of RasteriseChart.
std::string RenderPng(const Chart& chart);

// LayOutChart, then RenderPng, written atomically. Throws UsageError for a column the table
// lacks, InputError when the file cannot be written.
void PlotPng(const TrajectoryTable& table, const std::vector<std::string>& ys,
             const std::string& path, const PlotOptions& options = {});

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_PNG_PLOT_H_
