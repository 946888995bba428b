#include "gesim/mechanisms/stewart.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/testing/hyper_dual.h"

namespace gesim::mechanisms {
namespace {

using testing::HyperDual;
using Vec3 = Eigen::Matrix<HyperDual, 3, 1>;
using Mat3 = Eigen::Matrix<HyperDual, 3, 3>;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The documented geometry and motion (docs/mechanisms.md), re-derived here.
struct Spec {
  double base_radius = 1.0, platform_radius = 0.6, base_angle = 15, platform_angle = 15;
  double height = 1.0, frequency = 1.0;
  double surge = 0.03, sway = 0.03, heave = 0.05, roll = 5, pitch = 5, yaw = 5;
  double leg_amplitude = 0.02;
};

struct Anchors {
  std::array<Eigen::Vector3d, 6> base, platform;
};

// Base pairs centred at 0, 120, 240 deg; platform pairs at 60, 180, 300 deg; leg 2k+1 joins
// the base anchor at 120k - base_angle to the platform anchor at 120k - 60 + platform_angle, leg
// 2k+2 the base anchor at 120k + base_angle to the platform anchor at 120k + 60 - platform_angle.
Anchors MakeAnchors(const Spec& s) {
  Anchors a;
  for (int i = 0; i < 6; ++i) {
    const int k = i / 2;
    const double sign = i % 2 == 0 ? -1.0 : 1.0;
    const double beta = (120.0 * k + sign * s.base_angle) * kDeg;
    const double gamma = (120.0 * k + sign * (60.0 - s.platform_angle)) * kDeg;
    a.base[i] = s.base_radius * Eigen::Vector3d(std::cos(beta), std::sin(beta), 0.0);
    a.platform[i] = s.platform_radius * Eigen::Vector3d(std::cos(gamma), std::sin(gamma), 0.0);
  }
  return a;
}

// p(t) and R(t) = Rz(yaw) Ry(pitch) Rx(roll) on hyper-dual time.
void Pose(const Spec& s, double t, Vec3* p, Mat3* r) {
  const HyperDual w = 2.0 * kPi * s.frequency * HyperDual::Variable(t);
  *p = Vec3(s.surge * sin(w), s.sway * cos(w), s.height + s.heave * sin(w));
  const HyperDual roll = s.roll * kDeg * sin(w), pitch = s.pitch * kDeg * cos(w),
                  yaw = s.yaw * kDeg * sin(w);
  *r = Eigen::AngleAxis<HyperDual>(yaw, Vec3::UnitZ()).toRotationMatrix() *
       Eigen::AngleAxis<HyperDual>(pitch, Vec3::UnitY()).toRotationMatrix() *
       Eigen::AngleAxis<HyperDual>(roll, Vec3::UnitX()).toRotationMatrix();
}

HyperDual Norm(const Vec3& v) { return sqrt(v.dot(v)); }

std::string Text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::map<std::string, std::string> ToParameters(const Spec& s) {
  return {{"base-radius", Text(s.base_radius)},
          {"platform-radius", Text(s.platform_radius)},
          {"base-angle", Text(s.base_angle)},
          {"platform-angle", Text(s.platform_angle)},
          {"height", Text(s.height)},
          {"frequency", Text(s.frequency)},
          {"surge", Text(s.surge)},
          {"sway", Text(s.sway)},
          {"heave", Text(s.heave)},
          {"roll", Text(s.roll)},
          {"pitch", Text(s.pitch)},
          {"yaw", Text(s.yaw)},
          {"leg-amplitude", Text(s.leg_amplitude)}};
}

// Leg length, rate and acceleration from the solver's B_i (A_i fixed).
struct LegKinematics {
  double length, rate, acceleration;
};
LegKinematics FromSolver(const kinematics::Simulation& sim, const std::array<int, 3>& b,
                         const Eigen::Vector3d& a) {
  Eigen::Vector3d d, v, acc;
  for (int k = 0; k < 3; ++k) {
    d[k] = sim.positions()[b[k]] - a[k];
    v[k] = sim.velocities()[b[k]];
    acc[k] = sim.accelerations()[b[k]];
  }
  const double l = d.norm(), rate = d.dot(v) / l;
  return {l, rate, (v.squaredNorm() + d.dot(acc) - rate * rate) / l};
}

void ExpectRelative(double actual, double expected, const std::string& what, double t) {
  // Relative to 1e-9; the floor only matters where a rate or acceleration crosses zero.
  ASSERT_NEAR(actual, expected, std::max(1e-9 * std::abs(expected), 1e-12))
      << what << " at t = " << t;
}

std::array<std::array<int, 3>, 6> LegPoints(const kinematics::System& system) {
  std::array<std::array<int, 3>, 6> b;
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 3; ++k) {
      b[i][k] = system.FindCoordinate("B" + std::to_string(i + 1) + "." + "xyz"[k]);
      EXPECT_GE(b[i][k], 0);
    }
  }
  return b;
}

