#include "gesim/kinematics/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gesim/kinematics/test_models.h"
#include "gesim/linalg/dense_lu.h"

namespace gesim::kinematics {
namespace {

using testing::SliderCrank;
using testing::SliderCrankParameters;

struct PistonClosedForm {
  double x, v, a;
};

// x = r cos(phi) + sqrt(l^2 - (r sin(phi) - e)^2) and its first two time derivatives.
PistonClosedForm Piston(double r, double l, double e, double phi, double dphi, double ddphi) {
  const double g = r * std::sin(phi) - e;
  const double g1 = r * std::cos(phi) * dphi;
  const double g2 = -r * std::sin(phi) * dphi * dphi + r * std::cos(phi) * ddphi;
  const double s = std::sqrt(l * l - g * g);
  const double s1 = -g * g1 / s;
  const double s2 = -(g1 * g1 + g * g2 + s1 * s1) / s;
  return {r * std::cos(phi) + s, -r * std::sin(phi) * dphi + s1,
          -r * std::cos(phi) * dphi * dphi - r * std::sin(phi) * ddphi + s2};
}

void ExpectSliderCrankMatchesClosedForm(const SliderCrankParameters& p) {
  const System system = System::Compile(SliderCrank(p));
  Simulation sim(system);
  const int bx = system.FindCoordinate("B.x"), by = system.FindCoordinate("B.y");
  const int cx = system.FindCoordinate("C.x"), cy = system.FindCoordinate("C.y");
  ASSERT_GE(bx, 0);
  ASSERT_GE(cx, 0);
  StepStatus st = sim.Initialise();
  ASSERT_TRUE(st.ok()) << st.Describe(system);
  ASSERT_EQ(sim.step_count(), static_cast<int>(std::lround(p.t_end / p.t_incr)));
  const auto& c = p.phi.coefficients;  // phi = c0 + c1 t + c2 t^2
  std::vector<double> out(3), rate(3), acc(3);
  for (int k = 0; k <= sim.step_count(); ++k) {
    if (k > 0) {
      st = sim.Step();
      ASSERT_TRUE(st.ok()) << st.Describe(system);
    }
    const double t = sim.time();
    ASSERT_NEAR(t, k * p.t_incr, 1e-12);
    const double phi = c[0].value + c[1].value * t + c[2].value * t * t;
    const double dphi = c[1].value + 2 * c[2].value * t;
    const double ddphi = 2 * c[2].value;
    const PistonClosedForm x = Piston(p.r, p.l, p.e, phi, dphi, ddphi);
    const auto q = sim.positions();
    const auto v = sim.velocities();
    const auto a = sim.accelerations();
    ASSERT_NEAR(q[cx], x.x, 1e-10) << "t = " << t;
    ASSERT_NEAR(q[cy], p.e, 1e-10) << "t = " << t;
    ASSERT_NEAR(v[cx], x.v, 1e-9 * (1 + std::abs(x.v))) << "t = " << t;
    ASSERT_NEAR(a[cx], x.a, 1e-9 * (1 + std::abs(x.a))) << "t = " << t;
    ASSERT_NEAR(v[cy], 0.0, 1e-9) << "t = " << t;
    ASSERT_NEAR(a[cy], 0.0, 1e-8) << "t = " << t;
    // The crank: B = r (cos phi, sin phi).
    ASSERT_NEAR(q[bx], p.r * std::cos(phi), 1e-10);
    ASSERT_NEAR(q[by], p.r * std::sin(phi), 1e-10);
    ASSERT_NEAR(v[by], p.r * std::cos(phi) * dphi, 1e-9);
    ASSERT_NEAR(a[bx], -p.r * (std::cos(phi) * dphi * dphi + std::sin(phi) * ddphi), 1e-8);
    ASSERT_LE(sim.ConstraintResidual(), 1e-10);
    // Outputs: piston coordinate, |AC| (C is on y = e), crank angle.
    sim.EvaluateOutputs(out, rate, acc);
    ASSERT_NEAR(out[0], x.x, 1e-10);
    ASSERT_NEAR(rate[0], x.v, 1e-9 * (1 + std::abs(x.v)));
    const double ac = std::hypot(x.x, p.e);
    ASSERT_NEAR(out[1], ac, 1e-10);
    ASSERT_NEAR(rate[1], x.x * x.v / ac, 1e-9 * (1 + std::abs(rate[1])));
    const double ac2 = (x.v * x.v + x.x * x.a - rate[1] * rate[1]) / ac;
    ASSERT_NEAR(acc[1], ac2, 1e-8 * (1 + std::abs(ac2)));
    ASSERT_NEAR(out[2], std::remainder(phi, 2 * M_PI), 1e-10);
    ASSERT_NEAR(rate[2], dphi, 1e-9);
    ASSERT_NEAR(acc[2], ddphi, 1e-8);
  }
  // The predictor makes the step converge in one or two Newton iterations.
  for (const auto& gs : sim.group_stats()) {
    EXPECT_LE(gs.total_iterations, 2L * sim.step_count() + 50);
    EXPECT_EQ(gs.failures, 0);
    EXPECT_LE(gs.max_residual, 1e-10);
  }
}

TEST(Simulation, SliderCrankMatchesClosedForm) { ExpectSliderCrankMatchesClosedForm({}); }

TEST(Simulation, SliderCrankWithoutOffsetMatchesClosedForm) {
  SliderCrankParameters p;
  p.e = 0.0;
  p.r = 0.5;
  p.l = 1.2;
  p.phi = testing::Polynomial({-1.0, 6.0, -2.0});
  p.t_end = 2.0;
  p.t_incr = 2e-3;
  ExpectSliderCrankMatchesClosedForm(p);
}

TEST(Simulation, SliderCrankAutomaticGroupsMatchClosedForm) {
  SliderCrankParameters p;
  p.grouped = false;
  ExpectSliderCrankMatchesClosedForm(p);
}

TEST(Simulation, GlobalGroupGivesTheSameTrajectoryAsGroups) {
  SliderCrankParameters p;
  const System grouped = System::Compile(SliderCrank(p));
  p.grouped = false;
  const System global = System::Compile(testing::OneGroup(SliderCrank(p)));
  ASSERT_EQ(grouped.groups().size(), 2u);
  ASSERT_EQ(global.groups().size(), 1u);
  EXPECT_EQ(global.groups()[0].unknowns.size(), 4u);
  Simulation a(grouped), b(global);
  ASSERT_TRUE(a.Initialise().ok());
  ASSERT_TRUE(b.Initialise().ok());
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(a.Step().ok());
    ASSERT_TRUE(b.Step().ok());
    for (size_t i = 0; i < a.positions().size(); ++i) {
      ASSERT_NEAR(a.positions()[i], b.positions()[i], 1e-11);
      ASSERT_NEAR(a.velocities()[i], b.velocities()[i], 1e-9);
      ASSERT_NEAR(a.accelerations()[i], b.accelerations()[i], 1e-8);
    }
  }
}

// Velocities and accelerations against central differences of the position solutions.
TEST(Simulation, SpatialRatesMatchFiniteDifferencesOfPositions) {
  model::Model m = testing::SpatialBody();
  m.settings.residual_tolerance = 1e-13;
  const double h = 1e-3;
  m.settings.t_incr = h;
  const System system = System::Compile(m);
  ASSERT_EQ(system.groups().size(), 3u);
  EXPECT_EQ(system.groups()[0].unknowns.size(), 12u);
  Simulation sim(system);
  StepStatus st = sim.Initialise();
  ASSERT_TRUE(st.ok()) << st.Describe(system);
  const size_t n = sim.positions().size();
  std::vector<std::vector<double>> q, v, a;
  for (int k = 0; k <= 300; ++k) {
    if (k > 0) {
      st = sim.Step();
      ASSERT_TRUE(st.ok()) << st.Describe(system);
    }
    ASSERT_LE(sim.ConstraintResidual(), 1e-12);
    q.emplace_back(sim.positions().begin(), sim.positions().end());
    v.emplace_back(sim.velocities().begin(), sim.velocities().end());
    a.emplace_back(sim.accelerations().begin(), sim.accelerations().end());
  }
  double max_v = 0.0, max_a = 0.0;
  for (size_t k = 1; k + 1 < q.size(); ++k) {
    for (size_t i = 0; i < n; ++i) {
      const double vd = (q[k + 1][i] - q[k - 1][i]) / (2 * h);
      const double ad = (q[k + 1][i] - 2 * q[k][i] + q[k - 1][i]) / (h * h);
      // Truncation errors h^2 q3/6 and h^2 q4/12, round-off 1e-15 / h^2.
      EXPECT_NEAR(v[k][i], vd, 2e-6) << system.coordinates()[i].name << " step " << k;
      EXPECT_NEAR(a[k][i], ad, 5e-5) << system.coordinates()[i].name << " step " << k;
      max_v = std::max(max_v, std::abs(v[k][i]));
      max_a = std::max(max_a, std::abs(a[k][i]));
    }
  }
  // The motion is not trivial: the comparison has something to compare.
  EXPECT_GT(max_v, 0.1);
  EXPECT_GT(max_a, 0.1);
  // The frame follows R(t) = Rz(yaw) Ry(pitch) Rx(roll): u = R e1, w = R e3, at the last step.
  const double t = sim.time();
  const double roll = 0.05 + 0.1 * std::sin(2.5 * t);
  const double pitch = -0.02 + 0.08 * std::sin(1.7 * t + 0.5);
  const double yaw = 0.1 + 0.3 * t + 0.4 * t * t;
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch),
               cy = std::cos(yaw), sy = std::sin(yaw);
  const double u[3] = {cy * cp, sy * cp, -sp};
  const double w[3] = {cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr};
  const auto p = sim.positions();
  auto at = [&](const std::string& name) { return p[system.FindCoordinate(name)]; };
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const std::string s = axes[k];
    EXPECT_NEAR(at("u." + s), u[k], 1e-12);
    EXPECT_NEAR(at("w." + s), w[k], 1e-12);
    // Q = P + 0.3 u + 0.2 v - 0.1 w.
    EXPECT_NEAR(at("Q." + s),
                at("P." + s) + 0.3 * at("u." + s) + 0.2 * at("v." + s) - 0.1 * at("w." + s), 1e-12);
  }
}

