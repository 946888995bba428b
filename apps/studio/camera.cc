#include "camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gesim::studio {
namespace {

double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

Vec3 Camera::Right() const { return {std::cos(azimuth), std::sin(azimuth), 0.0}; }

Vec3 Camera::Toward() const {
  const double c = std::cos(elevation);
  return {std::sin(azimuth) * c, -std::cos(azimuth) * c, std::sin(elevation)};
}

// Toward x Right: z at elevation 0, the rotated y from the top.
Vec3 Camera::Up() const { return Cross(Toward(), Right()); }

Projected Camera::Project(const Vec3& p) const {
  const Vec3 d = {p[0] - target[0], p[1] - target[1], p[2] - target[2]};
  return {0.5 * width + scale * Dot(d, Right()), 0.5 * height - scale * Dot(d, Up()),
          Dot(d, Toward())};
}

void Camera::SetView(StandardView view) {
  constexpr double kPi = std::numbers::pi;
  switch (view) {
    case StandardView::kFront:
      azimuth = 0.0;
      elevation = 0.0;
      break;
    case StandardView::kTop:
      azimuth = 0.0;
      elevation = kPi / 2;
      break;
    case StandardView::kSide:
      azimuth = kPi / 2;
      elevation = 0.0;
      break;
    case StandardView::kIso:
      azimuth = kPi / 4;
      elevation = std::atan(1.0 / std::sqrt(2.0));
      break;
  }
}

void Camera::Orbit(double d_azimuth, double d_elevation) {
  azimuth = std::remainder(azimuth + d_azimuth, 2 * std::numbers::pi);
  elevation = std::clamp(elevation + d_elevation, -std::numbers::pi / 2, std::numbers::pi / 2);
}

void Camera::Pan(double dx, double dy) {
  const Vec3 r = Right(), u = Up();
  for (int k = 0; k < 3; ++k) target[k] -= (dx * r[k] - dy * u[k]) / scale;
}

void Camera::Zoom(double factor, double px, double py) {
  if (!(factor > 0.0)) return;
  // The model offset of (px, py) from the centre shrinks by `factor`: move the target towards it.
  const double ox = (px - 0.5 * width) / scale, oy = (0.5 * height - py) / scale;
  const Vec3 r = Right(), u = Up();
  const double keep = 1.0 - 1.0 / factor;
  for (int k = 0; k < 3; ++k) target[k] += keep * (ox * r[k] + oy * u[k]);
  scale *= factor;
}

void Camera::Fit(const Vec3& lo, const Vec3& hi, double margin) {
  for (int k = 0; k < 3; ++k) target[k] = 0.5 * (lo[k] + hi[k]);
  const Vec3 r = Right(), u = Up();
  double half_x = 0.0, half_y = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 c = {(corner & 1 ? hi[0] : lo[0]) - target[0],
                    (corner & 2 ? hi[1] : lo[1]) - target[1],
                    (corner & 4 ? hi[2] : lo[2]) - target[2]};
    half_x = std::max(half_x, std::abs(Dot(c, r)));
    half_y = std::max(half_y, std::abs(Dot(c, u)));
  }
  const double room_x = std::max(1.0, 0.5 * width - margin);
  const double room_y = std::max(1.0, 0.5 * height - margin);
  double s = 0.0;
  if (half_x > 0.0) s = room_x / half_x;
  if (half_y > 0.0) s = s > 0.0 ? std::min(s, room_y / half_y) : room_y / half_y;
  if (s > 0.0 && std::isfinite(s)) scale = s;
}

void Camera::FitPoints(const std::vector<Vec3>& points, double margin) {
  if (points.empty()) return;
  const Vec3 r = Right(), u = Up(), t = Toward();
  double lo_r = Dot(points.front(), r), hi_r = lo_r;
  double lo_u = Dot(points.front(), u), hi_u = lo_u;
  double depth = 0.0;
  for (const Vec3& p : points) {
    lo_r = std::min(lo_r, Dot(p, r));
    hi_r = std::max(hi_r, Dot(p, r));
    lo_u = std::min(lo_u, Dot(p, u));
    hi_u = std::max(hi_u, Dot(p, u));
    depth += Dot(p, t) / static_cast<double>(points.size());
  }
  // The target: the middle of the points' extent on the screen (its depth does not matter).
  const double mid_r = 0.5 * (lo_r + hi_r), mid_u = 0.5 * (lo_u + hi_u);
  for (int k = 0; k < 3; ++k) target[k] = mid_r * r[k] + mid_u * u[k] + depth * t[k];
  const double half_x = 0.5 * (hi_r - lo_r), half_y = 0.5 * (hi_u - lo_u);
  const double room_x = std::max(1.0, 0.5 * width - margin);
  const double room_y = std::max(1.0, 0.5 * height - margin);
  double s = 0.0;
  if (half_x > 0.0) s = room_x / half_x;
  if (half_y > 0.0) s = s > 0.0 ? std::min(s, room_y / half_y) : room_y / half_y;
  if (s > 0.0 && std::isfinite(s)) scale = s;
}

}  // namespace gesim::studio