void ExpectInverseKinematics(const Spec& s, std::map<std::string, std::string> extra) {
  std::map<std::string, std::string> parameters = ToParameters(s);
  parameters.insert(extra.begin(), extra.end());
  const kinematics::System system =
      kinematics::System::Compile(MakeMechanism("stewart", parameters));
  const Anchors anchors = MakeAnchors(s);
  const auto b = LegPoints(system);
  ASSERT_EQ(system.output_count(), 6);
  kinematics::Simulation sim(system);
  kinematics::StepStatus status = sim.Initialise();
  ASSERT_TRUE(status.ok()) << status.Describe(system);
  std::vector<double> out(6), rate(6), acc(6);
  for (int k = 0; k <= sim.step_count(); ++k) {
    if (k > 0) {
      status = sim.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
    }
    const double t = sim.time();
    Vec3 p;
    Mat3 r;
    Pose(s, t, &p, &r);
    sim.EvaluateOutputs(out, rate, acc);
    for (int i = 0; i < 6; ++i) {
      const Vec3 bi = p + r * anchors.platform[i].cast<HyperDual>();
      const HyperDual length = Norm(bi - anchors.base[i].cast<HyperDual>());
      for (int j = 0; j < 3; ++j) {
        ASSERT_NEAR(sim.positions()[b[i][j]], bi[j].value(), 1e-10) << "B" << i + 1 << " t " << t;
      }
      const LegKinematics leg = FromSolver(sim, b[i], anchors.base[i]);
      const std::string name = "leg" + std::to_string(i + 1);
      ExpectRelative(leg.length, length.value(), name + " length", t);
      ExpectRelative(leg.rate, length.first(), name + " rate", t);
      ExpectRelative(leg.acceleration, length.second(), name + " acceleration", t);
      ASSERT_EQ(system.output_name(i), name + "_length");
      ExpectRelative(out[i], length.value(), name + "_length output", t);
      ExpectRelative(rate[i], length.first(), name + "_length output rate", t);
      ExpectRelative(acc[i], length.second(), name + "_length output acceleration", t);
    }
  }
}

TEST(Stewart, LegLengthsFollowThePrescribedPose) { ExpectInverseKinematics(Spec{}, {}); }

TEST(Stewart, OtherGeometryAndMotionFollowThePrescribedPose) {
  Spec s;
  s.base_radius = 1.2;
  s.platform_radius = 0.5;
  s.base_angle = 10;
  s.platform_angle = 25;
  s.height = 1.1;
  s.frequency = 1.5;
  s.surge = -0.04;
  s.sway = 0.02;
  s.heave = 0.08;
  s.roll = 3;
  s.pitch = -6;
  s.yaw = 8;
  ExpectInverseKinematics(s, {{"t-end", "0.5"}, {"t-incr", "0.002"}, {"leg-max", "1.7"}});
}

