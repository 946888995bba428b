#include "gesim/output/study_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "gesim/core/argument_error.h"
#include "gesim/output/trajectory_table.h"

namespace gesim::output {

namespace {

constexpr Colour kFailed{0xd6, 0x27, 0x28};
constexpr Colour kFailedCell{0xd9, 0xd9, 0xd9};

// Viridis at five stops: ordered in lightness, so that the map reads in grey too.
Colour Scale(double u) {
  constexpr std::array<Colour, 5> stops = {{{0x44, 0x01, 0x54},
                                            {0x3b, 0x52, 0x8b},
                                            {0x21, 0x90, 0x8c},
                                            {0x5d, 0xc8, 0x63},
                                            {0xfd, 0xe7, 0x25}}};
  u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(u), stops.size() - 2);
  const double f = u - static_cast<double>(i);
  const auto mix = [&](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (b - a)));
  };
  return {mix(stops[i].r, stops[i + 1].r), mix(stops[i].g, stops[i + 1].g),
          mix(stops[i].b, stops[i + 1].b)};
}

// An x of `size` pixels centred on `at`, as two strokes of one series.
void Cross(ChartSeries& series, Point2 at, double size) {
  const double h = size / 2;
  series.runs.push_back({{at.x - h, at.y - h}, {at.x + h, at.y + h}});
  series.runs.push_back({{at.x - h, at.y + h}, {at.x + h, at.y - h}});
}

// The cell edges of sorted distinct `values`: halfway to each neighbour, the ends as far out as
// the nearest inner edge is in.
std::vector<double> Edges(const std::vector<double>& values) {
  std::vector<double> edges(values.size() + 1);
  if (values.size() == 1) {
    edges = {values[0] - 0.5, values[0] + 0.5};
    return edges;
  }
  for (std::size_t i = 1; i < values.size(); ++i) edges[i] = (values[i - 1] + values[i]) / 2;
  edges.front() = values.front() - (edges[1] - values.front());
  edges.back() = values.back() + (values.back() - edges[values.size() - 1]);
  return edges;
}

std::vector<double> Distinct(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

std::size_t IndexOf(const std::vector<double>& sorted, double v) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), v) -
                                  sorted.begin());
}

void RemoveLegend(Chart& chart) {
  chart.labels.erase(std::remove_if(chart.labels.begin(), chart.labels.end(),
                                    [](const Label& l) { return l.role == "legend"; }),
                     chart.labels.end());
  chart.series.clear();
}

ChartSeries FailedSeries(const Chart& chart, int count) {
  ChartSeries failed;
  failed.name = "failed (" + std::to_string(count) + ")";
  failed.colour = kFailed;
  const double y = chart.top + 30.0 + 22.0 * static_cast<double>(chart.series.size());
  failed.legend_swatch = {{chart.right + 12.0, y - 4.0}, {chart.right + 32.0, y - 4.0}};
  return failed;
}

void AddLegendLabel(Chart& chart, const ChartSeries& s) {
  chart.labels.push_back({s.name,
                          "legend",
                          {s.legend_swatch.b.x + 6.0, s.legend_swatch.b.y + 4.0},
                          Label::Anchor::kStart,
                          12.0,
                          false});
}

Chart LineChart(const StudyTable& table, const std::vector<std::string>& columns,
                PlotOptions options) {
  const std::string& x_name = table.quantities[0];
  std::vector<std::size_t> order(table.rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return table.rows[a].values[0] < table.rows[b].values[0];
  });
  TrajectoryTable data;
  data.names = {x_name};
  data.columns.resize(1);
  for (std::size_t i : order) data.columns[0].push_back(table.rows[i].values[0]);
  for (const std::string& column : columns) {
    const std::vector<double> ys = StudyColumn(table, column);
    data.names.push_back(column);
    data.columns.emplace_back();
    for (std::size_t i : order) data.columns.back().push_back(ys[i]);
  }
  options.x_column = x_name;
  options.x_label = x_name;
  Chart chart = LayOutChart(data, columns, options);
  const auto px = [&](double x) {
    return chart.left +
           (x - chart.x_min) / (chart.x_max - chart.x_min) * (chart.right - chart.left);
  };
  int count = 0;
  for (const auto& r : table.rows) count += r.assembled ? 0 : 1;
  if (count == 0) return chart;
  ChartSeries failed = FailedSeries(chart, count);
  for (const auto& r : table.rows) {
    if (!r.assembled) Cross(failed, {px(r.values[0]), chart.bottom - 8.0}, 8.0);
  }
  AddLegendLabel(chart, failed);
  chart.series.push_back(std::move(failed));
  return chart;
}

