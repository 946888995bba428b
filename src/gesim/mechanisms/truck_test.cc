#include "gesim/mechanisms/truck.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/mechanisms.h"

namespace gesim::mechanisms {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

TEST(Truck, IsAStarOfAxlesUnderTheChassis) {
  const kinematics::System system =
      kinematics::System::Compile(MakeMechanism("truck", {{"axles", "5"}}));
  const auto& groups = system.groups();
  ASSERT_EQ(groups.size(), 6u);
  EXPECT_EQ(groups[0].name, "chassis");
  EXPECT_TRUE(groups[0].terminal);
  EXPECT_EQ(groups[0].unknowns.size(), 12u);
  for (int i = 1; i <= 5; ++i) {
    EXPECT_EQ(groups[i].name, "axle" + std::to_string(i));
    EXPECT_EQ(groups[i].unknowns.size(), 21u);
    EXPECT_EQ(groups[i].predecessors, std::vector<int>{0});
  }
  const auto levels = system.levels();
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_EQ(levels[1].size(), 5u);
  EXPECT_EQ(system.output_count(), 10);
  EXPECT_EQ(system.output_name(0), "axle1_left_deflection");
}

// Wheel heights follow the road (a bump reaching axle i (i-1) spacing / speed after axle 1, the
// right track side-phase ahead), the chassis-fixed points ride with the prescribed chassis pose,
// and the arms and the axle beam keep their lengths.
TEST(Truck, WheelsFollowTheRoadAndChassisPointsTheChassis) {
  const int axles = 4;
  const double spacing = 1.4, track = 2.1, wheel = 0.45, ride = 1.05, arm = 0.7;
  const double heave = 0.03, roll = 1.5, pitch = 0.8, f = 1.2;
  const double road = 0.04, road_f = 2.0, speed = 7.0, side = 60.0;
  const kinematics::System system =
      kinematics::System::Compile(MakeMechanism("truck", {{"axles", std::to_string(axles)},
                                                          {"axle-spacing", "1.4"},
                                                          {"track", "2.1"},
                                                          {"wheel-radius", "0.45"},
                                                          {"ride-height", "1.05"},
                                                          {"arm-length", "0.7"},
                                                          {"heave", "0.03"},
                                                          {"roll", "1.5"},
                                                          {"pitch", "0.8"},
                                                          {"frequency", "1.2"},
                                                          {"road-amplitude", "0.04"},
                                                          {"road-frequency", "2"},
                                                          {"speed", "7"},
                                                          {"side-phase", "60"},
                                                          {"t-end", "0.6"}}));
  auto point = [&](const kinematics::Simulation& sim, const std::string& name) {
    Eigen::Vector3d x;
    for (int k = 0; k < 3; ++k) {
      const int j = system.FindCoordinate(name + "." + "xyz"[k]);
      EXPECT_GE(j, 0) << name;
      x[k] = sim.positions()[j];
    }
    return x;
  };
  kinematics::Simulation sim(system);
  kinematics::StepStatus status = sim.Initialise();
  ASSERT_TRUE(status.ok()) << status.Describe(system);
  for (int k = 0; k <= sim.step_count(); ++k) {
    if (k > 0) {
      status = sim.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
    }
    const double t = sim.time(), w = 2.0 * kPi * f * t;
    const Eigen::Vector3d p(0.0, 0.0, ride + heave * std::sin(w));
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(pitch * kDeg * std::cos(w), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll * kDeg * std::sin(w), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    for (int i = 0; i < axles; ++i) {
      const std::string s = std::to_string(i + 1);
      const double x = (0.5 * (axles - 1) - i) * spacing;
      const double phase = 2.0 * kPi * road_f * (t - i * spacing / speed);
      const Eigen::Vector3d left = point(sim, "L" + s), right = point(sim, "R" + s);
      ASSERT_NEAR(left.z(), wheel + road * std::sin(phase), 1e-12) << "L" << s << " t " << t;
      ASSERT_NEAR(right.z(), wheel + road * std::sin(phase + side * kDeg), 1e-12);
      const Eigen::Vector3d arm_left = p + r * Eigen::Vector3d(x + arm, track / 2, wheel - ride);
      const Eigen::Vector3d arm_right = p + r * Eigen::Vector3d(x + arm, -track / 2, wheel - ride);
      ASSERT_LE((point(sim, "TL" + s) - arm_left).norm(), 1e-10) << "TL" << s << " t " << t;
      ASSERT_LE((point(sim, "TR" + s) - arm_right).norm(), 1e-10) << "TR" << s << " t " << t;
      ASSERT_NEAR((left - arm_left).norm(), arm, 1e-10);
      ASSERT_NEAR((right - arm_right).norm(), arm, 1e-10);
      ASSERT_NEAR((left - right).norm(), track, 1e-10);
      // The wheel centres stay behind their trailing-arm pivots (the assembly branch).
      ASSERT_LT((r.transpose() * (left - arm_left)).x(), -0.5 * arm);
    }
  }
}

TEST(Truck, RoadBeyondTheArmsIsAModelErrorNamingTheAxle) {
  try {
    MakeMechanism("truck", {{"road-amplitude", "0.8"}});
    FAIL() << "expected a ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.element().rfind("axle", 0), 0u) << e.element();
    EXPECT_NE(std::string(e.what()).find(e.element()), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeMechanism("truck", {{"axles", "0"}}), ArgumentError);
  EXPECT_THROW(MakeMechanism("truck", {{"ride-height", "0.4"}}), ArgumentError);  // < wheel radius
}

}  // namespace
}  // namespace gesim::mechanisms