TEST(Simulation, SingularJacobianAtTheDeadPointIsReported) {
  // C on the unit circle with C.x = 1: the two rows (2x, 2y) and (1, 0) are dependent at y = 0.
  const System system =
      System::Compile(testing::CircleDriven(testing::Linear(1.0, 0.0), {1.0, 0.0}, 1.0, 0.01));
  Simulation sim(system);
  const StepStatus st = sim.Initialise();
  EXPECT_EQ(st.failure, StepStatus::Failure::kSingularJacobian);
  EXPECT_EQ(st.group, 0);
  EXPECT_EQ(st.step, 0);
  EXPECT_EQ(st.time, 0.0);
  const std::string text = st.Describe(system);
  EXPECT_NE(text.find("group 'circle'"), std::string::npos) << text;
  EXPECT_NE(text.find("singular"), std::string::npos) << text;
  EXPECT_EQ(sim.group_stats()[0].failures, 1);
}

TEST(Simulation, ADriverThatPullsTheMechanismApartFailsInTheRightGroupAndTime) {
  // Crank r = 1, rod l = 1.5, slider on y = -0.7: the rod cannot reach the slider once
  // sin(phi) + 0.7 > 1.5, i.e. phi = t > asin(0.8) = 0.9273.
  SliderCrankParameters p;
  p.r = 1.0;
  p.l = 1.5;
  p.e = -0.7;
  p.phi = testing::Polynomial({0.0, 1.0, 0.0});
  p.t_end = 1.5;
  p.t_incr = 1e-3;
  const System system = System::Compile(SliderCrank(p));
  Simulation sim(system);
  ASSERT_TRUE(sim.Initialise().ok());
  StepStatus st;
  while (sim.step() < sim.step_count()) {
    st = sim.Step();
    if (!st.ok()) break;
  }
  ASSERT_FALSE(st.ok()) << "the mechanism was never pulled apart";
  EXPECT_TRUE(st.failure == StepStatus::Failure::kNoConvergence ||
              st.failure == StepStatus::Failure::kSingularJacobian)
      << st.Describe(system);
  EXPECT_EQ(system.groups()[st.group].name, "rod");
  EXPECT_GT(st.time, 0.90);
  EXPECT_LE(st.time, std::asin(0.8) + 2e-3);
  EXPECT_EQ(st.step, static_cast<int>(std::lround(st.time / p.t_incr)));
  EXPECT_GT(st.residual, 1e-10);
  const std::string text = st.Describe(system);
  EXPECT_NE(text.find("group 'rod'"), std::string::npos) << text;
}