// Default settings give full double precision whatever the model's units: the platform built in
// millimetres, metres and kilometres (lengths written in metres) follows its closed form to the
// same relative accuracy.
TEST(Stewart, DefaultSettingsAreExactAtEveryScale) {
  for (const double scale : {1e-3, 1.0, 1e3}) {
    SCOPED_TRACE("scale " + Text(scale));
    Spec s;
    s.base_radius *= scale;
    s.platform_radius *= scale;
    s.height *= scale;
    s.surge *= scale;
    s.sway *= scale;
    s.heave *= scale;
    std::map<std::string, std::string> parameters = ToParameters(s);
    parameters["piston-length"] = Text(0.6 * scale);
    parameters["leg-min"] = Text(0.8 * scale);
    parameters["leg-max"] = Text(1.5 * scale);
    parameters["t-end"] = "0.25";
    const kinematics::System system =
        kinematics::System::Compile(MakeMechanism("stewart", parameters));
    const Anchors anchors = MakeAnchors(s);
    const auto b = LegPoints(system);
    kinematics::Simulation sim(system);
    kinematics::StepStatus status = sim.Initialise();
    ASSERT_TRUE(status.ok()) << status.Describe(system);
    // Scales: the base radius; the heave's velocity and acceleration amplitudes.
    const double w = 2.0 * kPi * s.frequency;
    const double position = s.base_radius, velocity = s.heave * w;
    const double acceleration = s.heave * w * w;
    double worst_q = 0.0, worst_v = 0.0, worst_a = 0.0;
    for (int k = 0; k <= sim.step_count(); ++k) {
      if (k > 0) {
        status = sim.Step();
        ASSERT_TRUE(status.ok()) << status.Describe(system);
      }
      Vec3 p;
      Mat3 r;
      Pose(s, sim.time(), &p, &r);
      for (int i = 0; i < 6; ++i) {
        const Vec3 bi = p + r * anchors.platform[i].cast<HyperDual>();
        for (int j = 0; j < 3; ++j) {
          const int c = b[i][j];
          worst_q = std::max(worst_q, std::abs(sim.positions()[c] - bi[j].value()) / position);
          worst_v = std::max(worst_v, std::abs(sim.velocities()[c] - bi[j].first()) / velocity);
          worst_a =
              std::max(worst_a, std::abs(sim.accelerations()[c] - bi[j].second()) / acceleration);
        }
      }
    }
    EXPECT_LE(worst_q, 1e-14);
    EXPECT_LE(worst_v, 1e-12);
    EXPECT_LE(worst_a, 1e-10);
  }
}

TEST(Stewart, DagIsTheTerminalPlatformAndSixIndependentLegs) {
  const kinematics::System system = kinematics::System::Compile(MakeMechanism("stewart"));
  const auto& groups = system.groups();
  ASSERT_EQ(groups.size(), 7u);
  EXPECT_EQ(groups[0].name, "platform");
  EXPECT_TRUE(groups[0].terminal);
  EXPECT_EQ(groups[0].unknowns.size(), 12u);
  EXPECT_EQ(groups[0].equations.size(), 12u);
  for (int i = 1; i <= 6; ++i) {
    EXPECT_EQ(groups[i].name, "leg" + std::to_string(i));
    EXPECT_EQ(groups[i].unknowns.size(), 15u);
    EXPECT_EQ(groups[i].equations.size(), 15u);
    EXPECT_EQ(groups[i].predecessors, std::vector<int>{0});
    EXPECT_EQ(groups[i].level, 1);
  }
  const auto levels = system.levels();
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_EQ(levels[0].size(), 1u);
  EXPECT_EQ(levels[1].size(), 6u);
}

