// An RGB canvas with anti-aliased drawing (thick polylines with dashes and clipping, text from
// the font atlas), for PNG charts. Pixel (i, j) covers [i, i+1) x [j, j+1); y points down.
#ifndef GESIM_OUTPUT_RASTER_CANVAS_H_
#define GESIM_OUTPUT_RASTER_CANVAS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "gesim/output/chart.h"

namespace gesim::output {

struct ClipRect {
  double left, top, right, bottom;
};

class Canvas {
 public:
  Canvas(int width, int height, Colour background);

  int width() const { return width_; }
  int height() const { return height_; }
  Colour At(int x, int y) const;
  std::span<const std::uint8_t> rgb() const { return rgb_; }  // row by row, 3 bytes a pixel

  // Blends `colour` over pixel (x, y) with opacity `alpha` in [0, 1]; outside is ignored.
  void Blend(int x, int y, Colour colour, double alpha);

  // A polyline `line_width` pixels wide. Its coverage is accumulated over all segments before it
  // is blended, so joints are not drawn twice. `dash` alternates on and off lengths along the
  // line; `clip` limits the pixels touched.
  void StrokePolyline(std::span<const Point2> points, Colour colour, double line_width,
                      const std::vector<double>& dash = {}, const ClipRect* clip = nullptr);

  // Text at the label's anchor and baseline, in the atlas font nearest the label's size.
  void DrawText(const Label& label, Colour colour);

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
  std::vector<float> coverage_;  // scratch for StrokePolyline, all zero between calls
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_RASTER_CANVAS_H_
