#include "gesim/mechanisms/truck.h"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/mechanisms/builder.h"
#include "gesim/mechanisms/geometry.h"

namespace gesim::mechanisms {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr int kMaxAxles = 100000;
// Each axle's Jacobian reduces (wheel heights known) to two 2x2 circle-intersection problems;
// its conditioning is the crossing sine of each (1 at the design position). Refuse motions that
// bring either below this.
constexpr double kMinimumCrossingSine = 0.3;

// Chassis-frame positions of one axle's points (x forward, y left, z up, origin the chassis
// reference point P).
struct AxleDesign {
  Vector3d left, right;            // wheel centres at the design position
  Vector3d arm_left, arm_right;    // trailing-arm pivots
  Vector3d panhard;                // Panhard rod chassis pivot
  Vector3d seat_left, seat_right;  // spring seats
};

}  // namespace

MechanismInfo TruckInfo() {
  MechanismInfo info;
  info.name = "truck";
  info.description =
      "truck with N rigid-axle suspensions under a chassis of prescribed pose; terminal group "
      "chassis + N axle groups (star DAG)";
  info.parameters = {
      {"axles", "3", "number of axles N (>= 1)"},
      {"axle-spacing", "1.5", "distance between neighbouring axles (m)"},
      {"track", "2", "distance between the wheel centres of an axle (m)"},
      {"wheel-radius", "0.5", "height of the wheel centres above the mean road (m)"},
      {"ride-height", "1", "height of the chassis reference point above the mean road (m)"},
      {"arm-length", "0.6", "trailing-arm length; the pivot lies ahead of the wheel centre (m)"},
      {"panhard-height", "0.15",
       "height of the Panhard rod's chassis pivot above the design wheel centre (m)"},
      {"spring-length", "0.3", "design distance from wheel centre to spring seat (m)"},
      {"frequency", "1", "frequency of the chassis motion (Hz)"},
      {"heave", "0.02", "chassis z = ride-height + heave sin(wt) (m)"},
      {"roll", "2", "chassis roll = roll sin(wt) (deg)"},
      {"pitch", "1", "chassis pitch = pitch cos(wt) (deg)"},
      {"road-amplitude", "0.05", "amplitude of the harmonic road profile (m)"},
      {"road-frequency", "1.5", "frequency at which road bumps pass under an axle (Hz)"},
      {"speed", "5", "truck speed: axle i meets the road (i-1) spacing / speed later (m/s)"},
      {"side-phase", "90", "phase of the right wheel track's road relative to the left (deg)"},
  };
  for (const ParameterSpec& spec : TimeParameterSpecs()) info.parameters.push_back(spec);
  return info;
}