TEST(Stewart, DrivenLegsFormOneCoupledGroupAndFollowTheLegLaws) {
  Spec s;
  s.leg_amplitude = 0.03;
  std::map<std::string, std::string> parameters = ToParameters(s);
  parameters["drive"] = "legs";
  const kinematics::System system =
      kinematics::System::Compile(MakeMechanism("stewart", parameters));
  ASSERT_EQ(system.groups().size(), 1u);
  EXPECT_EQ(system.groups()[0].name, "platform+legs");
  EXPECT_EQ(system.groups()[0].unknowns.size(), 102u);
  EXPECT_EQ(system.groups()[0].equations.size(), 102u);
  const Anchors anchors = MakeAnchors(s);
  const auto b = LegPoints(system);
  std::array<double, 6> home;
  for (int i = 0; i < 6; ++i) {
    home[i] = (Eigen::Vector3d(0, 0, s.height) + anchors.platform[i] - anchors.base[i]).norm();
  }
  kinematics::Simulation sim(system);
  kinematics::StepStatus status = sim.Initialise();
  ASSERT_TRUE(status.ok()) << status.Describe(system);
  for (int k = 0; k <= sim.step_count(); ++k) {
    if (k > 0) {
      status = sim.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
    }
    const double t = sim.time();
    ASSERT_LE(sim.ConstraintResidual(), 1e-10) << "t = " << t;
    for (int i = 0; i < 6; ++i) {
      // leg i (1-based) = home + amplitude sin((1 + (i-1)/5) 2 pi f t)
      const HyperDual law = home[i] + s.leg_amplitude * sin((1.0 + i / 5.0) * 2.0 * kPi *
                                                            s.frequency * HyperDual::Variable(t));
      const LegKinematics leg = FromSolver(sim, b[i], anchors.base[i]);
      const std::string name = "leg" + std::to_string(i + 1);
      ExpectRelative(leg.length, law.value(), name + " length", t);
      ExpectRelative(leg.rate, law.first(), name + " rate", t);
      ExpectRelative(leg.acceleration, law.second(), name + " acceleration", t);
    }
  }
}

// The largest length of each leg over the default run, from the test's own closed form.
std::array<double, 6> LongestLegs(const Spec& s, double t_end, double t_incr) {
  const Anchors anchors = MakeAnchors(s);
  std::array<double, 6> longest{};
  const long steps = std::lround(t_end / t_incr);
  for (long k = 0; k <= steps; ++k) {
    Vec3 p;
    Mat3 r;
    Pose(s, static_cast<double>(k) * t_incr, &p, &r);
    for (int i = 0; i < 6; ++i) {
      const Vec3 d =
          p + r * anchors.platform[i].cast<HyperDual>() - anchors.base[i].cast<HyperDual>();
      longest[i] = std::max(longest[i], Norm(d).value());
    }
  }
  return longest;
}

TEST(Stewart, LegLeavingItsLimitsIsAModelErrorNamingTheLeg) {
  Spec s;
  const std::array<double, 6> longest = LongestLegs(s, 1.0, 1e-3);
  int worst = 0;
  for (int i = 1; i < 6; ++i) {
    if (longest[i] > longest[worst]) worst = i;
  }
  double second = 0.0;
  for (int i = 0; i < 6; ++i) {
    if (i != worst) second = std::max(second, longest[i]);
  }
  ASSERT_GT(longest[worst] - second, 1e-4) << "the default motion should single out one leg";
  // A limit between the longest and the second longest leg: only `worst` violates it.
  const std::string limit = Text(0.5 * (longest[worst] + second));
  const std::string leg = "leg" + std::to_string(worst + 1);
  try {
    MakeMechanism("stewart", {{"leg-max", limit}});
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.element(), leg);
    EXPECT_NE(std::string(e.what()).find(leg + " length"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("leg-max"), std::string::npos) << e.what();
  }
  // A leg that becomes too short.
  EXPECT_THROW(MakeMechanism("stewart", {{"heave", "0.45"}, {"leg-min", "0.7"}}), ModelError);
  // Driven legs: the leg laws themselves are checked.
  EXPECT_THROW(MakeMechanism("stewart", {{"drive", "legs"}, {"leg-amplitude", "0.5"}}), ModelError);
}

TEST(Stewart, RejectsBadParameters) {
  EXPECT_THROW(MakeMechanism("stewart", {{"drive", "joystick"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("stewart", {{"base-angle", "60"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("stewart", {{"piston-length", "0.9"}}), ArgumentError);  // > leg-min
  EXPECT_THROW(MakeMechanism("stewart", {{"leg-max", "0.7"}}), ArgumentError);        // < leg-min
  EXPECT_THROW(MakeMechanism("stewart", {{"height", "0"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("stewart", {{"roll", "nan"}}), ArgumentError);
}

}  // namespace
}  // namespace gesim::mechanisms
