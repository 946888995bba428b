#include "gesim/mechanisms/geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace gesim::mechanisms {
namespace {

TEST(Geometry, CirclesOfRadiusFiveAboutPointsSixApartMeetAtHeightFour) {
  const CircleIntersection x =
      IntersectCircles(Eigen::Vector2d(0.0, 0.0), 5.0, Eigen::Vector2d(6.0, 0.0), 5.0);
  ASSERT_TRUE(x.ok);
  EXPECT_NEAR(x.left.x(), 3.0, 1e-15);
  EXPECT_NEAR(x.left.y(), 4.0, 1e-15);  // left of the direction +x is +y
  EXPECT_NEAR(x.right.x(), 3.0, 1e-15);
  EXPECT_NEAR(x.right.y(), -4.0, 1e-15);
  // sin of the angle between (3, 4) and (-3, 4): |3*4 + 4*3| / 25.
  EXPECT_NEAR(x.crossing_sine, 24.0 / 25.0, 1e-15);
}

TEST(Geometry, UnequalCirclesMeetOnBoth) {
  const Eigen::Vector2d c0(1.0, 2.0), c1(-0.5, 3.0);
  const CircleIntersection x = IntersectCircles(c0, 1.5, c1, 0.9);
  ASSERT_TRUE(x.ok);
  for (const Eigen::Vector2d& p : {x.left, x.right}) {
    EXPECT_NEAR((p - c0).norm(), 1.5, 1e-14);
    EXPECT_NEAR((p - c1).norm(), 0.9, 1e-14);
  }
  const Eigen::Vector2d d = c1 - c0, l = x.left - c0;
  EXPECT_GT(d.x() * l.y() - d.y() * l.x(), 0.0);
}

TEST(Geometry, DisjointNestedOrConcentricCirclesDoNotMeet) {
  EXPECT_FALSE(IntersectCircles({0, 0}, 1.0, {3, 0}, 1.0).ok);
  EXPECT_FALSE(IntersectCircles({0, 0}, 3.0, {0.5, 0}, 1.0).ok);
  EXPECT_FALSE(IntersectCircles({0, 0}, 1.0, {0, 0}, 1.0).ok);
}

}  // namespace
}  // namespace gesim::mechanisms

namespace gesim::mechanisms {
namespace {

// Rz(yaw) Ry(pitch) Rx(roll) against Eigen's axis-angle rotations, an independent construction.
TEST(RotationTest, ComposesYawPitchRollInThatOrder) {
  const double r = 0.3, p = -0.2, y = 1.1;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LE((Rotation(r, p, y) - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(ToCoordinates(Eigen::Vector3d(1, 2, 3)), (std::vector<double>{1, 2, 3}));
}

}  // namespace
}  // namespace gesim::mechanisms
