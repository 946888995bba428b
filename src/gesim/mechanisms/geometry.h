// Closed-form geometry the generators use to assemble their mechanisms at t = 0 and to check the
// prescribed motion: the intersection of two circles, the orientation matrix of the drivers.
#ifndef GESIM_MECHANISMS_GEOMETRY_H_
#define GESIM_MECHANISMS_GEOMETRY_H_

#include <Eigen/Core>
#include <vector>

namespace gesim::mechanisms {

struct CircleIntersection {
  bool ok = false;        // false when the circles do not meet (or are concentric)
  Eigen::Vector2d left;   // to the left of the directed line centre0 -> centre1
  Eigen::Vector2d right;  // to the right
  // |sin| of the angle between the two radii at an intersection point: 0 when the circles are
  // tangent (the two-distance Jacobian is singular there), 1 when they cross at right angles.
  double crossing_sine = 0.0;
};

CircleIntersection IntersectCircles(const Eigen::Vector2d& centre0, double radius0,
                                    const Eigen::Vector2d& centre1, double radius1);

// R = Rz(yaw) Ry(pitch) Rx(roll), as the orientation driver defines it (angles in radians).
Eigen::Matrix3d Rotation(double roll, double pitch, double yaw);

// The coordinates of a point or vector, as a model element's `at` or `fixed` list.
std::vector<double> ToCoordinates(const Eigen::Vector3d& v);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_GEOMETRY_H_
