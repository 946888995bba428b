#include "gesim/mechanisms/four_bar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

struct Links {
  double crank = 0.3, coupler = 1.0, rocker = 0.8, ground = 0.9;
};

template <typename T>
struct Pin {
  T x, y, rocker_angle;
};

// The rocker angle from Freudenstein's equation in half-angle form (Norton, Design of
// Machinery, eq. 4.10): theta4 = 2 atan2(-B -/+ sqrt(B^2 - 4AC), 2A); the minus sign is the open
// circuit. A different method from the generator's circle intersection.
template <typename T>
Pin<T> ClosedForm(const Links& l, const T& theta2, bool open) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double k1 = l.ground / l.crank, k2 = l.ground / l.rocker;
  const double k3 =
      (l.crank * l.crank - l.coupler * l.coupler + l.rocker * l.rocker + l.ground * l.ground) /
      (2.0 * l.crank * l.rocker);
  const T c2 = cos(theta2), s2 = sin(theta2);
  const T a = c2 - k1 - k2 * c2 + k3;
  const T b = -2.0 * s2;
  const T c = k1 - (k2 + 1.0) * c2 + k3;
  const T root = sqrt(b * b - 4.0 * a * c);
  const T theta4 = 2.0 * atan2(open ? -b - root : -b + root, 2.0 * a);
  return {l.ground + l.rocker * cos(theta4), l.rocker * sin(theta4), theta4};
}

std::map<std::string, std::string> FourBarParameters(const Links& l, const std::string& assembly) {
  auto text = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  return {{"crank", text(l.crank)},
          {"coupler", text(l.coupler)},
          {"rocker", text(l.rocker)},
          {"ground", text(l.ground)},
          {"assembly", assembly}};
}

// phi(t) as a hyper-dual number, for the law the parameters choose.
using Law = HyperDual (*)(double t);

void ExpectFollowsClosedForm(const Links& links, bool open,
                             std::map<std::string, std::string> parameters, Law phi_of_t) {
  const model::Model m = MakeMechanism("four-bar", parameters);
  const kinematics::System system = kinematics::System::Compile(m);
  kinematics::Simulation sim(system);
  const int cx = system.FindCoordinate("C.x"), cy = system.FindCoordinate("C.y");
  const int bx = system.FindCoordinate("B.x"), by = system.FindCoordinate("B.y");
  ASSERT_GE(cx, 0);
  ASSERT_GE(cy, 0);
  ASSERT_EQ(system.output_count(), 3);
  ASSERT_EQ(system.output_name(0), "rocker_angle");
  std::vector<double> out(3), rate(3), acc(3);
  kinematics::StepStatus status = sim.Initialise();
  ASSERT_TRUE(status.ok()) << status.Describe(system);
  for (int k = 0; k <= sim.step_count(); ++k) {
    if (k > 0) {
      status = sim.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
    }
    const double t = sim.time();
    const Pin<HyperDual> c = ClosedForm(links, phi_of_t(t), open);
    const auto q = sim.positions();
    const auto v = sim.velocities();
    const auto a = sim.accelerations();
    ASSERT_NEAR(q[cx], c.x.value(), 1e-10) << "t = " << t;
    ASSERT_NEAR(q[cy], c.y.value(), 1e-10) << "t = " << t;
    ASSERT_NEAR(v[cx], c.x.first(), 1e-9 * (1.0 + std::abs(c.x.first()))) << "t = " << t;
    ASSERT_NEAR(v[cy], c.y.first(), 1e-9 * (1.0 + std::abs(c.y.first()))) << "t = " << t;
    ASSERT_NEAR(a[cx], c.x.second(), 1e-9 * (1.0 + std::abs(c.x.second()))) << "t = " << t;
    ASSERT_NEAR(a[cy], c.y.second(), 1e-9 * (1.0 + std::abs(c.y.second()))) << "t = " << t;
    // The branch, by its documented definition: open = C left of the directed line B -> D.
    const double cross = (links.ground - q[bx]) * (q[cy] - q[by]) - (0.0 - q[by]) * (q[cx] - q[bx]);
    ASSERT_EQ(cross > 0.0, open) << "t = " << t;
    sim.EvaluateOutputs(out, rate, acc);
    ASSERT_NEAR(std::remainder(out[0] - c.rocker_angle.value(), 2.0 * kPi), 0.0, 1e-10);
    ASSERT_NEAR(rate[0], c.rocker_angle.first(), 1e-9 * (1.0 + std::abs(rate[0])));
    ASSERT_NEAR(acc[0], c.rocker_angle.second(), 1e-9 * (1.0 + std::abs(acc[0])));
    ASSERT_NEAR(out[1], c.x.value(), 1e-10);
    ASSERT_NEAR(out[2], c.y.value(), 1e-10);
  }
}

HyperDual DefaultCrank(double t) {  // crank-angle 0, 1 rev/s
  return 2.0 * kPi * HyperDual::Variable(t);
}

TEST(FourBar, OpenAssemblyFollowsTheClosedForm) {
  ExpectFollowsClosedForm(Links{}, true, FourBarParameters(Links{}, "open"), DefaultCrank);
}

TEST(FourBar, CrossedAssemblyFollowsTheClosedForm) {
  ExpectFollowsClosedForm(Links{}, false, FourBarParameters(Links{}, "crossed"), DefaultCrank);
}

TEST(FourBar, HarmonicCrankOtherLinksFollowsTheClosedForm) {
  const Links links{0.2, 0.7, 0.6, 0.8};  // Grashof: 0.2 + 0.8 < 0.7 + 0.6
  auto p = FourBarParameters(links, "crossed");
  p["crank-law"] = "harmonic";
  p["crank-angle"] = "30";
  p["crank-amplitude"] = "100";
  p["crank-frequency"] = "2";
  p["t-end"] = "0.5";
  ExpectFollowsClosedForm(links, false, p, [](double t) {
    return (30.0 + 100.0 * sin(4.0 * kPi * HyperDual::Variable(t))) * (kPi / 180.0);
  });
}

TEST(FourBar, IsTwoGroupsCrankThenDyad) {
  const kinematics::System system = kinematics::System::Compile(MakeMechanism("four-bar"));
  ASSERT_EQ(system.dimension(), 2);
  ASSERT_EQ(system.groups().size(), 2u);
  EXPECT_EQ(system.groups()[0].name, "crank");
  EXPECT_EQ(system.groups()[0].unknowns.size(), 2u);
  EXPECT_TRUE(system.groups()[0].terminal);
  EXPECT_EQ(system.groups()[1].name, "dyad");
  EXPECT_EQ(system.groups()[1].unknowns.size(), 2u);
  EXPECT_EQ(system.groups()[1].predecessors, std::vector<int>{0});
  EXPECT_EQ(system.settings().t_end.value, 1.0);
  EXPECT_EQ(system.settings().t_incr.value, 1e-3);
}

TEST(FourBar, RefusesLinksThatCannotCloseOrLockDuringTheMotion) {
  // A non-Grashof linkage (0.3 + 1.0 > 0.35 + 0.9) cannot turn its crank fully.
  try {
    MakeMechanism("four-bar", {{"rocker", "0.35"}});
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.element(), "dyad");
    EXPECT_NE(std::string(e.what()).find("Grashof"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeMechanism("four-bar", {{"assembly", "left"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("four-bar", {{"crank", "-0.3"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("four-bar", {{"crank-law", "cubic"}}), ArgumentError);
}

}  // namespace
}  // namespace gesim::mechanisms
