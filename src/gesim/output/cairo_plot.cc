#include "gesim/output/cairo_plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/plot_font.h"

namespace gesim::output {

namespace {

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

// Axis-parallel hairlines on pixel centres, so that they stay crisp.
double Snap(double v) { return std::floor(v) + 0.5; }

void SetColour(cairo_t* cr, Colour c) {
  cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

void StrokeSegment(cairo_t* cr, const Segment& s) {
  cairo_move_to(cr, s.a.x, s.a.y);
  cairo_line_to(cr, s.b.x, s.b.y);
  cairo_stroke(cr);
}

void DrawLabel(cairo_t* cr, const Label& label) {
  SelectPlotFont(cr, label.size);
  const std::string text = PlotText(label.text);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  double start = 0.0;  // offset along the text direction
  if (label.anchor == Label::Anchor::kMiddle) start = -extents.x_advance / 2.0;
  if (label.anchor == Label::Anchor::kEnd) start = -extents.x_advance;
  // Whole-pixel origins keep the hinted glyphs crisp.
  cairo_save(cr);
  cairo_translate(cr, std::round(label.at.x), std::round(label.at.y));
  if (label.vertical) cairo_rotate(cr, -std::numbers::pi / 2.0);  // counter-clockwise on screen
  cairo_move_to(cr, std::round(start), 0.0);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

void StrokeSeriesLine(cairo_t* cr, const std::vector<Point2>& points) {
  if (points.empty()) return;
  cairo_move_to(cr, points[0].x, points[0].y);
  // A lone point (between two gaps) is a round dot: a zero-length line with round caps.
  if (points.size() == 1) cairo_line_to(cr, points[0].x, points[0].y);
  for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr, points[i].x, points[i].y);
  cairo_stroke(cr);
}

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

void DrawChart(cairo_t* cr, const Chart& chart) {
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);

  cairo_set_line_width(cr, 1.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  SetColour(cr, chart.grid_colour);
  for (const auto& s : chart.grid) {
    StrokeSegment(cr, {{Snap(s.a.x), Snap(s.a.y)}, {Snap(s.b.x), Snap(s.b.y)}});
  }
  for (const auto& c : chart.cells) {
    SetColour(cr, c.fill);
    cairo_rectangle(cr, c.x, c.y, c.width, c.height);
    cairo_fill(cr);
  }
  SetColour(cr, chart.axes_colour);
  const double l = Snap(chart.left), t = Snap(chart.top);
  cairo_rectangle(cr, l, t, Snap(chart.right) - l, Snap(chart.bottom) - t);
  cairo_stroke(cr);

  SetColour(cr, chart.text_colour);
  for (const auto& label : chart.labels) DrawLabel(cr, label);

  // Round caps and joins: a line's ink is everything within half its width of the polyline.
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const auto& s : chart.series) {
    SetColour(cr, s.colour);
    cairo_set_dash(cr, s.dash.data(), static_cast<int>(s.dash.size()), 0.0);
    cairo_save(cr);
    cairo_rectangle(cr, chart.left, chart.top, chart.right - chart.left, chart.bottom - chart.top);
    cairo_clip(cr);
    cairo_set_line_width(cr, 1.5);
    for (const auto& run : s.runs) StrokeSeriesLine(cr, run);
    cairo_restore(cr);
    cairo_set_line_width(cr, 2.0);
    StrokeSegment(cr, s.legend_swatch);
  }
  cairo_restore(cr);
}

std::string RenderPng(const Chart& chart) {
  const Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, std::max(1, chart.width),
                                                   std::max(1, chart.height)),
                        cairo_surface_destroy);
  const Context cr(cairo_create(surface.get()), cairo_destroy);
  DrawChart(cr.get(), chart);
  cairo_surface_flush(surface.get());
  std::string png;
  cairo_status_t status = cairo_status(cr.get());
  if (status == CAIRO_STATUS_SUCCESS) {
    status = cairo_surface_write_to_png_stream(surface.get(), AppendToString, &png);
  }
  if (status != CAIRO_STATUS_SUCCESS) {
    throw Error(std::string("RenderPng: Cairo could not draw the chart: ") +
                cairo_status_to_string(status));
  }
  return png;
}

void PlotPng(const TrajectoryTable& table, const std::vector<std::string>& ys,
             const std::string& path, const PlotOptions& options) {
  WriteFileAtomically(path, RenderPng(LayOutChart(table, ys, options)));
}

}  // namespace gesim::output
