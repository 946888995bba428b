#include "gesim/mechanisms/slider_crank.h"

#include <gtest/gtest.h>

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
constexpr double kPi = std::numbers::pi;

struct Slider {
  bool spatial = false;
  double crank = 0.1, rod = 0.35, offset = 0.02, offset_z = 0.05, tilt = 30.0;
};

std::string Text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Piston position x(phi): planar, B = r (cos, sin) and C = (x, e) with |C - B| = l; spatial, B =
// r (cos phi cos tau, sin phi, -cos phi sin tau) (the crank plane normal to (sin tau, 0, cos tau))
// and C = (x, e, ez). The root with C ahead of B.
HyperDual Piston(const Slider& s, const HyperDual& phi) {
  const double tau = s.spatial ? s.tilt * kPi / 180.0 : 0.0;
  const HyperDual bx = s.crank * cos(phi) * std::cos(tau);
  const HyperDual by = s.crank * sin(phi);
  const HyperDual bz = -s.crank * cos(phi) * std::sin(tau);
  const double ez = s.spatial ? s.offset_z : 0.0;
  return bx + sqrt(s.rod * s.rod - (s.offset - by) * (s.offset - by) - (ez - bz) * (ez - bz));
}

void ExpectPistonFollowsClosedForm(const Slider& s, std::map<std::string, std::string> extra,
                                   HyperDual (*phi_of_t)(double)) {
  std::map<std::string, std::string> p = {{"spatial", s.spatial ? "true" : "false"},
                                          {"crank", Text(s.crank)},
                                          {"rod", Text(s.rod)},
                                          {"offset", Text(s.offset)},
                                          {"offset-z", Text(s.offset_z)},
                                          {"tilt", Text(s.tilt)}};
  p.insert(extra.begin(), extra.end());
  const kinematics::System system = kinematics::System::Compile(MakeMechanism("slider-crank", p));
  ASSERT_EQ(system.dimension(), s.spatial ? 3 : 2);
  ASSERT_EQ(system.groups().size(), 2u);
  EXPECT_EQ(system.groups()[1].predecessors, std::vector<int>{0});
  const int cx = system.FindCoordinate("C.x"), cy = system.FindCoordinate("C.y");
  const int cz = system.FindCoordinate("C.z");
  ASSERT_GE(cx, 0);
  ASSERT_EQ(system.output_count(), 1);
  ASSERT_EQ(system.output_name(0), "piston");
  std::vector<double> out(1), rate(1), acc(1);
  kinematics::Simulation sim(system);
  kinematics::StepStatus status = sim.Initialise();
  ASSERT_TRUE(status.ok()) << status.Describe(system);
  for (int k = 0; k <= sim.step_count(); ++k) {
    if (k > 0) {
      status = sim.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
    }
    const double t = sim.time();
    const HyperDual x = Piston(s, phi_of_t(t));
    const auto q = sim.positions();
    const auto v = sim.velocities();
    const auto a = sim.accelerations();
    ASSERT_NEAR(q[cx], x.value(), 1e-9) << "t = " << t;
    ASSERT_NEAR(v[cx], x.first(), 1e-9 * std::max(1.0, std::abs(x.first()))) << "t = " << t;
    ASSERT_NEAR(a[cx], x.second(), 1e-9 * std::max(1.0, std::abs(x.second()))) << "t = " << t;
    ASSERT_NEAR(q[cy], s.offset, 1e-12);
    ASSERT_NEAR(v[cy], 0.0, 1e-12);
    ASSERT_NEAR(a[cy], 0.0, 1e-10);
    if (s.spatial) {
      ASSERT_GE(cz, 0);
      ASSERT_NEAR(q[cz], s.offset_z, 1e-12);
      ASSERT_NEAR(v[cz], 0.0, 1e-12);
      ASSERT_NEAR(a[cz], 0.0, 1e-10);
    }
    sim.EvaluateOutputs(out, rate, acc);
    ASSERT_NEAR(out[0], x.value(), 1e-9);
    ASSERT_NEAR(rate[0], x.first(), 1e-9 * std::max(1.0, std::abs(x.first())));
    ASSERT_NEAR(acc[0], x.second(), 1e-9 * std::max(1.0, std::abs(x.second())));
  }
}