model::Model MakeTruck(const Parameters& p) {
  const int axles = p.Integer("axles", 1, kMaxAxles);
  const double spacing = p.Positive("axle-spacing");
  const double track = p.Positive("track");
  const double wheel_radius = p.Positive("wheel-radius");
  const double ride_height = p.Positive("ride-height");
  if (!(ride_height > wheel_radius)) {
    p.Fail("ride-height", "must exceed wheel-radius " + p.Text("wheel-radius"));
  }
  const double arm = p.Positive("arm-length");
  const double panhard_height = p.Number("panhard-height");
  const double spring = p.Positive("spring-length");
  const double omega = 2.0 * kPi * p.Positive("frequency");
  const double heave = p.Number("heave");
  const double roll = p.InRange("roll", -30.0, 30.0) * kDeg;
  const double pitch = p.InRange("pitch", -30.0, 30.0) * kDeg;
  const double road = p.Number("road-amplitude");
  const double road_omega = 2.0 * kPi * p.Positive("road-frequency");
  const double speed = p.Positive("speed");
  const double side_phase = p.Number("side-phase") * kDeg;
  const double t_end = p.TEnd(), t_incr = p.TIncr();

  const model::MotionLaw law_x = ConstantLaw(0.0), law_y = ConstantLaw(0.0);
  const model::MotionLaw law_z = HarmonicLaw(ride_height, heave, omega, 0.0);
  const model::MotionLaw law_roll = HarmonicLaw(0.0, roll, omega, 0.0);
  const model::MotionLaw law_pitch = HarmonicLaw(0.0, pitch, omega, kPi / 2.0);
  const model::MotionLaw law_yaw = ConstantLaw(0.0);

  std::vector<AxleDesign> design(axles);
  std::vector<model::MotionLaw> road_left(axles), road_right(axles);
  const double wheel_z = wheel_radius - ride_height;
  for (int i = 0; i < axles; ++i) {
    const double x = (0.5 * (axles - 1) - i) * spacing;  // axle 1 in front
    AxleDesign& d = design[i];
    d.left = Vector3d(x, 0.5 * track, wheel_z);
    d.right = Vector3d(x, -0.5 * track, wheel_z);
    d.arm_left = d.left + Vector3d(arm, 0.0, 0.0);
    d.arm_right = d.right + Vector3d(arm, 0.0, 0.0);
    d.panhard = Vector3d(x, -0.5 * track, wheel_z + panhard_height);
    d.seat_left = d.left + Vector3d(0.0, 0.0, spring);
    d.seat_right = d.right + Vector3d(0.0, 0.0, spring);
    const double delay_phase = -road_omega * i * spacing / speed;
    road_left[i] = HarmonicLaw(wheel_radius, road, road_omega, delay_phase);
    road_right[i] = HarmonicLaw(wheel_radius, road, road_omega, delay_phase + side_phase);
  }
  const double panhard = (design[0].left - design[0].panhard).norm();

  auto chassis_at = [&](double t, Vector3d* position, Matrix3d* rotation) {
    *position = Vector3d(EvaluateLaw(law_x, t).value, EvaluateLaw(law_y, t).value,
                         EvaluateLaw(law_z, t).value);
    *rotation = Rotation(EvaluateLaw(law_roll, t).value, EvaluateLaw(law_pitch, t).value,
                         EvaluateLaw(law_yaw, t).value);
  };
  // Wheel centres in closed form: with its height known, L lies on two circles (the trailing
  // arm's and the Panhard rod's spheres cut by the plane z = z_L), then R on two circles (the
  // axle beam's sphere about L and its trailing arm's). The branch is the one nearest `hint`.
  auto fail = [&](int i, double t, const std::string& what) {
    const std::string axle = "axle" + std::to_string(i + 1);
    throw ModelError("", 0, axle,
                     "truck: " + axle + " at t = " + FormatNumber(t) + " s: " + what +
                         "; reduce the road amplitude and chassis motion or lengthen the arms");
  };
  auto circle_in_plane = [](const Vector3d& centre, double radius, double z, double* r) {
    const double dz = z - centre.z();
    if (!(std::abs(dz) < radius)) return false;
    *r = std::sqrt(radius * radius - dz * dz);
    return true;
  };
  auto solve_axle = [&](int i, double t, const Vector3d& position, const Matrix3d& rotation,
                        Vector3d* left, Vector3d* right) {
    const AxleDesign& d = design[i];
    const Vector3d arm_left = position + rotation * d.arm_left;
    const Vector3d arm_right = position + rotation * d.arm_right;
    const Vector3d pivot = position + rotation * d.panhard;
    const double zl = EvaluateLaw(road_left[i], t).value;
    const double zr = EvaluateLaw(road_right[i], t).value;
    double r_arm = 0.0, r_panhard = 0.0, r_beam = 0.0, r_arm_right = 0.0;
    if (!circle_in_plane(arm_left, arm, zl, &r_arm) ||
        !circle_in_plane(pivot, panhard, zl, &r_panhard)) {
      fail(i, t, "the left wheel centre cannot reach its road height");
    }
    const CircleIntersection xl =
        IntersectCircles(arm_left.head<2>(), r_arm, pivot.head<2>(), r_panhard);
    if (!xl.ok || xl.crossing_sine < kMinimumCrossingSine) {
      fail(i, t, "the left trailing arm and the Panhard rod come near alignment (singular)");
    }
    const Vector2d hl = left->head<2>();
    const Vector2d l = (xl.left - hl).norm() < (xl.right - hl).norm() ? xl.left : xl.right;
    *left = Vector3d(l.x(), l.y(), zl);
    if (!circle_in_plane(*left, track, zr, &r_beam) ||
        !circle_in_plane(arm_right, arm, zr, &r_arm_right)) {
      fail(i, t, "the right wheel centre cannot reach its road height");
    }
    const CircleIntersection xr =
        IntersectCircles(left->head<2>(), r_beam, arm_right.head<2>(), r_arm_right);
    if (!xr.ok || xr.crossing_sine < kMinimumCrossingSine) {
      fail(i, t, "the axle beam and the right trailing arm come near alignment (singular)");
    }
    const Vector2d hr = right->head<2>();
    const Vector2d r = (xr.left - hr).norm() < (xr.right - hr).norm() ? xr.left : xr.right;
    *right = Vector3d(r.x(), r.y(), zr);
  };

  // Assemble at t = 0 from the design position, then follow the motion step by step to check it.
  Vector3d p0;
  Matrix3d r0;
  chassis_at(0.0, &p0, &r0);
  std::vector<Vector3d> left0(axles), right0(axles);
  for (int i = 0; i < axles; ++i) {
    left0[i] = p0 + r0 * design[i].left;
    right0[i] = p0 + r0 * design[i].right;
    solve_axle(i, 0.0, p0, r0, &left0[i], &right0[i]);
  }
  {
    std::vector<Vector3d> left = left0, right = right0;
    const long steps = std::lround(t_end / t_incr);
    for (long k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) * t_incr;
      Vector3d position;
      Matrix3d rotation;
      chassis_at(t, &position, &rotation);
      for (int i = 0; i < axles; ++i) solve_axle(i, t, position, rotation, &left[i], &right[i]);
    }
  }

  ModelBuilder m("truck", "truck suspension, generated by: " + p.CommandLine(), 3);
  m.UnknownPoint("P", ToCoordinates(p0));
  m.UnknownVector("u", ToCoordinates(r0.col(0)));
  m.UnknownVector("v", ToCoordinates(r0.col(1)));
  m.UnknownVector("w", ToCoordinates(r0.col(2)));
  m.Unit("u_unit", "u");
  m.Unit("v_unit", "v");
  m.Unit("w_unit", "w");
  m.Dot("u_v", VectorOperand("u"), VectorOperand("v"), 0.0);
  m.Dot("u_w", VectorOperand("u"), VectorOperand("w"), 0.0);
  m.Dot("v_w", VectorOperand("v"), VectorOperand("w"), 0.0);
  m.CoordinateDriver("chassis_x", "P", 0, law_x);
  m.CoordinateDriver("chassis_y", "P", 1, law_y);
  m.CoordinateDriver("chassis_z", "P", 2, law_z);
  m.OrientationDriver("chassis_attitude", {"u", "v", "w"}, law_roll, law_pitch, law_yaw);
  m.Group("chassis", {"P", "u", "v", "w"},
          {"u_unit", "v_unit", "w_unit", "u_v", "u_w", "v_w", "chassis_x", "chassis_y", "chassis_z",
           "chassis_attitude"});

  // A chassis-fixed point of an axle: an unknown of the axle group tied to the chassis frame by
  // one linear constraint (X = P + x u + y v + z w).
  auto chassis_point = [&](const std::string& name, const Vector3d& local) {
    m.UnknownPoint(name, ToCoordinates(p0 + r0 * local));
    std::vector<double> coefficients;
    std::vector<model::Operand> terms;
    const char* axes[3] = {"u", "v", "w"};
    for (int k = 0; k < 3; ++k) {
      if (local[k] == 0.0) continue;
      coefficients.push_back(local[k]);
      terms.push_back(VectorOperand(axes[k]));
    }
    m.Linear(name + "_on_chassis", name, "P", coefficients, terms);
  };
  for (int i = 0; i < axles; ++i) {
    const std::string s = std::to_string(i + 1), axle = "axle" + s;
    const std::string L = "L" + s, R = "R" + s, TL = "TL" + s, TR = "TR" + s, H = "H" + s,
                      SL = "SL" + s, SR = "SR" + s;
    m.UnknownPoint(L, ToCoordinates(left0[i]));
    m.UnknownPoint(R, ToCoordinates(right0[i]));
    chassis_point(TL, design[i].arm_left);
    chassis_point(TR, design[i].arm_right);
    chassis_point(H, design[i].panhard);
    chassis_point(SL, design[i].seat_left);
    chassis_point(SR, design[i].seat_right);
    m.CoordinateDriver(L + "_road", L, 2, road_left[i]);
    m.CoordinateDriver(R + "_road", R, 2, road_right[i]);
    m.Distance(axle + "_beam", L, R, track);
    m.Distance(L + "_arm", TL, L, arm);
    m.Distance(R + "_arm", TR, R, arm);
    m.Distance(axle + "_panhard", H, L, panhard);
    m.Group(axle, {L, R, TL, TR, H, SL, SR},
            {TL + "_on_chassis", TR + "_on_chassis", H + "_on_chassis", SL + "_on_chassis",
             SR + "_on_chassis", L + "_road", R + "_road", axle + "_beam", L + "_arm", R + "_arm",
             axle + "_panhard"});
    m.Connect("chassis", axle);
    m.DistanceOutput(axle + "_left_deflection", SL, L);
    m.DistanceOutput(axle + "_right_deflection", SR, R);
  }
  m.Time(t_end, t_incr);
  return m.Finish();
}

}  // namespace gesim::mechanisms
