// A chart (chart.h) drawn through Cairo: anti-aliased lines, text in the chart font (plot_font.h)
// and PNG encoding by Cairo's image surface.
#ifndef GESIM_OUTPUT_CAIRO_PLOT_H_
#define GESIM_OUTPUT_CAIRO_PLOT_H_

#include <string>
#include <vector>

#include "gesim/output/chart.h"
#include "gesim/output/trajectory_table.h"

// Cairo's own declaration of its drawing context (cairo.h), so that this header needs no Cairo
// include path: Cairo stays a private dependency of gesim::output.
typedef struct _cairo cairo_t;

namespace gesim::output {

// Draws `chart` on `cr` in the chart's pixel coordinates: white background, grid, frame,
// labels, then the series clipped to the plot area and their legend swatches.
void DrawChart(cairo_t* cr, const Chart& chart);

// The bytes of a PNG file (8-bit RGB, chart.width x chart.height) of DrawChart. Throws Error
// when Cairo cannot make the image (out of memory).
std::string RenderPng(const Chart& chart);

// LayOutChart, then RenderPng, written atomically. Throws ArgumentError for a column the table
// lacks, InputError when the file cannot be written.
void PlotPng(const TrajectoryTable& table, const std::vector<std::string>& ys,
             const std::string& path, const PlotOptions& options = {});

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_CAIRO_PLOT_H_
