#include "gesim/output/png_plot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gesim/output/png_testing.h"

namespace gesim::output {
namespace {

TrajectoryTable Waves() {
  TrajectoryTable table;
  table.names = {"t", "q:sin", "q:cos"};
  table.columns.resize(3);
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 0.01;
    table.columns[0].push_back(t);
    table.columns[1].push_back(std::sin(3.0 * t));
    table.columns[2].push_back(std::cos(3.0 * t));
  }
  return table;
}

int CountColour(const Canvas& canvas, Colour c, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const Colour p = canvas.At(x, y);
      n += p.r == c.r && p.g == c.g && p.b == c.b;
    }
  }
  return n;
}

TEST(PngPlotTest, DecodesToTheChartSize) {
  PlotOptions options;
  options.width = 640;
  options.height = 360;
  options.title = "waves";
  const auto decoded =
      testing::DecodePng(RenderPng(LayOutChart(Waves(), {"q:sin", "q:cos"}, options)));
  ASSERT_EQ(decoded.error, "");
  EXPECT_EQ(decoded.width, 640);
  EXPECT_EQ(decoded.height, 360);
  EXPECT_EQ(decoded.rgb.size(), 640u * 360u * 3u);
}

TEST(PngPlotTest, EachSeriesIsDrawnInItsColourInsideThePlotArea) {
  const Chart chart = LayOutChart(Waves(), {"q:sin", "q:cos"});
  const Canvas canvas = RasteriseChart(chart);
  const int l = static_cast<int>(chart.left) + 1, r = static_cast<int>(chart.right);
  const int t = static_cast<int>(chart.top) + 1, b = static_cast<int>(chart.bottom);
  for (const auto& s : chart.series) {
    // A 1.5 px line over ~750 px of width: well over 500 fully covered pixels.
    EXPECT_GT(CountColour(canvas, s.colour, l, t, r, b), 500) << s.name;
    // Each column of the plot area holds ink of the series (the line is continuous): a pixel at
    // least half covered, i.e. nearer the colour than half the way from white.
    const int from_white = (255 - s.colour.r) + (255 - s.colour.g) + (255 - s.colour.b);
    int columns_with_ink = 0;
    for (int x = l + 2; x < r - 2; ++x) {
      bool ink = false;
      for (int y = t; y < b && !ink; ++y) {
        const Colour p = canvas.At(x, y);
        ink = std::abs(p.r - s.colour.r) + std::abs(p.g - s.colour.g) + std::abs(p.b - s.colour.b) <
              from_white / 2;
      }
      columns_with_ink += ink;
    }
    EXPECT_EQ(columns_with_ink, r - l - 4) << s.name;
  }
  // Outside the plot area and the legend the series colours do not appear.
  for (const auto& s : chart.series) {
    EXPECT_EQ(CountColour(canvas, s.colour, 0, 0, l - 2, canvas.height()), 0);
  }
  // Mostly white: a chart, not a smear.
  EXPECT_GT(CountColour(canvas, Colour{255, 255, 255}, 0, 0, canvas.width(), canvas.height()),
            canvas.width() * canvas.height() * 3 / 4);
}

TEST(PngPlotTest, TickLabelsAreInked) {
  const Chart chart = LayOutChart(Waves(), {"q:sin"});
  const Canvas canvas = RasteriseChart(chart);
  int checked = 0;
  for (const auto& label : chart.labels) {
    if (label.role != "ytick") continue;
    // The ink of a right-aligned label lies left of its anchor, above the baseline.
    int ink = 0;
    const int ax = static_cast<int>(label.at.x), ay = static_cast<int>(label.at.y);
    for (int y = ay - 10; y < ay; ++y) {
      for (int x = ax - 30; x <= ax; ++x) ink += canvas.At(x, y).r < 128;
    }
    EXPECT_GT(ink, 5) << label.text;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

}  // namespace
}  // namespace gesim::output
