#include "gesim/mechanisms/stewart.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "gesim/core/error.h"
#include "gesim/mechanisms/builder.h"
#include "gesim/mechanisms/geometry.h"

namespace gesim::mechanisms {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr int kLegs = 6;

struct Geometry {
  std::array<Vector3d, kLegs> base_anchor;      // A_i, world
  std::array<Vector3d, kLegs> base_axis;        // a_i, world: horizontal, tangential
  std::array<Vector3d, kLegs> platform_anchor;  // b_i, platform frame
};

// Base pairs centred at 0, 120, 240 degrees; platform pairs centred at 60, 180, 300 degrees, so
// each base pair splits to two neighbouring platform pairs (the classic 6-6 layout).
Geometry MakeGeometry(double base_radius, double platform_radius, double base_half,
                      double platform_half) {
  Geometry g;
  for (int k = 0; k < 3; ++k) {
    const double centre = 120.0 * kDeg * k;
    const double beta[2] = {centre - base_half, centre + base_half};
    const double gamma[2] = {centre - 60.0 * kDeg + platform_half,
                             centre + 60.0 * kDeg - platform_half};
    for (int j = 0; j < 2; ++j) {
      const int i = 2 * k + j;
      g.base_anchor[i] = base_radius * Vector3d(std::cos(beta[j]), std::sin(beta[j]), 0.0);
      g.base_axis[i] = Vector3d(-std::sin(beta[j]), std::cos(beta[j]), 0.0);
      g.platform_anchor[i] =
          platform_radius * Vector3d(std::cos(gamma[j]), std::sin(gamma[j]), 0.0);
    }
  }
  return g;
}

struct Motion {
  model::MotionLaw x, y, z, roll, pitch, yaw;
};

}  // namespace

MechanismInfo StewartInfo() {
  MechanismInfo info;
  info.name = "stewart";
  info.description =
      "Stewart platform: platform pose prescribed (inverse kinematics) or leg lengths prescribed "
      "(drive = legs, forward kinematics); terminal group + six leg groups";
  info.parameters = {
      {"base-radius", "1", "radius of the base anchor circle (m)"},
      {"platform-radius", "0.6", "radius of the platform anchor circle (m)"},
      {"base-angle", "15", "half-spacing of each base anchor pair (deg, 0 < angle < 60)"},
      {"platform-angle", "15", "half-spacing of each platform anchor pair (deg, 0 < angle < 60)"},
      {"height", "1", "home height of the platform centre above the base plane (m)"},
      {"piston-length", "0.6", "distance from the platform anchor B to the piston point D (m)"},
      {"leg-min", "0.8", "shortest allowed leg A-B (m, > piston-length)"},
      {"leg-max", "1.5", "longest allowed leg A-B (m)"},
      {"drive", "pose", "what is prescribed: pose (platform pose) or legs (leg lengths)"},
      {"frequency", "1", "frequency of every harmonic motion law (Hz)"},
      {"surge", "0.03", "amplitude of x = surge sin(wt) (m; drive = pose)"},
      {"sway", "0.03", "amplitude of y = sway cos(wt) (m; drive = pose)"},
      {"heave", "0.05", "amplitude of z = height + heave sin(wt) (m; drive = pose)"},
      {"roll", "5", "amplitude of roll = roll sin(wt) (deg; drive = pose)"},
      {"pitch", "5", "amplitude of pitch = pitch cos(wt) (deg; drive = pose)"},
      {"yaw", "5", "amplitude of yaw = yaw sin(wt) (deg; drive = pose)"},
      {"leg-amplitude", "0.02",
       "amplitude of leg i = home + amplitude sin((1 + (i-1)/5) wt) (m; drive = legs)"},
  };
  for (const ParameterSpec& spec : TimeParameterSpecs()) info.parameters.push_back(spec);
  return info;
}