TEST(Simulation, NoConvergenceWhenThePrescribedCoordinateLeavesTheCircle) {
  // C.x = 0.5 + 2t leaves [-1, 1] after t = 0.25: step 3 (t = 0.3) is the first without solution.
  const System system =
      System::Compile(testing::CircleDriven(testing::Linear(0.5, 2.0), {0.5, 0.9}, 1.0, 0.1));
  Simulation sim(system);
  ASSERT_TRUE(sim.Initialise().ok());
  StepStatus st;
  int failed_at = -1;
  for (int k = 1; k <= 10 && failed_at < 0; ++k) {
    st = sim.Step();
    if (!st.ok()) failed_at = k;
  }
  EXPECT_EQ(failed_at, 3) << st.Describe(system);
  EXPECT_TRUE(st.failure == StepStatus::Failure::kNoConvergence ||
              st.failure == StepStatus::Failure::kSingularJacobian ||
              st.failure == StepStatus::Failure::kNonFinite)
      << st.Describe(system);
  EXPECT_NEAR(st.time, 0.3, 1e-12);
}

TEST(Simulation, BranchFlipThroughTheDeadPointIsDetected) {
  // C.x = cos(t + pi/4) on the unit circle: the smooth solution C = (cos, sin)(t + pi/4) crosses
  // y = 0 at t = 3 pi / 4, where det J = -2 y changes sign: the step after the crossing (t = 2.36)
  // reports it. (It starts away from the dead point: there the Jacobian is singular, and the
  // assembly's velocities and accelerations with it.)
  const System system = System::Compile(testing::CircleDriven(
      testing::Harmonic(0.0, 1.0, 1.0, 3.0 * M_PI / 4.0), {0.7, 0.7}, 4.0, 0.01));
  Simulation sim(system);
  ASSERT_TRUE(sim.Initialise().ok());
  StepStatus st;
  while (sim.step() < sim.step_count()) {
    st = sim.Step();
    if (!st.ok()) break;
  }
  ASSERT_EQ(st.failure, StepStatus::Failure::kBranchFlip) << st.Describe(system);
  EXPECT_NEAR(st.time, 2.36, 1e-9);
  EXPECT_EQ(st.step, 236);
  EXPECT_EQ(st.group, 0);
  // The step still produced the solution on the new branch, and the run can go on.
  EXPECT_NEAR(sim.positions()[system.FindCoordinate("C.y")], std::sin(2.36 + M_PI / 4.0), 1e-10);
  EXPECT_TRUE(sim.Step().ok());
  const std::string text = st.Describe(system);
  EXPECT_NE(text.find("branch"), std::string::npos) << text;
}

