#include "gesim/output/study_plot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gesim/core/argument_error.h"
#include "gesim/output/svg_plot.h"

namespace gesim::output {
namespace {

// One quantity: y = 2 x for x = 0 .. 9, the variants with x < 3 failed.
StudyTable Line() {
  StudyTable t;
  t.quantities = {"x"};
  t.outputs = {"y"};
  for (int k = 9; k >= 0; --k) {  // out of order, as a Latin hypercube lists them
    StudyRow r;
    r.variant = 9 - k;
    r.values = {static_cast<double>(k)};
    r.assembled = k >= 3;
    if (r.assembled) r.outputs = {{0.0, 2.0 * k, 1.0}};
    t.rows.push_back(r);
  }
  return t;
}

// Two quantities on a 4 x 3 grid: z = a + 10 b, failed where a = 0.
StudyTable Grid() {
  StudyTable t;
  t.quantities = {"a", "b"};
  t.outputs = {"z"};
  int k = 0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 3; ++b) {
      StudyRow r;
      r.variant = k++;
      r.values = {static_cast<double>(a), static_cast<double>(b)};
      r.assembled = a > 0;
      if (r.assembled) r.outputs = {{0, a + 10.0 * b, 0}};
      t.rows.push_back(r);
    }
  }
  return t;
}

TEST(StudyPlot, ColumnsAreEachOutputsExtremesAndTheResidual) {
  EXPECT_EQ(StudyColumns(Line()),
            (std::vector<std::string>{"y:min", "y:max", "y:final", "max_residual"}));
  const auto max = StudyColumn(Line(), "y:max");
  EXPECT_EQ(max[0], 18.0);
  EXPECT_TRUE(std::isnan(max[9]));
  EXPECT_THROW(StudyColumn(Line(), "y:mean"), ArgumentError);
}

TEST(StudyPlot, ALineThroughTheAssembledVariantsAndACrossPerFailedOne) {
  const Chart chart = LayOutStudyChart(Line(), "y:max");
  ASSERT_EQ(chart.series.size(), 2u);
  const ChartSeries& line = chart.series[0];
  ASSERT_EQ(line.runs.size(), 1u);  // x = 3 .. 9 sorted, the failed ones a gap before them
  ASSERT_EQ(line.runs[0].size(), 7u);
  const auto px = [&](double x) {
    return chart.left +
           (x - chart.x_min) / (chart.x_max - chart.x_min) * (chart.right - chart.left);
  };
  const auto py = [&](double y) {
    return chart.bottom -
           (y - chart.y_min) / (chart.y_max - chart.y_min) * (chart.bottom - chart.top);
  };
  for (int i = 0; i < 7; ++i) {
    const auto& p = line.runs[0][static_cast<std::size_t>(i)];
    EXPECT_NEAR(p.x, px(3.0 + i), 1e-9);
    EXPECT_NEAR(p.y, py(2.0 * (3.0 + i)), 1e-9);
  }
  const ChartSeries& failed = chart.series[1];
  EXPECT_EQ(failed.name, "failed (3)");
  ASSERT_EQ(failed.runs.size(), 6u);  // two strokes each
  for (int k = 0; k < 3; ++k) {
    const auto& stroke = failed.runs[static_cast<std::size_t>(2 * k)];
    EXPECT_NEAR((stroke[0].x + stroke[1].x) / 2, px(2.0 - k), 1e-9);  // rows 7, 8, 9: x = 2, 1, 0
  }
  EXPECT_TRUE(chart.cells.empty());
}

TEST(StudyPlot, AHeatMapCellPerVariantColouredByValueFailedOnesGreyAndCrossed) {
  const StudyTable t = Grid();
  const Chart chart = LayOutStudyChart(t, "z:max");
  ASSERT_GE(chart.cells.size(), t.rows.size());
  const Colour grey{0xd9, 0xd9, 0xd9};
  int grey_cells = 0;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const Cell& c = chart.cells[k];
    if (!t.rows[k].assembled) {
      ++grey_cells;
      EXPECT_EQ(c.fill.Hex(), grey.Hex());
    }
    EXPECT_GT(c.width, 0);
    EXPECT_GT(c.height, 0);
  }
  EXPECT_EQ(grey_cells, 3);
  // The largest value (a = 3, b = 2: the last row) takes the scale's top, the smallest
  // (a = 1, b = 0: row 3) its bottom.
  EXPECT_EQ(chart.cells[11].fill.Hex(), "#fde725");
  EXPECT_EQ(chart.cells[3].fill.Hex(), "#440154");
  // Cells of neighbouring a share an edge; b grows upwards.
  EXPECT_NEAR(chart.cells[3].x + chart.cells[3].width, chart.cells[6].x, 1e-9);
  EXPECT_LT(chart.cells[4].y, chart.cells[3].y);
  ASSERT_EQ(chart.series.size(), 1u);
  EXPECT_EQ(chart.series[0].runs.size(), 6u);
  const std::string svg = RenderSvg(chart);
  EXPECT_NE(svg.find("<g class=\"cells\">"), std::string::npos);
  EXPECT_NE(svg.find("fill=\"#fde725\""), std::string::npos);
}

TEST(StudyPlot, SeveralColumnsAreSeveralLinesOnOneQuantityButNotOnAHeatMap) {
  const Chart chart = LayOutStudyChart(Line(), std::vector<std::string>{"y:min", "y:max"});
  ASSERT_EQ(chart.series.size(), 3u);  // two lines and the failures
  EXPECT_EQ(chart.series[0].name, "y:min");
  EXPECT_EQ(chart.series[1].name, "y:max");
  EXPECT_THROW(LayOutStudyChart(Grid(), std::vector<std::string>{"z:min", "z:max"}), ArgumentError);
  EXPECT_THROW(LayOutStudyChart(Line(), std::vector<std::string>{}), ArgumentError);
}

TEST(StudyPlot, RefusesThreeQuantitiesAndAnEmptyStudy) {
  StudyTable t = Grid();
  t.quantities.push_back("c");
  for (auto& r : t.rows) r.values.push_back(0);
  EXPECT_THROW(LayOutStudyChart(t, "z:max"), ArgumentError);
  StudyTable empty = Grid();
  empty.rows.clear();
  EXPECT_THROW(LayOutStudyChart(empty, "z:max"), ArgumentError);
}

}  // namespace
}  // namespace gesim::output
