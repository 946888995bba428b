#include "gesim/output/raster_canvas.h"

#include <gtest/gtest.h>

namespace gesim::output {
namespace {

constexpr Colour kWhite{255, 255, 255};
constexpr Colour kRed{255, 0, 0};

bool IsWhite(Colour c) { return c.r == 255 && c.g == 255 && c.b == 255; }

TEST(RasterCanvasTest, BlendsTowardsTheColour) {
  Canvas canvas(4, 3, kWhite);
  EXPECT_TRUE(IsWhite(canvas.At(3, 2)));
  canvas.Blend(1, 1, Colour{0, 0, 0}, 0.5);
  EXPECT_EQ(canvas.At(1, 1).r, 128);
  canvas.Blend(1, 1, Colour{0, 0, 0}, 1.0);
  EXPECT_EQ(canvas.At(1, 1).g, 0);
  canvas.Blend(-1, 7, kRed, 1.0);  // outside: ignored
  EXPECT_EQ(canvas.rgb().size(), 4u * 3u * 3u);
}

TEST(RasterCanvasTest, HorizontalLineCoversItsWidth) {
  Canvas canvas(20, 10, kWhite);
  const Point2 line[] = {{2.0, 5.0}, {18.0, 5.0}};  // y = 5 is the edge between rows 4 and 5
  canvas.StrokePolyline(line, kRed, 2.0);
  for (int x = 3; x < 17; ++x) {
    EXPECT_EQ(canvas.At(x, 4).g, 0) << x;  // rows 4 and 5 are fully covered
    EXPECT_EQ(canvas.At(x, 5).g, 0) << x;
    EXPECT_TRUE(IsWhite(canvas.At(x, 2))) << x;
    EXPECT_TRUE(IsWhite(canvas.At(x, 7))) << x;
  }
  EXPECT_TRUE(IsWhite(canvas.At(0, 5)));  // before the start
}

TEST(RasterCanvasTest, JointsAreNotDarkerThanTheLine) {
  // A half-transparent look: compare a two-segment line with a one-segment line, pixel by pixel.
  Canvas one(30, 10, kWhite), two(30, 10, kWhite);
  const Point2 a[] = {{2.0, 5.3}, {28.0, 5.3}};
  const Point2 b[] = {{2.0, 5.3}, {15.0, 5.3}, {28.0, 5.3}};
  one.StrokePolyline(a, kRed, 1.5);
  two.StrokePolyline(b, kRed, 1.5);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 30; ++x) EXPECT_EQ(one.At(x, y).g, two.At(x, y).g) << x << "," << y;
  }
}

TEST(RasterCanvasTest, ClipKeepsPixelsInside) {
  Canvas canvas(20, 20, kWhite);
  const Point2 diagonal[] = {{0.0, 0.0}, {20.0, 20.0}};
  const ClipRect clip{5.0, 5.0, 15.0, 15.0};
  canvas.StrokePolyline(diagonal, kRed, 2.0, {}, &clip);
  EXPECT_TRUE(IsWhite(canvas.At(2, 2)));
  EXPECT_TRUE(IsWhite(canvas.At(17, 17)));
  EXPECT_EQ(canvas.At(10, 10).g, 0);
}

TEST(RasterCanvasTest, DashesAlternate) {
  Canvas canvas(40, 6, kWhite);
  const Point2 line[] = {{0.0, 3.0}, {40.0, 3.0}};
  canvas.StrokePolyline(line, kRed, 2.0, {6.0, 4.0});
  // On for [0, 6), off for [6, 10), on again from 10: pixel centres decide.
  EXPECT_EQ(canvas.At(2, 2).g, 0);
  EXPECT_TRUE(IsWhite(canvas.At(8, 2)));
  EXPECT_EQ(canvas.At(12, 2).g, 0);
  EXPECT_TRUE(IsWhite(canvas.At(18, 2)));
}

TEST(RasterCanvasTest, TextLandsAtItsAnchor) {
  auto ink_columns = [](const Canvas& c, int& first, int& last) {
    first = c.width();
    last = -1;
    for (int y = 0; y < c.height(); ++y) {
      for (int x = 0; x < c.width(); ++x) {
        if (!IsWhite(c.At(x, y))) {
          first = std::min(first, x);
          last = std::max(last, x);
        }
      }
    }
  };
  int first = 0, last = 0;
  Canvas start(100, 30, kWhite);
  start.DrawText({"0.25", "t", {50.0, 20.0}, Label::Anchor::kStart, 12.0, false}, Colour{});
  ink_columns(start, first, last);
  EXPECT_GE(first, 50);
  EXPECT_LE(first, 52);
  EXPECT_GT(last, 60);
  Canvas end(100, 30, kWhite);
  end.DrawText({"0.25", "t", {50.0, 20.0}, Label::Anchor::kEnd, 12.0, false}, Colour{});
  ink_columns(end, first, last);
  EXPECT_LE(last, 50);
  EXPECT_LT(first, 40);
  // Nothing below the baseline for digits and '.', something above it.
  for (int x = 0; x < 100; ++x) EXPECT_TRUE(IsWhite(end.At(x, 21))) << x;
}

TEST(RasterCanvasTest, VerticalTextRunsUpwards) {
  Canvas canvas(30, 100, kWhite);
  canvas.DrawText({"time", "y", {20.0, 80.0}, Label::Anchor::kStart, 12.0, true}, Colour{});
  int top = 100, bottom = -1, left = 30, right = -1;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 30; ++x) {
      if (IsWhite(canvas.At(x, y))) continue;
      top = std::min(top, y);
      bottom = std::max(bottom, y);
      left = std::min(left, x);
      right = std::max(right, x);
    }
  }
  EXPECT_LE(bottom, 80);  // starts at the anchor and goes up
  EXPECT_LT(top, 65);
  EXPECT_LE(right, 20);  // the glyphs' tops point left
  EXPECT_GT(right - left, 4);
}

}  // namespace
}  // namespace gesim::output
