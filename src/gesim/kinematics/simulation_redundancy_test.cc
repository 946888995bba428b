// Redundant constraints that still let the mechanism move: Bennett's linkage, the spatial 4R
// loop whose four revolute axes stay consistent only because its link lengths a, b and twists
// alpha, beta satisfy a / sin(alpha) = b / sin(beta). Grubler's count gives it 6 * 3 - 5 * 4 = -2
// degrees of freedom; it has one. In natural coordinates: 12 unknowns, 14 constraint equations
// of rank 11, and the crank angle as driver. Checked against its closed form (Bennett 1903):
// tan(theta1 / 2) tan(theta2 / 2) = sin((beta + alpha) / 2) / sin((beta - alpha) / 2).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "gesim/kinematics/model_check_numeric.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/builder.h"

namespace gesim::kinematics {
namespace {

using Eigen::Affine3d;
using Eigen::AngleAxisd;
using Eigen::Translation3d;
using Eigen::Vector3d;

struct Bennett {
  double alpha = 30.0 * M_PI / 180.0, beta = 60.0 * M_PI / 180.0;
  double a = 0.2;
  double b = a * std::sin(beta) / std::sin(alpha);
  double theta0 = 0.5, rate = 2.0;  // crank angle theta1(t) = theta0 + rate t

  double Theta2(double theta1) const {
    const double k = std::sin(0.5 * (beta + alpha)) / std::sin(0.5 * (beta - alpha));
    return 2.0 * std::atan(k / std::tan(0.5 * theta1));
  }
};

// Denavit-Hartenberg step of one link: rotate theta about the joint axis z, move a along the
// common normal x, twist alpha about it. The loop closes with theta3 = -theta1, theta4 = -theta2.
Affine3d Link(double theta, double a, double alpha) {
  return Affine3d(AngleAxisd(theta, Vector3d::UnitZ())) * Translation3d(a, 0.0, 0.0) *
         AngleAxisd(alpha, Vector3d::UnitX());
}

model::Model MakeBennett(const Bennett& m) {
  const double t1 = m.theta0, t2 = m.Theta2(t1);
  const Affine3d f2 = Link(t1, m.a, m.alpha);
  const Affine3d f3 = f2 * Link(t2, m.b, m.beta);
  const Affine3d f4 = f3 * Link(-t1, m.a, m.alpha);
  auto xyz = [](const Vector3d& x) { return std::vector<double>{x[0], x[1], x[2]}; };
  auto axis = [&](const Affine3d& f) { return xyz(f.linear().col(2)); };
  mechanisms::ModelBuilder b("bennett", "Bennett's linkage", 3);
  b.FixedPoint("P1", {0, 0, 0});
  b.FixedVector("u1", {0, 0, 1});
  b.FixedVector("ex", {1, 0, 0});
  b.FixedPoint("P4", xyz(f4.translation()));
  b.FixedVector("u4", axis(f4));
  b.UnknownPoint("P2", xyz(f2.translation()));
  b.UnknownVector("u2", axis(f2));
  b.UnknownPoint("P3", xyz(f3.translation()));
  b.UnknownVector("u3", axis(f3));
  b.Unit("u2_unit", "u2");
  b.Unit("u3_unit", "u3");
  std::vector<std::string> equations = {"u2_unit", "u3_unit"};
  // Link from joint (P, u) to joint (Q, v): common normal of length `length`, twist `twist`.
  auto link = [&](const std::string& name, const std::string& p, const std::string& u,
                  const std::string& q, const std::string& v, double length, double twist) {
    b.Distance(name + "_length", p, q, length);
    b.Dot(name + "_normal_" + u, mechanisms::PointDifference(p, q), mechanisms::VectorOperand(u),
          0.0);
    b.Dot(name + "_normal_" + v, mechanisms::PointDifference(p, q), mechanisms::VectorOperand(v),
          0.0);
    b.Dot(name + "_twist", mechanisms::VectorOperand(u), mechanisms::VectorOperand(v),
          std::cos(twist));
    for (const char* e : {"_length", "_twist"}) equations.push_back(name + e);
    equations.push_back(name + "_normal_" + u);
    equations.push_back(name + "_normal_" + v);
  };
  link("link1", "P1", "u1", "P2", "u2", m.a, m.alpha);
  link("link2", "P2", "u2", "P3", "u3", m.b, m.beta);
  link("link3", "P3", "u3", "P4", "u4", m.a, m.alpha);
  b.AngleDriver("crank", mechanisms::VectorOperand("ex"), mechanisms::PointDifference("P1", "P2"),
                "u1", mechanisms::LinearLaw(m.theta0, m.rate));
  equations.push_back("crank");
  b.Group("loop", {"P2", "u2", "P3", "u3"}, equations);
  b.Time(1.0, 1e-3);
  return b.Finish();
}

TEST(Redundancy, BennettsLinkageMovesWithOneDegreeOfFreedomAndFollowsItsClosedForm) {
  const Bennett m;
  const model::Model model = MakeBennett(m);
  // The check finds the true mobility: only warnings, naming the redundant constraints.
  const Diagnostics found = CheckNumerics(model);
  int redundant = 0;
  for (const Diagnostic& d : found) {
    EXPECT_EQ(d.severity, Diagnostic::Severity::kWarning) << d.Format("bennett");
    if (d.message.find("redundant") != std::string::npos) ++redundant;
    if (d.message.find("mobility 1") == std::string::npos) ADD_FAILURE() << d.message;
  }
  EXPECT_GE(redundant, 1);

  const System system = System::Compile(model);
  ASSERT_EQ(system.groups()[0].equations.size(), 15u);  // 14 constraint equations, 1 driver
  ASSERT_EQ(system.groups()[0].unknowns.size(), 12u);
  Simulation sim(system);
  StepStatus status = sim.Initialise();
  ASSERT_TRUE(status.ok()) << status.Describe(system);
  auto point = [&](const std::string& name) {
    Vector3d x;
    for (int k = 0; k < 3; ++k) {
      x[k] = sim.positions()[system.FindCoordinate(name + "." + "xyz"[k])];
    }
    return x;
  };
  for (int step = 0; step <= sim.step_count(); ++step) {
    if (step > 0) {
      status = sim.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
    }
    // Every equation, the redundant ones included, holds.
    ASSERT_LE(sim.ConstraintResidual(), 1e-12) << "t = " << sim.time();
    // theta2: from link 1's normal to link 2's, about the joint axis u2.
    const Vector3d p1(0, 0, 0), p2 = point("P2"), p3 = point("P3"), u2 = point("u2");
    const Vector3d n1 = (p2 - p1).normalized(), n2 = (p3 - p2).normalized();
    const double theta2 = std::atan2(u2.dot(n1.cross(n2)), n1.dot(n2));
    const double theta1 = m.theta0 + m.rate * sim.time();
    ASSERT_NEAR(theta2, m.Theta2(theta1), 1e-12) << "t = " << sim.time();
  }
}

}  // namespace
}  // namespace gesim::kinematics
