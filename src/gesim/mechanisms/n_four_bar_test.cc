#include "gesim/mechanisms/n_four_bar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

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

struct Chain {
  int n = 10;
  double length = 1.0, spacing = 1.0, angle = 90.0, amplitude = 35.0, frequency = 1.0;
  double t_end = 1.0;
};

std::string Text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Every loop is a parallelogram: B_i = A_i + L (cos phi, sin phi), A_i = (i d, 0), with
// phi = angle + amplitude sin(2 pi f t); velocities and accelerations by hyper-dual numbers.
// `tolerance` bounds the position errors, and the velocity and acceleration errors relative to
// max(1, their largest magnitude).
void ExpectParallelograms(const Chain& c, double tolerance = 1e-9) {
  const model::Model m = MakeMechanism("n-four-bar", {{"n", std::to_string(c.n)},
                                                      {"crank-length", Text(c.length)},
                                                      {"spacing", Text(c.spacing)},
                                                      {"crank-angle", Text(c.angle)},
                                                      {"crank-amplitude", Text(c.amplitude)},
                                                      {"crank-frequency", Text(c.frequency)},
                                                      {"t-end", Text(c.t_end)}});
  const kinematics::System system = kinematics::System::Compile(m);
  // A chain: crank, loop1, ..., loopN, one group per level.
  ASSERT_EQ(system.groups().size(), static_cast<size_t>(c.n + 1));
  ASSERT_EQ(system.levels().size(), static_cast<size_t>(c.n + 1));
  EXPECT_EQ(system.groups()[0].name, "crank");
  EXPECT_EQ(system.groups()[c.n].name, "loop" + std::to_string(c.n));
  EXPECT_EQ(system.groups()[c.n].predecessors, std::vector<int>{c.n - 1});
  std::vector<int> bx(c.n + 1), by(c.n + 1);
  for (int i = 0; i <= c.n; ++i) {
    bx[i] = system.FindCoordinate("B" + std::to_string(i) + ".x");
    by[i] = system.FindCoordinate("B" + std::to_string(i) + ".y");
    ASSERT_GE(bx[i], 0);
    ASSERT_GE(by[i], 0);
  }
  kinematics::Simulation sim(system);
  kinematics::StepStatus status = sim.Initialise();
  ASSERT_TRUE(status.ok()) << status.Describe(system);
  ASSERT_EQ(sim.step_count(), static_cast<int>(std::lround(c.t_end / 1e-3)));
  for (int k = 0; k <= sim.step_count(); ++k) {
    if (k > 0) {
      status = sim.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
    }
    const double t = sim.time();
    const HyperDual phi =
        (c.angle + c.amplitude * sin(2.0 * kPi * c.frequency * HyperDual::Variable(t))) *
        (kPi / 180.0);
    const HyperDual x = c.length * cos(phi), y = c.length * sin(phi);
    const double vtol = tolerance * std::max(1.0, std::hypot(x.first(), y.first()));
    const double atol = tolerance * std::max(1.0, std::hypot(x.second(), y.second()));
    const auto q = sim.positions();
    const auto v = sim.velocities();
    const auto a = sim.accelerations();
    for (int i = 0; i <= c.n; ++i) {
      ASSERT_NEAR(q[bx[i]], c.spacing * i + x.value(), tolerance) << "B" << i << ".x t = " << t;
      ASSERT_NEAR(q[by[i]], y.value(), tolerance) << "B" << i << ".y t = " << t;
      ASSERT_NEAR(v[bx[i]], x.first(), vtol) << "B" << i << ".x velocity t = " << t;
      ASSERT_NEAR(v[by[i]], y.first(), vtol) << "B" << i << ".y velocity t = " << t;
      ASSERT_NEAR(a[bx[i]], x.second(), atol) << "B" << i << ".x acceleration t = " << t;
      ASSERT_NEAR(a[by[i]], y.second(), atol) << "B" << i << ".y acceleration t = " << t;
    }
  }
}

TEST(NFourBar, OneLoopIsAParallelogram) {
  Chain c;
  c.n = 1;
  ExpectParallelograms(c);
}

TEST(NFourBar, TwoLoopsOtherGeometryAreParallelograms) {
  Chain c;
  c.n = 2;
  c.length = 0.7;
  c.spacing = 1.3;
  c.angle = 80;
  c.amplitude = 50;
  c.frequency = 2;
  ExpectParallelograms(c);
}

TEST(NFourBar, FortyLoopsAreParallelograms) {
  Chain c;
  c.n = 40;
  ExpectParallelograms(c);
}

TEST(NFourBar, ThousandLoopsAreParallelograms) {
  Chain c;
  c.n = 1000;
  c.t_end = 0.05;  // 50 steps: the chain's length is the point, not the run's
  // A kilometre from the origin: the distance equations are evaluated as squared differences
  // (x_B - x_A)^2, not as monomials x_B^2 - 2 x_A x_B + x_A^2 whose rounding grows with |x|^2
  // (that lost 3e-9 m by B864). Passes at 1e-12 (1e-15 relative to the chain's length).
  ExpectParallelograms(c, 1e-11);
}

TEST(NFourBar, RefusesMotionsThroughTheSingularPositions) {
  // 90 +/- 85 deg reaches 5 deg, where each parallelogram is nearly flat.
  EXPECT_THROW(MakeMechanism("n-four-bar", {{"crank-amplitude", "85"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("n-four-bar", {{"n", "0"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("n-four-bar", {{"n", "2.5"}}), ArgumentError);
}

}  // namespace
}  // namespace gesim::mechanisms