model::Model MakeStewart(const Parameters& p) {
  const double base_radius = p.Positive("base-radius");
  const double platform_radius = p.Positive("platform-radius");
  const double base_half = p.Number("base-angle");
  if (!(base_half > 0.0 && base_half < 60.0)) p.Fail("base-angle", "must lie in (0, 60)");
  const double platform_half = p.Number("platform-angle");
  if (!(platform_half > 0.0 && platform_half < 60.0)) {
    p.Fail("platform-angle", "must lie in (0, 60)");
  }
  const double height = p.Positive("height");
  const double piston = p.Positive("piston-length");
  const double leg_min = p.Positive("leg-min");
  if (!(leg_min > piston)) {
    p.Fail("leg-min", "must exceed piston-length " + p.Text("piston-length") +
                          " (the piston point D must stay above the base anchor)");
  }
  const double leg_max = p.Positive("leg-max");
  if (!(leg_max > leg_min)) p.Fail("leg-max", "must exceed leg-min " + p.Text("leg-min"));
  const bool drive_legs = p.Choice("drive", {"pose", "legs"}) == "legs";
  const double omega = 2.0 * kPi * p.Positive("frequency");
  const double t_end = p.TEnd(), t_incr = p.TIncr();

  Motion motion;
  motion.x = HarmonicLaw(0.0, p.Number("surge"), omega, 0.0);
  motion.y = HarmonicLaw(0.0, p.Number("sway"), omega, kPi / 2.0);
  motion.z = HarmonicLaw(height, p.Number("heave"), omega, 0.0);
  motion.roll = HarmonicLaw(0.0, p.InRange("roll", -45.0, 45.0) * kDeg, omega, 0.0);
  motion.pitch = HarmonicLaw(0.0, p.InRange("pitch", -45.0, 45.0) * kDeg, omega, kPi / 2.0);
  motion.yaw = HarmonicLaw(0.0, p.InRange("yaw", -45.0, 45.0) * kDeg, omega, 0.0);
  const double leg_amplitude = p.NonNegative("leg-amplitude");

  const Geometry g =
      MakeGeometry(base_radius, platform_radius, base_half * kDeg, platform_half * kDeg);
  auto pose_at = [&](double t, Vector3d* position, Matrix3d* rotation) {
    if (drive_legs) {
      // Only asked at t = 0: the home pose, where the leg laws start (their sines vanish).
      *position = Vector3d(0.0, 0.0, height);
      *rotation = Matrix3d::Identity();
      return;
    }
    *position = Vector3d(EvaluateLaw(motion.x, t).value, EvaluateLaw(motion.y, t).value,
                         EvaluateLaw(motion.z, t).value);
    *rotation = Rotation(EvaluateLaw(motion.roll, t).value, EvaluateLaw(motion.pitch, t).value,
                         EvaluateLaw(motion.yaw, t).value);
  };

  std::array<double, kLegs> home_length;
  for (int i = 0; i < kLegs; ++i) {
    home_length[i] = (Vector3d(0.0, 0.0, height) + g.platform_anchor[i] - g.base_anchor[i]).norm();
  }
  std::array<model::MotionLaw, kLegs> leg_law;
  for (int i = 0; i < kLegs; ++i) {
    leg_law[i] = HarmonicLaw(home_length[i], leg_amplitude, omega * (1.0 + i / 5.0), 0.0);
  }

  // The prescribed motion must keep every leg within its limits and every universal joint away
  // from its singular position (cylinder axis along the base pin), at every time step.
  const long steps = std::lround(t_end / t_incr);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * t_incr;
    Vector3d position;
    Matrix3d rotation;
    if (!drive_legs) pose_at(t, &position, &rotation);
    for (int i = 0; i < kLegs; ++i) {
      const std::string leg = "leg" + std::to_string(i + 1);
      double length = 0.0;
      if (drive_legs) {
        length = EvaluateLaw(leg_law[i], t).value;
      } else {
        const Vector3d d = position + rotation * g.platform_anchor[i] - g.base_anchor[i];
        length = d.norm();
        if (std::abs(d.normalized().dot(g.base_axis[i])) > 0.95) {
          throw ModelError("", 0, leg,
                           "stewart: " + leg + " at t = " + FormatNumber(t) +
                               " s lies almost along its base pin (universal joint singular); "
                               "reduce the motion amplitudes");
        }
      }
      if (length < leg_min || length > leg_max) {
        throw ModelError("", 0, leg,
                         "stewart: " + leg + " length " + FormatNumber(length) +
                             " m at t = " + FormatNumber(t) + " s leaves [leg-min " +
                             p.Text("leg-min") + " m, leg-max " + p.Text("leg-max") +
                             " m]; reduce the motion amplitudes or widen leg-min/leg-max");
      }
    }
  }

  ModelBuilder b("stewart", "Stewart platform, generated by: " + p.CommandLine(), 3);

  Vector3d p0;
  Matrix3d r0;
  pose_at(0.0, &p0, &r0);
  b.UnknownPoint("P", ToCoordinates(p0));
  b.UnknownVector("u", ToCoordinates(r0.col(0)));
  b.UnknownVector("v", ToCoordinates(r0.col(1)));
  b.UnknownVector("w", ToCoordinates(r0.col(2)));
  const std::vector<std::string> frame_equations = {"u_unit", "v_unit", "w_unit",
                                                    "u_v",    "u_w",    "v_w"};
  b.Unit("u_unit", "u");
  b.Unit("v_unit", "v");
  b.Unit("w_unit", "w");
  b.Dot("u_v", VectorOperand("u"), VectorOperand("v"), 0.0);
  b.Dot("u_w", VectorOperand("u"), VectorOperand("w"), 0.0);
  b.Dot("v_w", VectorOperand("v"), VectorOperand("w"), 0.0);
  if (!drive_legs) {
    b.CoordinateDriver("surge", "P", 0, motion.x);
    b.CoordinateDriver("sway", "P", 1, motion.y);
    b.CoordinateDriver("heave", "P", 2, motion.z);
    b.OrientationDriver("attitude", {"u", "v", "w"}, motion.roll, motion.pitch, motion.yaw);
  }

  if (!drive_legs) {
    // Declared first so the platform is the first group of the file.
    std::vector<std::string> equations = frame_equations;
    equations.insert(equations.end(), {"surge", "sway", "heave", "attitude"});
    b.Group("platform", {"P", "u", "v", "w"}, equations);
  }

  std::vector<std::string> all_unknowns = {"P", "u", "v", "w"};
  std::vector<std::string> all_equations = frame_equations;
  std::vector<std::string> leg_groups;
  for (int i = 0; i < kLegs; ++i) {
    const std::string s = std::to_string(i + 1);
    const std::string A = "A" + s, a = "a" + s, B = "B" + s, D = "D" + s, c = "c" + s, n = "n" + s,
                      m = "m" + s;
    // Closed-form assembly at t = 0: the cylinder axis points from A to B, the cross pin n is
    // perpendicular to both the base pin and the axis, m completes a right-handed frame.
    const Vector3d b0 = p0 + r0 * g.platform_anchor[i];
    const Vector3d c0 = (b0 - g.base_anchor[i]).normalized();
    const Vector3d d0 = b0 - piston * c0;
    const Vector3d n0 = c0.cross(g.base_axis[i]).normalized();
    const Vector3d m0 = c0.cross(n0);

    b.FixedPoint(A, ToCoordinates(g.base_anchor[i]));
    b.FixedVector(a, ToCoordinates(g.base_axis[i]));
    b.UnknownPoint(B, ToCoordinates(b0));
    b.UnknownPoint(D, ToCoordinates(d0));
    b.UnknownVector(c, ToCoordinates(c0));
    b.UnknownVector(n, ToCoordinates(n0));
    b.UnknownVector(m, ToCoordinates(m0));

    std::vector<double> coefficients;
    std::vector<model::Operand> terms;
    const char* axes[3] = {"u", "v", "w"};
    for (int k = 0; k < 3; ++k) {
      if (g.platform_anchor[i][k] == 0.0) continue;  // anchors in the platform plane: no w term
      coefficients.push_back(g.platform_anchor[i][k]);
      terms.push_back(VectorOperand(axes[k]));
    }
    b.Linear(B + "_on_platform", B, "P", coefficients, terms);
    b.Linear(D + "_on_piston", D, B, {-piston}, {VectorOperand(c)});
    b.Unit(c + "_unit", c);
    b.Unit(n + "_unit", n);
    b.Unit(m + "_unit", m);
    b.Dot(c + "_" + n, VectorOperand(c), VectorOperand(n), 0.0);
    b.Dot(c + "_" + m, VectorOperand(c), VectorOperand(m), 0.0);
    b.Dot(n + "_" + m, VectorOperand(n), VectorOperand(m), 0.0);
    b.Dot("U" + s + "_cross", VectorOperand(n), VectorOperand(a), 0.0);
    b.Dot(D + "_axis_" + n, PointDifference(A, D), VectorOperand(n), 0.0);
    b.Dot(D + "_axis_" + m, PointDifference(A, D), VectorOperand(m), 0.0);
    std::vector<std::string> unknowns = {B, D, c, n, m};
    std::vector<std::string> equations = {B + "_on_platform", D + "_on_piston", c + "_unit",
                                          n + "_unit",        m + "_unit",      c + "_" + n,
                                          c + "_" + m,        n + "_" + m,      "U" + s + "_cross",
                                          D + "_axis_" + n,   D + "_axis_" + m};
    if (drive_legs) {
      b.DistanceDriver("leg" + s + "_drive", A, B, leg_law[i]);
      equations.push_back("leg" + s + "_drive");
      all_unknowns.insert(all_unknowns.end(), unknowns.begin(), unknowns.end());
      all_equations.insert(all_equations.end(), equations.begin(), equations.end());
    } else {
      b.Group("leg" + s, unknowns, equations);
      leg_groups.push_back("leg" + s);
    }
    b.DistanceOutput("leg" + s + "_length", A, B);
  }

  if (drive_legs) {
    b.Group("platform+legs", all_unknowns, all_equations);
  } else {
    for (const std::string& leg : leg_groups) b.Connect("platform", leg);
  }
  b.Time(t_end, t_incr);
  return b.Finish();
}

}  // namespace gesim::mechanisms