HyperDual OneRevolutionPerSecond(double t) { return 2.0 * kPi * HyperDual::Variable(t); }

TEST(SliderCrank, PlanarPistonFollowsTheClosedForm) {
  ExpectPistonFollowsClosedForm(Slider{}, {}, OneRevolutionPerSecond);
}

TEST(SliderCrank, SpatialPistonFollowsTheClosedForm) {
  Slider s;
  s.spatial = true;
  ExpectPistonFollowsClosedForm(s, {}, OneRevolutionPerSecond);
}

TEST(SliderCrank, SpatialOtherGeometryHarmonicCrankFollowsTheClosedForm) {
  Slider s;
  s.spatial = true;
  s.crank = 0.15;
  s.rod = 0.5;
  s.offset = -0.03;
  s.offset_z = 0.08;
  s.tilt = -45;
  ExpectPistonFollowsClosedForm(s,
                                {{"crank-law", "harmonic"},
                                 {"crank-angle", "20"},
                                 {"crank-amplitude", "70"},
                                 {"crank-frequency", "3"}},
                                [](double t) {
                                  return (20.0 + 70.0 * sin(6.0 * kPi * HyperDual::Variable(t))) *
                                         (kPi / 180.0);
                                });
}

// Default settings give full double precision whatever the model's units: the same spatial
// slider-crank in kilometres, metres and millimetres (lengths written in metres) is exact to the
// same relative accuracy, against the closed form.
TEST(SliderCrank, DefaultSettingsAreExactAtEveryScale) {
  for (const double scale : {1e-3, 1.0, 1e3}) {
    SCOPED_TRACE("scale " + Text(scale));
    Slider s;
    s.spatial = true;
    s.crank *= scale;
    s.rod *= scale;
    s.offset *= scale;
    s.offset_z *= scale;
    const std::map<std::string, std::string> p = {
        {"spatial", "true"},        {"crank", Text(s.crank)},       {"rod", Text(s.rod)},
        {"offset", Text(s.offset)}, {"offset-z", Text(s.offset_z)}, {"tilt", Text(s.tilt)}};
    const kinematics::System system = kinematics::System::Compile(MakeMechanism("slider-crank", p));
    const int cx = system.FindCoordinate("C.x");
    ASSERT_GE(cx, 0);
    kinematics::Simulation sim(system);
    kinematics::StepStatus status = sim.Initialise();
    ASSERT_TRUE(status.ok()) << status.Describe(system);
    // Scales of the piston's position, velocity and acceleration (2 pi rad/s crank).
    const double position = s.rod, velocity = s.crank * 2.0 * kPi;
    const double acceleration = s.crank * 4.0 * kPi * kPi;
    double worst_q = 0.0, worst_v = 0.0, worst_a = 0.0;
    for (int k = 0; k <= sim.step_count(); ++k) {
      if (k > 0) {
        status = sim.Step();
        ASSERT_TRUE(status.ok()) << status.Describe(system);
      }
      const HyperDual x = Piston(s, OneRevolutionPerSecond(sim.time()));
      worst_q = std::max(worst_q, std::abs(sim.positions()[cx] - x.value()) / position);
      worst_v = std::max(worst_v, std::abs(sim.velocities()[cx] - x.first()) / velocity);
      worst_a = std::max(worst_a, std::abs(sim.accelerations()[cx] - x.second()) / acceleration);
    }
    EXPECT_LE(worst_q, 1e-14);
    EXPECT_LE(worst_v, 1e-12);
    EXPECT_LE(worst_a, 1e-10);
  }
}

TEST(SliderCrank, RefusesARodTooShortAndBadValues) {
  try {
    MakeMechanism("slider-crank", {{"rod", "0.11"}});
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.element(), "rod");
  }
  EXPECT_THROW(MakeMechanism("slider-crank", {{"spatial", "maybe"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("slider-crank", {{"tilt", "90"}}), ArgumentError);
}

}  // namespace
}  // namespace gesim::mechanisms