Chart HeatMap(const StudyTable& table, const std::vector<double>& zs, const std::string& column,
              PlotOptions options) {
  // The y column is named after the plotted one, so that the margin LayOutChart keeps for its
  // legend fits the colour bar's title.
  TrajectoryTable data;
  data.names = {table.quantities[0], column + " (failed 0000)"};
  data.columns.resize(2);
  std::vector<double> xs, ys;
  for (const auto& r : table.rows) {
    xs.push_back(r.values[0]);
    ys.push_back(r.values[1]);
  }
  const std::vector<double> dx = Distinct(xs), dy = Distinct(ys);
  const std::vector<double> ex = Edges(dx), ey = Edges(dy);
  // The axes span the cells' edges.
  data.columns[0] = {ex.front(), ex.back()};
  data.columns[1] = {ey.front(), ey.back()};
  options.x_column = table.quantities[0];
  options.x_label = table.quantities[0];
  if (options.y_label.empty()) options.y_label = table.quantities[1];
  Chart chart = LayOutChart(data, {data.names[1]}, options);
  RemoveLegend(chart);
  const auto px = [&](double x) {
    return chart.left +
           (x - chart.x_min) / (chart.x_max - chart.x_min) * (chart.right - chart.left);
  };
  const auto py = [&](double y) {
    return chart.bottom -
           (y - chart.y_min) / (chart.y_max - chart.y_min) * (chart.bottom - chart.top);
  };
  double lo = INFINITY, hi = -INFINITY;
  for (double z : zs) {
    if (!std::isfinite(z)) continue;
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  if (lo > hi) lo = 0.0, hi = 1.0;
  int count = 0;
  for (const auto& r : table.rows) count += r.assembled ? 0 : 1;
  ChartSeries failed = FailedSeries(chart, count);
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const std::size_t i = IndexOf(dx, xs[k]), j = IndexOf(dy, ys[k]);
    const double x0 = px(ex[i]), x1 = px(ex[i + 1]), y0 = py(ey[j + 1]), y1 = py(ey[j]);
    const bool known = std::isfinite(zs[k]);
    const double u = hi > lo ? (zs[k] - lo) / (hi - lo) : 0.5;
    chart.cells.push_back({x0, y0, x1 - x0, y1 - y0, known ? Scale(u) : kFailedCell});
    if (!table.rows[k].assembled) {
      Cross(failed, {(x0 + x1) / 2, (y0 + y1) / 2},
            std::clamp(std::min(x1 - x0, y1 - y0) * 0.6, 3.0, 10.0));
    }
  }
  // The colour bar in the legend's place: the column's name, its range, twenty steps.
  const double bar_x = chart.right + 14.0, bar_top = chart.top + 40.0;
  const double bar_bottom = std::max(bar_top + 60.0, chart.bottom - 60.0);
  constexpr int kSteps = 20;
  const double step = (bar_bottom - bar_top) / kSteps;
  for (int s = 0; s < kSteps; ++s) {
    chart.cells.push_back(
        {bar_x, bar_bottom - (s + 1) * step, 16.0, step + 0.5, Scale((s + 0.5) / kSteps)});
  }
  const auto number = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.4g", v);
    return std::string(buffer);
  };
  chart.labels.push_back(
      {column, "legend", {bar_x, chart.top + 24.0}, Label::Anchor::kStart, 12.0, false});
  chart.labels.push_back(
      {number(hi), "legend", {bar_x + 20.0, bar_top + 4.0}, Label::Anchor::kStart, 12.0, false});
  chart.labels.push_back(
      {number(lo), "legend", {bar_x + 20.0, bar_bottom + 4.0}, Label::Anchor::kStart, 12.0, false});
  if (count > 0) {
    failed.legend_swatch = {{bar_x, bar_bottom + 30.0}, {bar_x + 16.0, bar_bottom + 30.0}};
    AddLegendLabel(chart, failed);
    chart.series.push_back(std::move(failed));
  }
  return chart;
}

}  // namespace

std::vector<std::string> StudyColumns(const StudyTable& table) {
  std::vector<std::string> out;
  for (const auto& o : table.outputs) {
    for (const char* s : {":min", ":max", ":final"}) out.push_back(o + s);
  }
  out.push_back("max_residual");
  return out;
}

std::vector<double> StudyColumn(const StudyTable& table, const std::string& column) {
  const std::vector<std::string> columns = StudyColumns(table);
  const auto it = std::find(columns.begin(), columns.end(), column);
  if (it == columns.end()) {
    std::string known;
    for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
    throw ArgumentError("the study has no column '" + column + "'; its columns: " + known,
                        "study-column");
  }
  const auto index = static_cast<std::size_t>(it - columns.begin());
  std::vector<double> out;
  for (const auto& r : table.rows) {
    if (column == "max_residual") {
      out.push_back(r.max_residual);
      continue;
    }
    const std::size_t o = index / 3;
    if (o >= r.outputs.size()) {
      out.push_back(kNotAvailable);
      continue;
    }
    const OutputExtremes& e = r.outputs[o];
    out.push_back(index % 3 == 0 ? e.min : index % 3 == 1 ? e.max : e.final);
  }
  return out;
}

Chart LayOutStudyChart(const StudyTable& table, const std::vector<std::string>& columns,
                       const PlotOptions& options) {
  if (table.rows.empty()) throw ArgumentError("the study has no variants to plot", "study-plot");
  if (table.quantities.empty() || table.quantities.size() > 2) {
    throw ArgumentError("the study varies " + std::to_string(table.quantities.size()) +
                            " quantities; a chart shows one (a line) or two (a heat map)",
                        "study-plot");
  }
  if (columns.empty()) throw ArgumentError("nothing to plot: name a column", "study-plot");
  if (table.quantities.size() == 2 && columns.size() > 1) {
    throw ArgumentError("a heat map shows one column, not " + std::to_string(columns.size()),
                        "study-plot");
  }
  for (const auto& column : columns) StudyColumn(table, column);  // names an unknown one
  PlotOptions o = options;
  if (o.title.empty()) {
    for (const auto& column : columns) o.title += (o.title.empty() ? "" : ", ") + column;
  }
  return table.quantities.size() == 1
             ? LineChart(table, columns, o)
             : HeatMap(table, StudyColumn(table, columns.front()), columns.front(), o);
}

Chart LayOutStudyChart(const StudyTable& table, const std::string& column,
                       const PlotOptions& options) {
  return LayOutStudyChart(table, std::vector<std::string>{column}, options);
}

}  // namespace gesim::output
