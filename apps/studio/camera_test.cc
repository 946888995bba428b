#include "camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gesim::studio {
namespace {

TEST(CameraTest, AKnownPointProjectsToTheExpectedPixel) {
  Camera c;
  c.width = 200;
  c.height = 100;
  c.scale = 10.0;
  c.target = {1.0, 2.0, 3.0};
  c.SetView(StandardView::kFront);
  // Front: x right, z up, y into the screen. (2, 5, 4) is 1 right of the target and 1 up.
  const Projected p = c.Project({2.0, 5.0, 4.0});
  EXPECT_NEAR(p.x, 110.0, 1e-12);
  EXPECT_NEAR(p.y, 40.0, 1e-12);
  EXPECT_NEAR(p.depth, -3.0, 1e-12);  // 3 further away than the target
  EXPECT_NEAR(c.Project(c.target).x, 100.0, 1e-12);
  EXPECT_NEAR(c.Project(c.target).y, 50.0, 1e-12);
}

void ExpectAxes(const Camera& c, const Vec3& right, const Vec3& up, const Vec3& toward) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.Right()[k], right[k], 1e-12) << k;
    EXPECT_NEAR(c.Up()[k], up[k], 1e-12) << k;
    EXPECT_NEAR(c.Toward()[k], toward[k], 1e-12) << k;
  }
}

TEST(CameraTest, TheStandardViewsLookAlongTheAxes) {
  Camera c;
  c.SetView(StandardView::kFront);
  ExpectAxes(c, {1, 0, 0}, {0, 0, 1}, {0, -1, 0});
  c.SetView(StandardView::kTop);
  ExpectAxes(c, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  c.SetView(StandardView::kSide);
  ExpectAxes(c, {0, 1, 0}, {0, 0, 1}, {1, 0, 0});
  c.SetView(StandardView::kIso);
  // The cube's diagonal (1, -1, 1) points at the viewer, and the three axes look equally long.
  const double s = 1.0 / std::sqrt(3.0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.Toward()[k], (k == 1 ? -s : s), 1e-12);
  c.target = {0, 0, 0};
  const double x = std::hypot(c.Project({1, 0, 0}).x - c.Project({0, 0, 0}).x,
                              c.Project({1, 0, 0}).y - c.Project({0, 0, 0}).y);
  const double z = std::hypot(c.Project({0, 0, 1}).x - c.Project({0, 0, 0}).x,
                              c.Project({0, 0, 1}).y - c.Project({0, 0, 0}).y);
  EXPECT_NEAR(x, z, 1e-9);
  // Every view's screen axes are orthonormal.
  for (StandardView v :
       {StandardView::kFront, StandardView::kTop, StandardView::kSide, StandardView::kIso}) {
    c.SetView(v);
    const Vec3 r = c.Right(), u = c.Up(), t = c.Toward();
    EXPECT_NEAR(r[0] * u[0] + r[1] * u[1] + r[2] * u[2], 0.0, 1e-12);
    EXPECT_NEAR(r[0] * t[0] + r[1] * t[1] + r[2] * t[2], 0.0, 1e-12);
    EXPECT_NEAR(u[0] * u[0] + u[1] * u[1] + u[2] * u[2], 1.0, 1e-12);
  }
}

TEST(CameraTest, FitPutsTheBoundingBoxInsideTheViewport) {
  for (StandardView v :
       {StandardView::kFront, StandardView::kTop, StandardView::kSide, StandardView::kIso}) {
    Camera c;
    c.width = 300;
    c.height = 200;
    c.SetView(v);
    const Vec3 lo = {-1.0, 2.0, 0.0}, hi = {3.0, 2.5, 1.0};
    c.Fit(lo, hi, 10.0);
    double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
    for (int corner = 0; corner < 8; ++corner) {
      const Projected p = c.Project(
          {corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1], corner & 4 ? hi[2] : lo[2]});
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y);
      max_y = std::max(max_y, p.y);
    }
    EXPECT_GE(min_x, 10.0 - 1e-9);
    EXPECT_LE(max_x, 290.0 + 1e-9);
    EXPECT_GE(min_y, 10.0 - 1e-9);
    EXPECT_LE(max_y, 190.0 + 1e-9);
    // Tight along one screen axis, and centred.
    EXPECT_TRUE(std::abs(min_x - 10.0) < 1e-9 || std::abs(min_y - 10.0) < 1e-9);
    EXPECT_NEAR(min_x + max_x, 300.0, 1e-9);
    EXPECT_NEAR(min_y + max_y, 200.0, 1e-9);
  }
}

TEST(CameraTest, FitPointsFramesThePointsTightly) {
  const std::vector<Vec3> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.3, 0.2, 0.9}};
  Camera c;
  c.width = 400;
  c.height = 300;
  c.SetView(StandardView::kIso);
  c.FitPoints(points, 15.0);
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (const Vec3& p : points) {
    const Projected q = c.Project(p);
    min_x = std::min(min_x, q.x);
    max_x = std::max(max_x, q.x);
    min_y = std::min(min_y, q.y);
    max_y = std::max(max_y, q.y);
  }
  EXPECT_GE(min_x, 15.0 - 1e-9);
  EXPECT_LE(max_x, 385.0 + 1e-9);
  EXPECT_GE(min_y, 15.0 - 1e-9);
  EXPECT_LE(max_y, 285.0 + 1e-9);
  EXPECT_NEAR(min_x + max_x, 400.0, 1e-9);  // centred
  EXPECT_NEAR(min_y + max_y, 300.0, 1e-9);
  EXPECT_TRUE(std::abs(min_x - 15.0) < 1e-9 || std::abs(min_y - 15.0) < 1e-9);  // tight
  // Tighter than the box of the same points at this angle.
  Camera box = c;
  box.Fit({0, 0, 0}, {1, 1, 1}, 15.0);
  EXPECT_GT(c.scale, box.scale);
}

TEST(CameraTest, ZoomKeepsThePointUnderTheCursorAndPanMovesThePicture) {
  Camera c;
  c.SetView(StandardView::kIso);
  c.target = {0.5, -0.2, 0.1};
  const Vec3 p = {1.0, 2.0, -1.0};
  const Projected before = c.Project(p);
  c.Zoom(2.5, before.x, before.y);
  EXPECT_NEAR(c.scale, 250.0, 1e-12);
  EXPECT_NEAR(c.Project(p).x, before.x, 1e-9);
  EXPECT_NEAR(c.Project(p).y, before.y, 1e-9);
  const Projected here = c.Project(p);
  c.Pan(15.0, -7.0);
  EXPECT_NEAR(c.Project(p).x, here.x + 15.0, 1e-9);
  EXPECT_NEAR(c.Project(p).y, here.y - 7.0, 1e-9);
  c.Orbit(0.0, 10.0);
  EXPECT_NEAR(c.elevation, std::numbers::pi / 2, 1e-12);  // clamped at the top
}

}  // namespace
}  // namespace gesim::studio
