#include "gesim/output/chart.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/output/nice_ticks.h"
#include "gesim/output/plot_font.h"

namespace gesim::output {

namespace {

// Tableau 10: distinct hues that stay distinct for most colour-blind readers; past ten series
// the colours repeat with a dash pattern.
constexpr std::array<Colour, 10> kColours = {{{0x1f, 0x77, 0xb4},
                                              {0xff, 0x7f, 0x0e},
                                              {0x2c, 0xa0, 0x2c},
                                              {0xd6, 0x27, 0x28},
                                              {0x94, 0x67, 0xbd},
                                              {0x8c, 0x56, 0x4b},
                                              {0xe3, 0x77, 0xc2},
                                              {0x7f, 0x7f, 0x7f},
                                              {0xbc, 0xbd, 0x22},
                                              {0x17, 0xbe, 0xcf}}};

const std::vector<double>& Column(const TrajectoryTable& table, const std::string& name) {
  const int i = table.Find(name);
  if (i < 0) throw ArgumentError("the trajectory has no column '" + name + "'");
  return table.columns[static_cast<std::size_t>(i)];
}

void Range(const std::vector<double>& values, double& lo, double& hi) {
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

}  // namespace

std::string Colour::Hex() const {
  char buffer[8];
  std::snprintf(buffer, sizeof(buffer), "#%02x%02x%02x", r, g, b);
  return buffer;
}

Chart LayOutChart(const TrajectoryTable& table, const std::vector<std::string>& ys,
                  const PlotOptions& options) {
  if (ys.empty()) throw ArgumentError("nothing to plot: name at least one column");
  const std::vector<double>& xs = Column(table, options.x_column);
  std::vector<const std::vector<double>*> columns;
  for (const auto& name : ys) columns.push_back(&Column(table, name));

  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  Range(xs, x_lo, x_hi);
  for (const auto* c : columns) Range(*c, y_lo, y_hi);
  if (x_lo > x_hi) x_lo = 0.0, x_hi = 1.0;
  if (y_lo > y_hi) y_lo = 0.0, y_hi = 1.0;
  const Ticks xt = NiceTicks(x_lo, x_hi, 8, /*expand=*/false);
  // 5% headroom so that no line runs along the frame; the ticks stay inside.
  const double pad = 0.05 * (y_hi - y_lo);
  const Ticks yt = NiceTicks(y_lo - pad, y_hi + pad, 7, /*expand=*/false);

  double legend_text = 0.0;
  for (const auto& name : ys) legend_text = std::max(legend_text, PlotTextWidth(name, 12.0));
  double tick_text = 0.0;
  for (double v : yt.values) {
    tick_text = std::max(tick_text, PlotTextWidth(FormatTick(v, yt.step), 12.0));
  }

  Chart chart;
  chart.width = options.width;
  chart.height = options.height;
  chart.left = 20.0 + tick_text + (options.y_label.empty() ? 0.0 : 22.0);
  chart.right = options.width - 24.0 - (36.0 + legend_text);
  chart.top = options.title.empty() ? 20.0 : 44.0;
  chart.bottom = options.height - 52.0;
  chart.x_min = xt.min;
  chart.x_max = xt.max;
  chart.y_min = yt.min;
  chart.y_max = yt.max;
  const double left = chart.left, right = chart.right, top = chart.top, bottom = chart.bottom;
  const auto px = [&](double x) {
    return left + (x - xt.min) / (xt.max - xt.min) * (right - left);
  };
  const auto py = [&](double y) {
    return bottom - (y - yt.min) / (yt.max - yt.min) * (bottom - top);
  };

  if (!options.title.empty()) {
    chart.labels.push_back(
        {options.title, "title", {(left + right) / 2, 28.0}, Label::Anchor::kMiddle, 16.0, false});
  }
  for (double v : xt.values) {
    chart.grid.push_back({{px(v), top}, {px(v), bottom}});
    chart.labels.push_back({FormatTick(v, xt.step),
                            "xtick",
                            {px(v), bottom + 18.0},
                            Label::Anchor::kMiddle,
                            12.0,
                            false});
  }
  for (double v : yt.values) {
    chart.grid.push_back({{left, py(v)}, {right, py(v)}});
    chart.labels.push_back({FormatTick(v, yt.step),
                            "ytick",
                            {left - 8.0, py(v) + 4.0},
                            Label::Anchor::kEnd,
                            12.0,
                            false});
  }
  chart.labels.push_back({options.x_label,
                          "xlabel",
                          {(left + right) / 2, options.height - 14.0},
                          Label::Anchor::kMiddle,
                          12.0,
                          false});
  if (!options.y_label.empty()) {
    chart.labels.push_back({options.y_label,
                            "ylabel",
                            {16.0, (top + bottom) / 2},
                            Label::Anchor::kMiddle,
                            12.0,
                            true});
  }

  for (std::size_t s = 0; s < columns.size(); ++s) {
    ChartSeries series;
    series.name = ys[s];
    series.colour = kColours[s % kColours.size()];
    switch ((s / kColours.size()) % 3) {
      case 1:
        series.dash = {6.0, 3.0};
        break;
      case 2:
        series.dash = {2.0, 2.0};
        break;
      default:
        break;
    }
    const auto& y = *columns[s];
    const std::size_t n = std::min(xs.size(), y.size());
    std::vector<Point2> run;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(xs[i]) || !std::isfinite(y[i])) {
        if (!run.empty()) series.runs.push_back(std::move(run));
        run.clear();
        continue;
      }
      run.push_back({px(xs[i]), py(y[i])});
    }
    if (!run.empty()) series.runs.push_back(std::move(run));
    const double ly = top + 8.0 + 18.0 * static_cast<double>(s);
    const double lx = right + 16.0;
    series.legend_swatch = {{lx, ly}, {lx + 24.0, ly}};
    chart.labels.push_back(
        {ys[s], "legend", {lx + 30.0, ly + 4.0}, Label::Anchor::kStart, 12.0, false});
    chart.series.push_back(std::move(series));
  }
  return chart;
}

}  // namespace gesim::output