TEST(Simulation, StepToleranceAloneDecidesWhenTheResidualToleranceIsZero) {
  SliderCrankParameters p;
  model::Model m = SliderCrank(p);
  m.settings.residual_tolerance = 0.0;
  m.settings.absolute_tolerance = 1e-12;
  m.settings.relative_tolerance = 0.0;
  const System system = System::Compile(m);
  Simulation sim(system);
  ASSERT_TRUE(sim.Initialise().ok());
  const int cx = system.FindCoordinate("C.x");
  for (int k = 0; k < 200; ++k) {
    const StepStatus st = sim.Step();
    ASSERT_TRUE(st.ok()) << st.Describe(system);
    // A residual of exactly 0 is rare, so convergence came from a Newton step below 1e-12,
    // which takes at least one more iteration than the residual test would.
    ASSERT_GE(st.iterations, 1);
    const double t = sim.time();
    const double phi = 0.3 + 2.0 * t + 1.5 * t * t;
    ASSERT_NEAR(sim.positions()[cx], Piston(p.r, p.l, p.e, phi, 0, 0).x, 1e-12);
  }
  for (const auto& gs : sim.group_stats()) EXPECT_LE(gs.last_iterations, 4);
}

TEST(Simulation, ResidualToleranceAloneDecidesWhenTheStepTolerancesAreZero) {
  SliderCrankParameters p;
  model::Model m = SliderCrank(p);
  m.settings.residual_tolerance = 1e-10;
  m.settings.absolute_tolerance = 0.0;
  m.settings.relative_tolerance = 0.0;
  const System system = System::Compile(m);
  Simulation sim(system);
  ASSERT_TRUE(sim.Initialise().ok());
  for (int k = 0; k < 100; ++k) {
    const StepStatus st = sim.Step();
    ASSERT_TRUE(st.ok()) << st.Describe(system);
    ASSERT_LE(st.residual, 1e-10);
  }
}

