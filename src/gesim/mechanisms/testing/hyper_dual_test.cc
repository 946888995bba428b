#include "gesim/mechanisms/testing/hyper_dual.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace gesim::mechanisms::testing {
namespace {

TEST(HyperDual, DifferentiatesElementaryFunctionsExactly) {
  const double t = 0.7;
  const HyperDual x = HyperDual::Variable(t);
  // f = t^2 sin(t): f' = 2t sin t + t^2 cos t, f'' = 2 sin t + 4t cos t - t^2 sin t.
  const HyperDual f = x * x * sin(x);
  EXPECT_DOUBLE_EQ(f.value(), t * t * std::sin(t));
  EXPECT_DOUBLE_EQ(f.first(), 2 * t * std::sin(t) + t * t * std::cos(t));
  EXPECT_DOUBLE_EQ(f.second(), 2 * std::sin(t) + 4 * t * std::cos(t) - t * t * std::sin(t));
  // g = sqrt(1 + t^2): g' = t / g, g'' = 1 / g^3.
  const HyperDual g = sqrt(1.0 + x * x);
  const double g0 = std::sqrt(1 + t * t);
  EXPECT_DOUBLE_EQ(g.first(), t / g0);
  EXPECT_DOUBLE_EQ(g.second(), 1 / (g0 * g0 * g0));
  // h = 1 / cos t: h' = sin / cos^2, h'' = (1 + sin^2) / cos^3.
  const HyperDual h = 1.0 / cos(x);
  EXPECT_DOUBLE_EQ(h.first(), std::sin(t) / std::pow(std::cos(t), 2));
  EXPECT_DOUBLE_EQ(h.second(), (1 + std::pow(std::sin(t), 2)) / std::pow(std::cos(t), 3));
}

TEST(HyperDual, Atan2IsTheAngleOfARotatingVectorInEveryQuadrant) {
  // (r cos(w t), r sin(w t)) turns at w: the angle's rate is w, its acceleration 0.
  for (double t : {0.1, 0.9, 1.7, 2.6, -1.2}) {
    const HyperDual x = HyperDual::Variable(t);
    const HyperDual a = atan2(2.0 * sin(1.5 * x), 2.0 * cos(1.5 * x));
    EXPECT_NEAR(std::remainder(a.value() - 1.5 * t, 2 * M_PI), 0.0, 1e-15);
    EXPECT_NEAR(a.first(), 1.5, 1e-15);
    EXPECT_NEAR(a.second(), 0.0, 1e-14);
  }
}

TEST(HyperDual, WorksAsAnEigenScalarForRotations) {
  // R(t) = Rz(t): R' = w^ R with w = (0, 0, 1); applied to ex: d/dt (cos, sin) = (-sin, cos).
  using Vec3 = Eigen::Matrix<HyperDual, 3, 1>;
  const double t = 0.4;
  const auto r =
      Eigen::AngleAxis<HyperDual>(HyperDual::Variable(t), Vec3::UnitZ()).toRotationMatrix();
  const Vec3 x = r * Vec3::UnitX();
  EXPECT_DOUBLE_EQ(x[0].value(), std::cos(t));
  EXPECT_DOUBLE_EQ(x[1].first(), std::cos(t));
  EXPECT_DOUBLE_EQ(x[0].second(), -std::cos(t));
  EXPECT_EQ(x[2].value(), 0.0);
}

}  // namespace
}  // namespace gesim::mechanisms::testing
