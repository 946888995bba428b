#include "gesim/output/raster_canvas.h"

#include <algorithm>
#include <cmath>

#include "gesim/output/font_atlas.h"

namespace gesim::output {

Canvas::Canvas(int width, int height, Colour background)
    : width_(std::max(1, width)),
      height_(std::max(1, height)),
      rgb_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3),
      coverage_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0.0f) {
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Colour Canvas::At(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Canvas::Blend(int x, int y, Colour colour, double alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || !(alpha > 0.0)) return;
  alpha = std::min(alpha, 1.0);
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                         static_cast<std::size_t>(x)) *
                        3;
  const auto mix = [alpha](std::uint8_t under, std::uint8_t over) {
    return static_cast<std::uint8_t>(std::lround(under + (over - under) * alpha));
  };
  rgb_[i] = mix(rgb_[i], colour.r);
  rgb_[i + 1] = mix(rgb_[i + 1], colour.g);
  rgb_[i + 2] = mix(rgb_[i + 2], colour.b);
}

void Canvas::StrokePolyline(std::span<const Point2> points, Colour colour, double line_width,
                            const std::vector<double>& dash, const ClipRect* clip) {
  if (points.empty()) return;
  const double half = line_width / 2.0;
  double period = 0.0;
  for (double d : dash) period += d;
  ClipRect bounds{0.0, 0.0, static_cast<double>(width_), static_cast<double>(height_)};
  if (clip != nullptr) {
    bounds = {std::max(bounds.left, clip->left), std::max(bounds.top, clip->top),
              std::min(bounds.right, clip->right), std::min(bounds.bottom, clip->bottom)};
  }
  int x_min = width_, y_min = height_, x_max = -1, y_max = -1;  // pixels touched
  double along = 0.0;                                           // arc length so far
  const std::size_t segments = points.size() == 1 ? 1 : points.size() - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    const Point2 a = points[s];
    const Point2 b = points.size() == 1 ? points[0] : points[s + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double length2 = dx * dx + dy * dy;
    const double length = std::sqrt(length2);
    const int x0 = std::max(static_cast<int>(std::floor(std::min(a.x, b.x) - half - 1.0)),
                            static_cast<int>(std::floor(bounds.left)));
    const int x1 = std::min(static_cast<int>(std::ceil(std::max(a.x, b.x) + half + 1.0)),
                            static_cast<int>(std::ceil(bounds.right)) - 1);
    const int y0 = std::max(static_cast<int>(std::floor(std::min(a.y, b.y) - half - 1.0)),
                            static_cast<int>(std::floor(bounds.top)));
    const int y1 = std::min(static_cast<int>(std::ceil(std::max(a.y, b.y) + half + 1.0)),
                            static_cast<int>(std::ceil(bounds.bottom)) - 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double cx = x + 0.5, cy = y + 0.5;
        double t = length2 > 0.0 ? ((cx - a.x) * dx + (cy - a.y) * dy) / length2 : 0.0;
        t = std::clamp(t, 0.0, 1.0);
        const double ex = cx - (a.x + t * dx), ey = cy - (a.y + t * dy);
        // Coverage of a pixel by a band of half-width `half`, by its centre's distance.
        double c = std::clamp(half + 0.5 - std::sqrt(ex * ex + ey * ey), 0.0, 1.0);
        if (c <= 0.0) continue;
        if (period > 0.0) {
          double phase = std::fmod(along + t * length, period);
          bool on = true;
          for (double d : dash) {
            if (phase < d) break;
            phase -= d;
            on = !on;
          }
          if (!on) continue;
        }
        float& cell = coverage_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                                static_cast<std::size_t>(x)];
        cell = std::max(cell, static_cast<float>(c));
        x_min = std::min(x_min, x);
        x_max = std::max(x_max, x);
        y_min = std::min(y_min, y);
        y_max = std::max(y_max, y);
      }
    }
    along += length;
  }
  for (int y = y_min; y <= y_max; ++y) {
    for (int x = x_min; x <= x_max; ++x) {
      float& cell = coverage_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                              static_cast<std::size_t>(x)];
      if (cell > 0.0f) Blend(x, y, colour, cell);
      cell = 0.0f;
    }
  }
}

void Canvas::DrawText(const Label& label, Colour colour) {
  const Font& font = SansFont(label.size);
  const int width = font.TextWidth(label.text);
  double start = 0.0;  // offset along the text direction
  if (label.anchor == Label::Anchor::kMiddle) start = -width / 2.0;
  if (label.anchor == Label::Anchor::kEnd) start = -width;
  const int ox = static_cast<int>(std::lround(label.at.x));
  const int oy = static_cast<int>(std::lround(label.at.y));
  int pen = static_cast<int>(std::lround(start));
  for (char c : label.text) {
    const Glyph& g = font.glyph(c);
    for (int gy = 0; gy < g.height; ++gy) {
      for (int gx = 0; gx < g.width; ++gx) {
        const double a = g.At(gx, gy);
        if (a <= 0.0) continue;
        const int u = pen + g.left + gx;  // along the text
        const int v = gy - g.top;         // down from the baseline
        if (label.vertical) {
          Blend(ox + v, oy - u, colour, a);  // rotated 90 degrees counter-clockwise
        } else {
          Blend(ox + u, oy + v, colour, a);
        }
      }
    }
    pen += g.advance;
  }
}

}  // namespace gesim::output