TEST(Simulation, IterationCountsIncludeFailedSteps) {
  // C.x = 0.5 + 2t leaves the unit circle after t = 0.25: steps 3 on fail, the run goes on.
  const System system =
      System::Compile(testing::CircleDriven(testing::Linear(0.5, 2.0), {0.5, 0.9}, 1.0, 0.1));
  Simulation sim(system);
  StepStatus st = sim.Initialise();
  ASSERT_TRUE(st.ok());
  long sum = st.iterations;
  int failed = 0, failed_iterations = 0;
  for (int k = 1; k <= 6; ++k) {
    st = sim.Step();
    sum += st.iterations;
    if (!st.ok()) {
      ++failed;
      failed_iterations += st.iterations;
    }
  }
  ASSERT_GE(failed, 1);
  ASSERT_GT(failed_iterations, 0);  // else the check below could not tell
  const GroupStats& gs = sim.group_stats()[0];
  EXPECT_EQ(gs.failures, failed);
  EXPECT_EQ(gs.total_iterations, sum);
  EXPECT_EQ(gs.last_iterations, st.iterations);
}

TEST(Simulation, NonFiniteDriverValueIsReported) {
  const System system = System::Compile(
      testing::CircleDriven(testing::Linear(std::nan(""), 0.0), {0.5, 0.8}, 1.0, 0.1));
  Simulation sim(system);
  const StepStatus st = sim.Initialise();
  EXPECT_EQ(st.failure, StepStatus::Failure::kNonFinite) << st.Describe(system);
  EXPECT_EQ(st.group, 0);
  EXPECT_NE(st.Describe(system).find("NaN"), std::string::npos);
}

TEST(Simulation, BeginStepAndSolveGroupByLevelEqualStep) {
  const System system = System::Compile(testing::SpatialBody());
  Simulation a(system), b(system);
  ASSERT_TRUE(a.Initialise().ok());
  ASSERT_TRUE(b.Initialise().ok());
  const auto levels = system.levels();
  ASSERT_EQ(levels.size(), 3u);
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(a.Step().ok());
    b.BeginStep();
    for (const auto& level : levels) {
      // Solved last to first within a level: groups of one level are independent.
      for (auto g = level.rbegin(); g != level.rend(); ++g) ASSERT_TRUE(b.SolveGroup(*g).ok());
    }
    ASSERT_EQ(a.time(), b.time());
    for (size_t i = 0; i < a.positions().size(); ++i) {
      ASSERT_EQ(a.positions()[i], b.positions()[i]);
      ASSERT_EQ(a.accelerations()[i], b.accelerations()[i]);
    }
  }
}

