#include "gesim/output/chart.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::output {
namespace {

TrajectoryTable Table(int series, int rows) {
  TrajectoryTable table;
  table.names = {"t"};
  table.columns.resize(1);
  for (int s = 0; s < series; ++s) {
    table.names.push_back("q:s" + std::to_string(s));
    table.columns.emplace_back();
  }
  for (int i = 0; i < rows; ++i) {
    const double t = 0.5 * i / (rows - 1);  // t in [0, 0.5]
    table.columns[0].push_back(t);
    for (int s = 0; s < series; ++s) table.columns[1 + s].push_back(3.0 + s * t);
  }
  return table;
}

std::vector<std::string> Names(int series) {
  std::vector<std::string> out;
  for (int s = 0; s < series; ++s) out.push_back("q:s" + std::to_string(s));
  return out;
}

TEST(ChartTest, SeriesMapIntoThePlotArea) {
  const Chart chart = LayOutChart(Table(3, 11), Names(3));
  ASSERT_EQ(chart.series.size(), 3u);
  EXPECT_LT(chart.left, chart.right);
  EXPECT_LT(chart.top, chart.bottom);
  for (const auto& s : chart.series) {
    ASSERT_EQ(s.runs.size(), 1u);
    ASSERT_EQ(s.runs[0].size(), 11u);
    // t spans the whole x range exactly (no expansion on the time axis).
    EXPECT_DOUBLE_EQ(s.runs[0].front().x, chart.left);
    EXPECT_DOUBLE_EQ(s.runs[0].back().x, chart.right);
    for (const auto& p : s.runs[0]) {
      EXPECT_GE(p.y, chart.top - 1e-9);
      EXPECT_LE(p.y, chart.bottom + 1e-9);
    }
  }
  // Series 0 is constant: a horizontal line. Series 2 rises: y decreases on screen.
  EXPECT_DOUBLE_EQ(chart.series[0].runs[0].front().y, chart.series[0].runs[0].back().y);
  EXPECT_LT(chart.series[2].runs[0].back().y, chart.series[2].runs[0].front().y);
  EXPECT_NE(chart.series[0].colour.Hex(), chart.series[1].colour.Hex());
}

TEST(ChartTest, TicksLabelsLegendAndTitle) {
  PlotOptions options;
  options.title = "demo";
  options.y_label = "length [m]";
  const Chart chart = LayOutChart(Table(2, 5), Names(2), options);
  int xticks = 0, yticks = 0, legend = 0, titles = 0, ylabels = 0;
  for (const auto& l : chart.labels) {
    xticks += l.role == "xtick";
    yticks += l.role == "ytick";
    legend += l.role == "legend";
    titles += l.role == "title" && l.text == "demo";
    ylabels += l.role == "ylabel" && l.vertical;
  }
  EXPECT_GE(xticks, 4);
  EXPECT_GE(yticks, 3);
  EXPECT_EQ(legend, 2);
  EXPECT_EQ(titles, 1);
  EXPECT_EQ(ylabels, 1);
  EXPECT_EQ(chart.grid.size(), static_cast<std::size_t>(xticks + yticks));
  for (const auto& l : chart.labels) {
    if (l.role == "xtick") {
      EXPECT_GT(l.at.y, chart.bottom);
    } else if (l.role == "ytick") {
      EXPECT_LT(l.at.x, chart.left);
    } else if (l.role == "legend") {
      EXPECT_GT(l.at.x, chart.right);
    }
  }
}

TEST(ChartTest, ManySeriesGetDashes) {
  const Chart chart = LayOutChart(Table(12, 3), Names(12));
  EXPECT_TRUE(chart.series[9].dash.empty());
  EXPECT_FALSE(chart.series[10].dash.empty());
  EXPECT_EQ(chart.series[10].colour.Hex(), chart.series[0].colour.Hex());
}

TEST(ChartTest, NonFiniteSplitsRunsAndMissingColumnsAreArgumentErrors) {
  TrajectoryTable table = Table(1, 9);
  table.columns[1][3] = std::nan("");
  const Chart chart = LayOutChart(table, {"q:s0"});
  ASSERT_EQ(chart.series[0].runs.size(), 2u);
  EXPECT_EQ(chart.series[0].runs[0].size(), 3u);
  EXPECT_EQ(chart.series[0].runs[1].size(), 5u);
  EXPECT_THROW(LayOutChart(table, {"q:nope"}), ArgumentError);
  EXPECT_THROW(LayOutChart(table, {}), ArgumentError);
}

}  // namespace
}  // namespace gesim::output
