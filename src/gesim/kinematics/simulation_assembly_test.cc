// Assembly keeps the configuration the user drew: a general 6-6 Stewart platform, whose forward
// kinematics (leg lengths given) has several real solutions, assembled from guesses near each of
// them lands on that one. The solutions are found here independently of the engine: multi-start
// Newton on the minimal formulation (position and unit quaternion, 7 equations), with a
// finite-difference Jacobian.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/builder.h"

namespace gesim::kinematics {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr int kLegs = 6;

// A general (non-planar, non-symmetric) 6-6 platform and its leg lengths.
struct Platform {
  std::array<Vector3d, kLegs> base, anchor;  // anchor: in the platform's frame
  std::array<double, kLegs> length{};
  double size = 0.0;  // the platform's diameter, what the guesses' errors are measured against
};

struct Pose {
  Vector3d position;
  Matrix3d rotation;
};

Platform MakePlatform() {
  Platform p;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  for (int i = 0; i < kLegs; ++i) {
    const double a = 2.0 * M_PI * i / kLegs + jitter(random);
    const double b = 2.0 * M_PI * (i + 0.5) / kLegs + jitter(random);
    p.base[i] = Vector3d((1.0 + jitter(random)) * std::cos(a), (1.0 + jitter(random)) * std::sin(a),
                         jitter(random));
    p.anchor[i] = Vector3d((0.5 + jitter(random)) * std::cos(b),
                           (0.5 + jitter(random)) * std::sin(b), 0.5 * jitter(random));
  }
  for (int i = 0; i < kLegs; ++i) {
    for (int j = 0; j < kLegs; ++j) p.size = std::max(p.size, (p.anchor[i] - p.anchor[j]).norm());
  }
  // The lengths of a reference pose: one real solution at least.
  const Pose home{
      Vector3d(0.05, -0.03, 0.8),
      (Eigen::AngleAxisd(0.2, Vector3d(0.3, 0.5, 1.0).normalized())).toRotationMatrix()};
  for (int i = 0; i < kLegs; ++i) {
    p.length[i] = (home.position + home.rotation * p.anchor[i] - p.base[i]).norm();
  }
  return p;
}

// |p + R(q) b_i - a_i|^2 - L_i^2 for the six legs, and |q|^2 - 1.
Eigen::Matrix<double, 7, 1> Residual(const Platform& p, const Eigen::Matrix<double, 7, 1>& x) {
  const Quaterniond q(x[3], x[4], x[5], x[6]);
  const Matrix3d r = q.toRotationMatrix() / q.squaredNorm();  // rotation for any non-zero q
  Eigen::Matrix<double, 7, 1> f;
  for (int i = 0; i < kLegs; ++i) {
    f[i] = (x.head<3>() + r * p.anchor[i] - p.base[i]).squaredNorm() - p.length[i] * p.length[i];
  }
  f[6] = x.tail<4>().squaredNorm() - 1.0;
  return f;
}

// Every distinct real solution the multi-start finds.
std::vector<Pose> ForwardKinematics(const Platform& p) {
  std::vector<Pose> found;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int start = 0; start < 3000; ++start) {
    Eigen::Matrix<double, 7, 1> x;
    x << 1.5 * u(random), 1.5 * u(random), 1.5 * u(random), u(random), u(random), u(random),
        u(random);
    x.tail<4>().normalize();
    bool converged = false;
    for (int iter = 0; iter < 60 && !converged; ++iter) {
      const Eigen::Matrix<double, 7, 1> f = Residual(p, x);
      Eigen::Matrix<double, 7, 7> jac;
      for (int k = 0; k < 7; ++k) {
        Eigen::Matrix<double, 7, 1> h = Eigen::Matrix<double, 7, 1>::Zero();
        h[k] = 1e-6;
        jac.col(k) = (Residual(p, x + h) - Residual(p, x - h)) / 2e-6;
      }
      const Eigen::Matrix<double, 7, 1> dx = jac.colPivHouseholderQr().solve(-f);
      if (!dx.allFinite()) break;
      x += dx;
      converged = dx.norm() < 1e-14 && Residual(p, x).norm() < 1e-12;
    }
    if (!converged) continue;
    Pose pose{x.head<3>(), Quaterniond(x[3], x[4], x[5], x[6]).normalized().toRotationMatrix()};
    bool known = false;
    for (const Pose& f : found) {
      known = known || ((f.position - pose.position).norm() < 1e-8 &&
                        (f.rotation - pose.rotation).norm() < 1e-8);
    }
    if (!known) found.push_back(pose);
  }
  return found;
}

