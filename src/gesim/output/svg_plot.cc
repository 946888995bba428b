#include "gesim/output/svg_plot.h"

#include <cstdio>

#include "gesim/core/atomic_file.h"
#include "gesim/output/plot_font.h"

namespace gesim::output {

namespace {

// `text` as XML 1.0 character data: valid UTF-8 (PlotText: each stray byte becomes '?'), no
// control characters other than tab and line ends (also '?'), the markup characters escaped. A
// column name or title from a file is whatever bytes the file held.
std::string Escape(const std::string& text) {
  std::string out;
  for (char c : PlotText(text)) {
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') c = '?';
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Fixed(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  return buffer;
}

std::string Line(const Segment& s) {
  return "<line x1=\"" + Fixed(s.a.x) + "\" y1=\"" + Fixed(s.a.y) + "\" x2=\"" + Fixed(s.b.x) +
         "\" y2=\"" + Fixed(s.b.y) + "\"";
}

std::string Dash(const std::vector<double>& dash) {
  if (dash.empty()) return "";
  std::string out = " stroke-dasharray=\"";
  for (std::size_t i = 0; i < dash.size(); ++i) out += (i > 0 ? " " : "") + Fixed(dash[i]);
  return out + "\"";
}

std::string Text(const Label& l) {
  const char* anchor = l.anchor == Label::Anchor::kStart    ? "start"
                       : l.anchor == Label::Anchor::kMiddle ? "middle"
                                                            : "end";
  std::string out = "<text class=\"" + l.role + "\"";
  if (l.vertical) {
    out += " transform=\"translate(" + Fixed(l.at.x) + "," + Fixed(l.at.y) + ") rotate(-90)\"";
  } else {
    out += " x=\"" + Fixed(l.at.x) + "\" y=\"" + Fixed(l.at.y) + "\"";
  }
  out += std::string(" text-anchor=\"") + anchor + "\"";
  if (l.size != 12.0) out += " font-size=\"" + Fixed(l.size) + "\"";
  return out + ">" + Escape(l.text) + "</text>\n";
}

}  // namespace

std::string RenderSvg(const Chart& chart) {
  const std::string w = std::to_string(chart.width), h = std::to_string(chart.height);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h +
                    "\" viewBox=\"0 0 " + w + " " + h +
                    "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<g class=\"grid\" stroke=\"" + chart.grid_colour.Hex() + "\" stroke-width=\"1\">\n";
  for (const auto& s : chart.grid) svg += Line(s) + "/>\n";
  svg += "</g>\n";
  if (!chart.cells.empty()) {
    svg += "<g class=\"cells\">\n";
    for (const auto& c : chart.cells) {
      svg += "<rect x=\"" + Fixed(c.x) + "\" y=\"" + Fixed(c.y) + "\" width=\"" + Fixed(c.width) +
             "\" height=\"" + Fixed(c.height) + "\" fill=\"" + c.fill.Hex() + "\"/>\n";
    }
    svg += "</g>\n";
  }
  const std::string area = "x=\"" + Fixed(chart.left) + "\" y=\"" + Fixed(chart.top) +
                           "\" width=\"" + Fixed(chart.right - chart.left) + "\" height=\"" +
                           Fixed(chart.bottom - chart.top) + "\"";
  svg += "<rect class=\"axes\" " + area + " fill=\"none\" stroke=\"" + chart.axes_colour.Hex() +
         "\" stroke-width=\"1\"/>\n";
  svg += "<g class=\"labels\" fill=\"" + chart.text_colour.Hex() + "\">\n";
  for (const auto& l : chart.labels) svg += Text(l);
  svg += "</g>\n";
  svg += "<clipPath id=\"plot-area\"><rect " + area + "/></clipPath>\n";
  for (const auto& s : chart.series) {
    const std::string stroke = "stroke=\"" + s.colour.Hex() + "\"";
    svg +=
        "<g class=\"series\" data-name=\"" + Escape(s.name) + "\" clip-path=\"url(#plot-area)\">\n";
    for (const auto& run : s.runs) {
      svg += "<polyline fill=\"none\" " + stroke + " stroke-width=\"1.5\"" + Dash(s.dash) +
             " points=\"";
      for (std::size_t i = 0; i < run.size(); ++i) {
        svg += (i > 0 ? " " : "") + Fixed(run[i].x) + "," + Fixed(run[i].y);
      }
      svg += "\"/>\n";
    }
    svg += "</g>\n";
    svg += Line(s.legend_swatch) + " class=\"swatch\" " + stroke + " stroke-width=\"2\"" +
           Dash(s.dash) + "/>\n";
  }
  svg += "</svg>\n";
  return svg;
}

std::string RenderSvgPlot(const TrajectoryTable& table, const std::vector<std::string>& ys,
                          const PlotOptions& options) {
  return RenderSvg(LayOutChart(table, ys, options));
}

void PlotSvg(const TrajectoryTable& table, const std::vector<std::string>& ys,
             const std::string& path, const PlotOptions& options) {
  WriteFileAtomically(path, RenderSvgPlot(table, ys, options));
}

}  // namespace gesim::output
