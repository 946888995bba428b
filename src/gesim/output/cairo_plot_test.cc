#include "gesim/output/cairo_plot.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::output {
namespace {

// A PNG read back through Cairo's own decoder (libpng), independent of how it was written.
class Image {
 public:
  explicit Image(const std::string& png) : surface_(nullptr, cairo_surface_destroy), png_(png) {
    surface_.reset(cairo_image_surface_create_from_png_stream(&Image::Read, this));
  }
  cairo_status_t status() const { return cairo_surface_status(surface_.get()); }
  cairo_format_t format() const { return cairo_image_surface_get_format(surface_.get()); }
  int width() const { return cairo_image_surface_get_width(surface_.get()); }
  int height() const { return cairo_image_surface_get_height(surface_.get()); }
  Colour At(int x, int y) const {
    const unsigned char* row =
        cairo_image_surface_get_data(surface_.get()) +
        static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(surface_.get());
    std::uint32_t p;  // 0x00RRGGBB in native byte order
    std::memcpy(&p, row + 4 * x, 4);
    return {static_cast<std::uint8_t>(p >> 16), static_cast<std::uint8_t>(p >> 8),
            static_cast<std::uint8_t>(p)};
  }

 private:
  static cairo_status_t Read(void* closure, unsigned char* data, unsigned int length) {
    auto* self = static_cast<Image*>(closure);
    if (self->read_ + length > self->png_.size()) return CAIRO_STATUS_READ_ERROR;
    std::memcpy(data, self->png_.data() + self->read_, length);
    self->read_ += length;
    return CAIRO_STATUS_SUCCESS;
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
  std::string png_;
  std::size_t read_ = 0;
};

// How much of `c` a pixel holds over white: 1 fully the colour, 0 white (antialiasing blends
// linearly, so a pixel a line covers by a fraction f has ink f). The grid's light grey reads as
// about 0.2 of the first series' blue, so "no ink" is below kNoInk.
constexpr double kNoInk = 0.3;
double Ink(Colour pixel, Colour c) {
  const double from_white = (255 - c.r) + (255 - c.g) + (255 - c.b);
  const double off = std::abs(pixel.r - c.r) + std::abs(pixel.g - c.g) + std::abs(pixel.b - c.b);
  return 1.0 - off / from_white;
}

// The most ink of `c` in the 3 x 3 pixels around (x, y).
double InkNear(const Image& image, double x, double y, Colour c) {
  double best = 0.0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      best = std::max(best, Ink(image.At(static_cast<int>(x) + dx, static_cast<int>(y) + dy), c));
    }
  }
  return best;
}

// The axis mapping, recovered from the tick labels alone: value -> pixel, as a check of the
// renderer against numbers a reader of the chart would use.
struct Axis {
  double v0 = 0, p0 = 0, v1 = 0, p1 = 0;
  double operator()(double v) const { return p0 + (v - v0) / (v1 - v0) * (p1 - p0); }
};

Axis FromTicks(const Chart& chart, const std::string& role) {
  Axis axis;
  int n = 0;
  for (const auto& l : chart.labels) {
    if (l.role != role) continue;
    // x ticks sit on their grid line; y tick baselines 4 px below theirs (chart.cc).
    const double p = role == "xtick" ? l.at.x : l.at.y - 4.0;
    if (n++ == 0) {
      axis.v0 = std::stod(l.text), axis.p0 = p;
    } else {
      axis.v1 = std::stod(l.text), axis.p1 = p;
    }
  }
  EXPECT_GE(n, 2) << role;
  return axis;
}

TrajectoryTable Table(const std::vector<std::string>& names, int rows,
                      double (*f)(int column, double t)) {
  TrajectoryTable table;
  table.names = names;
  table.columns.resize(names.size());
  for (int i = 0; i < rows; ++i) {
    const double t = 5.0 * i / (rows - 1);
    table.columns[0].push_back(t);
    for (std::size_t c = 1; c < names.size(); ++c) {
      table.columns[c].push_back(f(static_cast<int>(c), t));
    }
  }
  return table;
}