// The platform as natural coordinates: frame P, u, v, w; anchors B_i on the platform; legs as
// constant distance drivers. Initial guesses from `guess`, anchors further moved by `noise`.
model::Model MakeModel(const Platform& p, const Pose& guess,
                       const std::array<Vector3d, kLegs>& noise) {
  mechanisms::ModelBuilder b("platform-6-6", "general 6-6 platform, forward kinematics", 3);
  auto coordinates = [](const Vector3d& x) { return std::vector<double>{x[0], x[1], x[2]}; };
  b.UnknownPoint("P", coordinates(guess.position));
  b.UnknownVector("u", coordinates(guess.rotation.col(0)));
  b.UnknownVector("v", coordinates(guess.rotation.col(1)));
  b.UnknownVector("w", coordinates(guess.rotation.col(2)));
  b.Unit("u_unit", "u");
  b.Unit("v_unit", "v");
  b.Unit("w_unit", "w");
  b.Dot("u_v", mechanisms::VectorOperand("u"), mechanisms::VectorOperand("v"), 0.0);
  b.Dot("u_w", mechanisms::VectorOperand("u"), mechanisms::VectorOperand("w"), 0.0);
  b.Dot("v_w", mechanisms::VectorOperand("v"), mechanisms::VectorOperand("w"), 0.0);
  std::vector<std::string> unknowns = {"P", "u", "v", "w"};
  std::vector<std::string> equations = {"u_unit", "v_unit", "w_unit", "u_v", "u_w", "v_w"};
  for (int i = 0; i < kLegs; ++i) {
    const std::string s = std::to_string(i + 1);
    unknowns.push_back("B" + s);
    equations.insert(equations.end(), {"B" + s + "_on_platform", "leg" + s});
    b.FixedPoint("A" + s, coordinates(p.base[i]));
    b.UnknownPoint("B" + s, coordinates(guess.position + guess.rotation * p.anchor[i] + noise[i]));
    b.Linear("B" + s + "_on_platform", "B" + s, "P",
             {p.anchor[i][0], p.anchor[i][1], p.anchor[i][2]},
             {mechanisms::VectorOperand("u"), mechanisms::VectorOperand("v"),
              mechanisms::VectorOperand("w")});
    b.DistanceDriver("leg" + s, "A" + s, "B" + s, mechanisms::ConstantLaw(p.length[i]));
  }
  b.Group("platform", unknowns, equations);  // one coupled group: the forward kinematics
  b.Time(0.01, 0.01);
  return b.Finish();
}

Vector3d RandomDirection(std::mt19937& random) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vector3d(n(random), n(random), n(random)).normalized();
}

TEST(Assembly, GuessesNearEachForwardKinematicsSolutionAssembleIntoIt) {
  const Platform platform = MakePlatform();
  const std::vector<Pose> solutions = ForwardKinematics(platform);
  // The instance has several assembly modes, so landing on the right one is a real test.
  ASSERT_GE(solutions.size(), 4u);
  // The closest two solutions are far apart compared with the guesses' errors.
  double closest = 1e300;
  for (size_t i = 0; i < solutions.size(); ++i) {
    for (size_t j = i + 1; j < solutions.size(); ++j) {
      closest = std::min(
          closest, (solutions[i].position - solutions[j].position).norm() +
                       platform.size * (solutions[i].rotation - solutions[j].rotation).norm());
    }
  }
  ASSERT_GT(closest, 0.1 * platform.size);

  const double error = 0.02 * platform.size;  // 2 % of the platform's size
  std::mt19937 random(42);
  int cases = 0;
  for (size_t s = 0; s < solutions.size(); ++s) {
    for (int trial = 0; trial < 12; ++trial) {
      const Pose& exact = solutions[s];
      Pose guess;
      guess.position = exact.position + error * RandomDirection(random);
      guess.rotation =
          Eigen::AngleAxisd(error / platform.size, RandomDirection(random)).toRotationMatrix() *
          exact.rotation;
      std::array<Vector3d, kLegs> noise;
      for (auto& v : noise) v = error * RandomDirection(random);
      const System system = System::Compile(MakeModel(platform, guess, noise));
      Simulation sim(system);
      const StepStatus status = sim.Initialise();
      ASSERT_TRUE(status.ok()) << "solution " << s << ", trial " << trial << ": "
                               << status.Describe(system);
      Vector3d position;
      Matrix3d rotation;
      for (int k = 0; k < 3; ++k) {
        position[k] = sim.positions()[system.FindCoordinate(std::string("P.") + "xyz"[k])];
        for (int axis = 0; axis < 3; ++axis) {
          const std::string name = std::string(1, "uvw"[axis]) + "." + "xyz"[k];
          rotation(k, axis) = sim.positions()[system.FindCoordinate(name)];
        }
      }
      EXPECT_LT((position - exact.position).norm(), 1e-10 * platform.size)
          << "solution " << s << ", trial " << trial << " assembled into another mode";
      EXPECT_LT((rotation - exact.rotation).norm(), 1e-10)
          << "solution " << s << ", trial " << trial << " assembled into another mode";
      ++cases;
    }
  }
  EXPECT_EQ(cases, 12 * static_cast<int>(solutions.size()));
}

}  // namespace
}  // namespace gesim::kinematics
