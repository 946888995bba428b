#include "gesim/output/png_plot.h"

#include <cmath>

#include "gesim/core/atomic_file.h"
#include "gesim/output/png_writer.h"

namespace gesim::output {

namespace {

// Axis-parallel hairlines on pixel centres, so that they stay crisp.
double Snap(double v) { return std::floor(v) + 0.5; }

Segment SnapSegment(const Segment& s) {
  return {{Snap(s.a.x), Snap(s.a.y)}, {Snap(s.b.x), Snap(s.b.y)}};
}

}  // namespace

Canvas RasteriseChart(const Chart& chart) {
  Canvas canvas(chart.width, chart.height, Colour{255, 255, 255});
  for (const auto& s : chart.grid) {
    const Segment g = SnapSegment(s);
    const Point2 points[] = {g.a, g.b};
    canvas.StrokePolyline(points, chart.grid_colour, 1.0);
  }
  const double l = Snap(chart.left), t = Snap(chart.top);
  const double r = Snap(chart.right), b = Snap(chart.bottom);
  const Point2 frame[] = {{l, t}, {r, t}, {r, b}, {l, b}, {l, t}};
  canvas.StrokePolyline(frame, chart.axes_colour, 1.0);
  for (const auto& label : chart.labels) canvas.DrawText(label, chart.text_colour);
  const ClipRect area{chart.left, chart.top, chart.right, chart.bottom};
  for (const auto& s : chart.series) {
    for (const auto& run : s.runs) canvas.StrokePolyline(run, s.colour, 1.5, s.dash, &area);
    const Point2 swatch[] = {s.legend_swatch.a, s.legend_swatch.b};
    canvas.StrokePolyline(swatch, s.colour, 2.0, s.dash);
  }
  return canvas;
}

std::string RenderPng(const Chart& chart) {
  const Canvas canvas = RasteriseChart(chart);
  return EncodePng(canvas.width(), canvas.height(), canvas.rgb());
}

void PlotPng(const TrajectoryTable& table, const std::vector<std::string>& ys,
             const std::string& path, const PlotOptions& options) {
  WriteFileAtomically(path, RenderPng(LayOutChart(table, ys, options)));
}

}  // namespace gesim::output
