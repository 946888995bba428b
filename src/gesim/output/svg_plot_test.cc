#include "gesim/output/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::output {
namespace {

TrajectoryTable Sines(int rows) {
  TrajectoryTable table;
  table.names = {"t", "q:a", "q:b", "q:c<&>"};
  table.columns.resize(4);
  for (int i = 0; i < rows; ++i) {
    const double t = i * 0.01;
    table.columns[0].push_back(t);
    table.columns[1].push_back(std::sin(t));
    table.columns[2].push_back(2.0 * std::cos(t));
    table.columns[3].push_back(t * t);
  }
  return table;
}

// Minimal well-formedness: every tag closes in order, attribute quotes balance, and the only
// '&' are entities.
bool WellFormed(const std::string& xml, std::string& why) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) return why = "unclosed '<'", false;
    const std::string tag = xml.substr(i + 1, end - i - 1);
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return why = "quotes: " + tag, false;
    if (tag.front() == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return why = "mismatched " + tag, false;
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
    i = end + 1;
  }
  if (!stack.empty()) return why = "unclosed <" + stack.back() + ">", false;
  for (std::size_t a = xml.find('&'); a != std::string::npos; a = xml.find('&', a + 1)) {
    bool entity = false;
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;"})
      entity = entity || xml.compare(a, std::strlen(e), e) == 0;
    if (!entity) return why = "bare &", false;
  }
  return true;
}

// The value of attribute `name` of every <polyline> element.
std::vector<std::string> PolylineAttribute(const std::string& svg, const std::string& name) {
  std::vector<std::string> out;
  for (std::size_t i = svg.find("<polyline"); i != std::string::npos;
       i = svg.find("<polyline", i + 1)) {
    const std::string tag = svg.substr(i, svg.find('>', i) - i);
    const std::size_t a = tag.find(" " + name + "=\"");
    if (a == std::string::npos) continue;
    const std::size_t start = a + name.size() + 3;
    out.push_back(tag.substr(start, tag.find('"', start) - start));
  }
  return out;
}

std::vector<std::string> PolylinePoints(const std::string& svg) {
  return PolylineAttribute(svg, "points");
}

int CountPoints(const std::string& points) {
  std::istringstream in(points);
  std::string pair;
  int n = 0;
  while (in >> pair) {
    if (pair.find(',') == std::string::npos) return -1;
    ++n;
  }
  return n;
}

TEST(SvgPlotTest, IsWellFormedWithOnePolylinePerSeries) {
  PlotOptions options;
  options.title = "demo";
  const std::string svg = RenderSvgPlot(Sines(101), {"q:a", "q:b", "q:c<&>"}, options);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  std::string why;
  EXPECT_TRUE(WellFormed(svg, why)) << why;
  const auto polylines = PolylinePoints(svg);
  ASSERT_EQ(polylines.size(), 3u);
  for (const auto& p : polylines) EXPECT_EQ(CountPoints(p), 101);
  EXPECT_NE(svg.find(">demo</text>"), std::string::npos);
  EXPECT_NE(svg.find("q:c&lt;&amp;&gt;"), std::string::npos);  // legend, escaped
}

TEST(SvgPlotTest, StrayBytesInTextStayWellFormedXml) {
  PlotOptions options;
  options.title = "bad \xff\x01 title \xc3\xa9";  // a stray byte, a control, then a valid é
  const std::string svg = RenderSvgPlot(Sines(11), {"q:a"}, options);
  std::string why;
  EXPECT_TRUE(WellFormed(svg, why)) << why;
  EXPECT_NE(svg.find(">bad ?? title \xc3\xa9</text>"), std::string::npos);
  EXPECT_EQ(svg.find('\xff'), std::string::npos);
  EXPECT_EQ(svg.find('\x01'), std::string::npos);
}

TEST(SvgPlotTest, SeriesHaveDistinctColours) {
  const std::string svg = RenderSvgPlot(Sines(5), {"q:a", "q:b", "q:c<&>"});
  const auto strokes = PolylineAttribute(svg, "stroke");
  EXPECT_EQ(strokes.size(), 3u);
  const std::set<std::string> colours(strokes.begin(), strokes.end());
  EXPECT_EQ(colours.size(), 3u);
}

TEST(SvgPlotTest, PointsSpanThePlotAreaAndFollowTheData) {
  // q:c = t^2 rises monotonically: x increases and SVG y decreases along the polyline.
  const std::string svg = RenderSvgPlot(Sines(50), {"q:c<&>"});
  const auto polylines = PolylinePoints(svg);
  ASSERT_EQ(polylines.size(), 1u);
  std::istringstream in(polylines[0]);
  std::string pair;
  double last_x = -1.0, last_y = 1e9;
  while (in >> pair) {
    const double x = std::stod(pair.substr(0, pair.find(',')));
    const double y = std::stod(pair.substr(pair.find(',') + 1));
    EXPECT_GT(x, last_x);
    EXPECT_LE(y, last_y);
    last_x = x;
    last_y = y;
  }
}

TEST(SvgPlotTest, AxisTicksAreLabelled) {
  const std::string svg = RenderSvgPlot(Sines(101), {"q:b"});  // 2 cos t over t in [0, 1]
  EXPECT_NE(svg.find(">0.0</text>"), std::string::npos);       // x ticks 0.0 ... 1.0
  EXPECT_NE(svg.find(">1.0</text>"), std::string::npos);
  EXPECT_NE(svg.find(">2.0</text>"), std::string::npos);  // y reaches 2
}

TEST(SvgPlotTest, NonFiniteValuesSplitTheLine) {
  TrajectoryTable table = Sines(10);
  table.columns[1][4] = std::nan("");
  const auto polylines = PolylinePoints(RenderSvgPlot(table, {"q:a"}));
  ASSERT_EQ(polylines.size(), 2u);
  EXPECT_EQ(CountPoints(polylines[0]), 4);
  EXPECT_EQ(CountPoints(polylines[1]), 5);
}

TEST(SvgPlotTest, UnknownColumnIsAArgumentError) {
  EXPECT_THROW(RenderSvgPlot(Sines(3), {"q:nope"}), ArgumentError);
  EXPECT_THROW(RenderSvgPlot(Sines(3), {}), ArgumentError);
}

}  // namespace
}  // namespace gesim::output