// The timing hook changes nothing numerically, and its call counts follow the Newton
// iterations: per group and step, one factorisation per Phi/J evaluation, one more of those than
// Newton steps only when the residual is exactly zero (no step needed), iterations + 2 solves
// (Newton steps, velocity, acceleration) and 3 more assembly sections than factorisations
// (constant part, the two right-hand sides).
TEST(Simulation, TimedSolveGroupIsBitIdenticalAndCountsTheRoutines) {
  const System system = System::Compile(testing::SpatialBody());
  Simulation a(system), b(system);
  ASSERT_TRUE(a.Initialise().ok());
  ASSERT_TRUE(b.Initialise().ok());
  const auto levels = system.levels();
  std::vector<RoutineTimes> times(system.groups().size());
  std::vector<long> iterations(system.groups().size(), 0);
  constexpr int kSteps = 50;
  for (int k = 0; k < kSteps; ++k) {
    ASSERT_TRUE(a.Step().ok());
    b.BeginStep();
    for (const auto& level : levels) {
      for (int g : level) {
        const StepStatus st = b.SolveGroup(g, &times[g]);
        ASSERT_TRUE(st.ok()) << st.Describe(system);
        iterations[g] += st.iterations;
      }
    }
    for (size_t i = 0; i < a.positions().size(); ++i) {
      ASSERT_EQ(a.positions()[i], b.positions()[i]);
      ASSERT_EQ(a.velocities()[i], b.velocities()[i]);
      ASSERT_EQ(a.accelerations()[i], b.accelerations()[i]);
    }
  }
  for (size_t g = 0; g < times.size(); ++g) {
    const RoutineTimes& t = times[g];
    const auto calls = [&](Routine r) { return t.calls[static_cast<int>(r)]; };
    EXPECT_GE(calls(Routine::kFactorisation), iterations[g]) << g;
    EXPECT_LE(calls(Routine::kFactorisation), iterations[g] + kSteps) << g;
    EXPECT_EQ(calls(Routine::kSolve), iterations[g] + 2 * kSteps) << g;
    EXPECT_EQ(calls(Routine::kAssembly), calls(Routine::kFactorisation) + 3 * kSteps) << g;
    EXPECT_EQ(calls(Routine::kMultiply), 0) << g;
    EXPECT_EQ(calls(Routine::kAdd), 0) << g;
    EXPECT_GT(t.seconds[static_cast<int>(Routine::kFactorisation)], 0.0) << g;
    EXPECT_GT(t.total(), 0.0) << g;
  }
  // Both simulations counted the same Newton iterations.
  for (size_t g = 0; g < times.size(); ++g) {
    EXPECT_EQ(b.group_stats()[g].total_iterations, a.group_stats()[g].total_iterations) << g;
  }
}

TEST(Simulation, SolverFactoryChoosesEachGroupsBackend) {
  const System system = System::Compile(SliderCrank());
  std::vector<std::string> asked;
  Simulation sim(system, [&](const GroupInfo& g, const linalg::SparsityPattern& p) {
    asked.push_back(g.name + ":" + std::to_string(p.nonzeros()));
    auto lu = std::make_unique<linalg::DenseLu>();
    lu->set_replay(false);
    return lu;
  });
  EXPECT_EQ(asked, (std::vector<std::string>{"crank:4", "rod:3"}));
  ASSERT_TRUE(sim.Initialise().ok());
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(sim.Step().ok());
  const double t = sim.time(), phi = 0.3 + 2.0 * t + 1.5 * t * t;
  EXPECT_NEAR(sim.positions()[system.FindCoordinate("C.x")], Piston(1.0, 2.5, 0.3, phi, 0, 0).x,
              1e-10);
}

}  // namespace
}  // namespace gesim::kinematics