TEST(CairoPlotTest, PngHasTheRequestedSizeAndNoAlpha) {
  PlotOptions options;
  options.width = 640;
  options.height = 360;
  options.title = "waves";
  const TrajectoryTable table =
      Table({"t", "q:sin"}, 101, [](int, double t) { return std::sin(3.0 * t); });
  const std::string png = RenderPng(LayOutChart(table, {"q:sin"}, options));
  EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n");
  const Image image(png);
  ASSERT_EQ(image.status(), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(image.width(), 640);
  EXPECT_EQ(image.height(), 360);
  EXPECT_EQ(image.format(), CAIRO_FORMAT_RGB24);
  EXPECT_EQ(Image(RenderPng(LayOutChart(table, {"q:sin"}))).width(), 960);  // the default
}

TEST(CairoPlotTest, DataPointsLieWhereTheAxesPutThem) {
  const TrajectoryTable table =
      Table({"t", "q:sin"}, 201, [](int, double t) { return std::sin(t); });
  const Chart chart = LayOutChart(table, {"q:sin"});
  const Image image(RenderPng(chart));
  ASSERT_EQ(image.status(), CAIRO_STATUS_SUCCESS);
  const Axis x = FromTicks(chart, "xtick"), y = FromTicks(chart, "ytick");
  const Colour c = chart.series[0].colour;
  for (int i = 10; i < 200; i += 15) {
    const double px = x(table.columns[0][i]), py = y(table.columns[1][i]);
    // Some pixel next to the point is (almost) fully inked by the 1.5 px line ...
    EXPECT_GT(InkNear(image, px, py, c), 0.8) << "t = " << table.columns[0][i];
    // ... and well above or below it, in the same column, there is none (the slope of sin t is
    // at most 1 in data units, a few pixels per column here).
    for (int off : {-12, 12}) {
      EXPECT_LT(Ink(image.At(static_cast<int>(px), static_cast<int>(py) + off), c), kNoInk);
    }
  }
}

TEST(CairoPlotTest, AConstantSeriesIsAHorizontalLineAtItsRow) {
  // q:flat = 2.5 while q:ramp = t crosses it at t = 2.5.
  const TrajectoryTable table =
      Table({"t", "q:flat", "q:ramp"}, 51, [](int c, double t) { return c == 1 ? 2.5 : t; });
  const Chart chart = LayOutChart(table, {"q:flat", "q:ramp"});
  const Image image(RenderPng(chart));
  ASSERT_EQ(image.status(), CAIRO_STATUS_SUCCESS);
  const Axis x = FromTicks(chart, "xtick"), y = FromTicks(chart, "ytick");
  const int row = static_cast<int>(y(2.5)), crossing = static_cast<int>(x(2.5));
  const Colour c = chart.series[0].colour;
  int columns = 0;
  for (int col = static_cast<int>(chart.left) + 3; col < chart.right - 3; ++col) {
    if (std::abs(col - crossing) < 6) continue;
    // A 1.5 px line covers at least 3/4 of the pixel row its centre lies in.
    EXPECT_GT(Ink(image.At(col, row), c), 0.7) << col;
    EXPECT_LT(Ink(image.At(col, row - 3), c), kNoInk) << col;
    EXPECT_LT(Ink(image.At(col, row + 3), c), kNoInk) << col;
    ++columns;
  }
  EXPECT_GT(columns, 600);
}

TEST(CairoPlotTest, LabelsAreInkedWhereTheLayoutMeasuredThem) {
  const TrajectoryTable table =
      Table({"t", "q:sin"}, 101, [](int, double t) { return 100.0 * std::sin(t); });
  const Chart chart = LayOutChart(table, {"q:sin"});
  const Image image(RenderPng(chart));
  ASSERT_EQ(image.status(), CAIRO_STATUS_SUCCESS);
  int checked = 0;
  for (const auto& label : chart.labels) {
    if (label.role != "ytick") continue;
    // Right-aligned at its anchor, above the baseline: the ink ends at the anchor and starts no
    // further left than the widest tick label the layout left room for.
    const int ax = static_cast<int>(label.at.x), ay = static_cast<int>(label.at.y);
    int first = -1, last = -1;
    for (int px = 0; px < ax + 8; ++px) {
      for (int py = ay - 10; py < ay; ++py) {
        if (image.At(px, py).r < 128) {
          if (first < 0) first = px;
          last = px;
          break;
        }
      }
    }
    EXPECT_GE(first, 2) << label.text;
    EXPECT_GE(last, ax - 3) << label.text;
    EXPECT_LE(last, ax) << label.text;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(CairoPlotTest, NonFiniteValuesLeaveGapsAndLonePointsAreDots) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  TrajectoryTable table = Table({"t", "q:a", "q:nan"}, 51,
                                [](int c, double t) { return c == 2 ? kNan : 1.0 + 0.0 * t; });
  for (int i = 20; i < 40; ++i) table.columns[1][i] = kNan;
  table.columns[1][30] = 1.0;  // alone between gaps
  PlotOptions options;
  options.title = "bad \xff UTF-8";  // must not stop Cairo drawing what follows
  const Chart chart = LayOutChart(table, {"q:a", "q:nan"}, options);
  EXPECT_TRUE(chart.series[1].runs.empty());
  const Image image(RenderPng(chart));
  ASSERT_EQ(image.status(), CAIRO_STATUS_SUCCESS);
  const Axis x = FromTicks(chart, "xtick"), y = FromTicks(chart, "ytick");
  const Colour a = chart.series[0].colour, nan = chart.series[1].colour;
  const int row = static_cast<int>(y(1.0));
  EXPECT_GT(Ink(image.At(static_cast<int>(x(1.0)), row), a), 0.7);         // drawn
  EXPECT_LT(Ink(image.At(static_cast<int>(x(2.5)) + 6, row), a), kNoInk);  // the gap
  EXPECT_GT(InkNear(image, x(3.0), row, a), 0.4);                          // the dot
  EXPECT_GT(Ink(image.At(static_cast<int>(x(4.5)), row), a), 0.7);         // drawn again
  // The all-NaN series has a legend swatch and nothing in the plot area.
  int nan_ink = 0;
  for (int py = static_cast<int>(chart.top) + 2; py < chart.bottom - 2; ++py) {
    for (int px = static_cast<int>(chart.left) + 2; px < chart.right - 2; ++px) {
      nan_ink += Ink(image.At(px, py), nan) > 0.9;
    }
  }
  EXPECT_EQ(nan_ink, 0);
  const Segment& swatch = chart.series[1].legend_swatch;
  EXPECT_GT(
      Ink(image.At(static_cast<int>((swatch.a.x + swatch.b.x) / 2), static_cast<int>(swatch.a.y)),
          nan),
      0.7);
}

TEST(CairoPlotTest, PlotPngWritesTheFileOrSaysWhyNot) {
  const TrajectoryTable table = Table({"t", "q:a"}, 11, [](int, double t) { return t; });
  const auto path = std::filesystem::temp_directory_path() / "gesim_cairo_plot_test.png";
  PlotPng(table, {"q:a"}, path.string());
  std::ifstream in(path, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(written, RenderPng(LayOutChart(table, {"q:a"})));  // deterministic, and whole
  std::filesystem::remove(path);
  EXPECT_THROW(PlotPng(table, {"q:a"}, "/nonexistent-dir/x.png"), InputError);
  EXPECT_THROW(PlotPng(table, {"q:nope"}, path.string()), ArgumentError);
}

}  // namespace
}  // namespace gesim::output
