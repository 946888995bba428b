#include "gesim/mechanisms/geometry.h"

#include <cmath>

namespace gesim::mechanisms {

CircleIntersection IntersectCircles(const Eigen::Vector2d& centre0, double radius0,
                                    const Eigen::Vector2d& centre1, double radius1) {
  CircleIntersection out;
  const Eigen::Vector2d d = centre1 - centre0;
  const double distance = d.norm();
  if (!(distance > 0.0)) return out;
  // Along the centre line from centre0, then across it.
  const double along =
      (radius0 * radius0 - radius1 * radius1 + distance * distance) / (2.0 * distance);
  const double across_squared = radius0 * radius0 - along * along;
  if (!(across_squared > 0.0)) return out;
  const double across = std::sqrt(across_squared);
  const Eigen::Vector2d e = d / distance;
  const Eigen::Vector2d e_left(-e.y(), e.x());
  out.ok = true;
  out.left = centre0 + along * e + across * e_left;
  out.right = centre0 + along * e - across * e_left;
  // The radii from the two centres to `left` span a triangle of base `distance` and height
  // `across`: |r0 x r1| = distance * across.
  out.crossing_sine = distance * across / (radius0 * radius1);
  return out;
}

Eigen::Matrix3d Rotation(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return rz * ry * rx;
}

std::vector<double> ToCoordinates(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace gesim::mechanisms
