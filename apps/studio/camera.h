// The mechanism view's camera: an orthographic projection of the model's space (z up) onto the
// widget's pixels, as a plain value. Orbit turns it about the target, pan moves the target in
// the screen plane, zoom changes the pixels per model unit, Fit frames a bounding box; the
// standard views look along the axes. A planar model is seen from the top (x right, y up).
#ifndef GESIM_APPS_STUDIO_CAMERA_H_
#define GESIM_APPS_STUDIO_CAMERA_H_

#include <array>
#include <vector>

namespace gesim::studio {

using Vec3 = std::array<double, 3>;

// Where a model point lands: pixel x (right), pixel y (down), and depth (larger is nearer the
// viewer, for drawing far things first).
struct Projected {
  double x = 0.0;
  double y = 0.0;
  double depth = 0.0;
};

enum class StandardView {
  kFront,  // looking along +y: x right, z up
  kTop,    // looking down -z: x right, y up
  kSide,   // looking along -x: y right, z up
  kIso,    // from (+x, -y, +z): azimuth 45 degrees, elevation atan(1/sqrt 2)
};

struct Camera {
  double azimuth = 0.0;           // radians about z; 0: the front view
  double elevation = 0.0;         // radians above the xy plane, in [-pi/2, pi/2]
  Vec3 target = {0.0, 0.0, 0.0};  // the model point at the viewport's centre
  double scale = 100.0;           // pixels per model unit
  int width = 640;                // viewport, pixels
  int height = 480;

  // Screen axes in model space: right, up, and towards the viewer.
  Vec3 Right() const;
  Vec3 Up() const;
  Vec3 Toward() const;

  Projected Project(const Vec3& p) const;

  void SetView(StandardView view);
  // Turns the camera by `d_azimuth` and `d_elevation` radians (elevation clamped to +-pi/2).
  void Orbit(double d_azimuth, double d_elevation);
  // Moves the picture by (dx, dy) pixels: the target moves the other way in the screen plane.
  void Pan(double dx, double dy);
  // Multiplies the scale by `factor` (> 0) keeping the model point under pixel (px, py) there.
  void Zoom(double factor, double px, double py);
  // Centres the box [lo, hi] and scales it so that its projection fills the viewport less a
  // margin of `margin` pixels on every side (a point-sized box keeps the scale).
  void Fit(const Vec3& lo, const Vec3& hi, double margin = 20.0);
  // The same for the points themselves (tighter than their box seen at an angle); no points
  // leave the camera as it is.
  void FitPoints(const std::vector<Vec3>& points, double margin = 20.0);
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_CAMERA_H_
