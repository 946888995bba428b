// The layout of a line chart of trajectory columns against time, as drawing primitives in pixel
// coordinates (y down), shared by the SVG and PNG renderers: axes with nice ticks and labels, a
// grid, one line per series (split where a value is not finite) in distinct colours, a legend
// and a title.
#ifndef GESIM_OUTPUT_CHART_H_
#define GESIM_OUTPUT_CHART_H_

#include <cstdint>
#include <string>
#include <vector>

#include "gesim/output/trajectory_table.h"

namespace gesim::output {

struct PlotOptions {
  std::string title;
  std::string x_column = "t";
  std::string x_label = "t [s]";
  std::string y_label;
  int width = 960;
  int height = 540;
};

struct Colour {
  std::uint8_t r = 0, g = 0, b = 0;
  std::string Hex() const;  // "#1f77b4"
};

struct Point2 {
  double x = 0.0, y = 0.0;
};

struct Segment {
  Point2 a, b;
};

struct Label {
  enum class Anchor { kStart, kMiddle, kEnd };
  std::string text;
  std::string role;  // title, xtick, ytick, xlabel, ylabel, legend
  Point2 at;         // the baseline point the anchor refers to
  Anchor anchor = Anchor::kStart;
  double size = 12.0;
  bool vertical = false;  // rotated 90 degrees counter-clockwise about `at`
};

struct ChartSeries {
  std::string name;
  Colour colour;
  std::vector<double> dash;               // on/off lengths in pixels; empty for a solid line
  std::vector<std::vector<Point2>> runs;  // polylines, split where a value is not finite
  Segment legend_swatch;
};

// A filled rectangle (a heat map's cell, a colour bar's step), drawn under the series.
struct Cell {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;  // the top-left corner, in pixels
  Colour fill;
};

struct Chart {
  int width = 0;
  int height = 0;
  double left = 0.0, top = 0.0, right = 0.0, bottom = 0.0;  // the plot area
  // The data at the plot area's edges (the first and last ticks): x_min at `left`, y_min at
  // `bottom`, so that a caller can place more marks in data coordinates.
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  std::vector<Cell> cells;
  std::vector<Segment> grid;
  std::vector<Label> labels;
  std::vector<ChartSeries> series;
  Colour text_colour{0x33, 0x33, 0x33};
  Colour grid_colour{0xe0, 0xe0, 0xe0};
  Colour axes_colour{0x33, 0x33, 0x33};
};

// Throws ArgumentError naming a column of `ys` (or the x column) the table lacks, and when `ys` is
// empty.
Chart LayOutChart(const TrajectoryTable& table, const std::vector<std::string>& ys,
                  const PlotOptions& options = {});

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_CHART_H_
