#include "gesim/mechanisms/builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace gesim::mechanisms {
namespace {

TEST(Builder, LawsEvaluateWithTheirDerivatives) {
  const LawValue c = EvaluateLaw(ConstantLaw(2.0), 5.0);
  EXPECT_EQ(c.value, 2.0);
  EXPECT_EQ(c.rate, 0.0);
  const LawValue l = EvaluateLaw(LinearLaw(1.0, 3.0), 2.0);
  EXPECT_EQ(l.value, 7.0);
  EXPECT_EQ(l.rate, 3.0);
  EXPECT_EQ(l.acceleration, 0.0);
  // 1 + 2 sin(3 t + 0.5) at t = 0.2.
  const LawValue h = EvaluateLaw(HarmonicLaw(1.0, 2.0, 3.0, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(h.value, 1.0 + 2.0 * std::sin(1.1));
  EXPECT_DOUBLE_EQ(h.rate, 6.0 * std::cos(1.1));
  EXPECT_DOUBLE_EQ(h.acceleration, -18.0 * std::sin(1.1));
}

// A planar point on a circle with an x driver: 2 coordinates, 2 equations.
ModelBuilder Circle() {
  ModelBuilder b("circle", "test", 2);
  b.FixedPoint("O", {0.0, 0.0});
  b.UnknownPoint("X", {1.0, 0.0});
  b.Distance("radius", "O", "X", 1.0);
  b.CoordinateDriver("drive", "X", 0, ConstantLaw(1.0));
  return b;
}

TEST(Builder, FinishGivesTheModelOfASquareGroup) {
  ModelBuilder b = Circle();
  b.Group("g", {"X"}, {"radius", "drive"});
  b.Time(2.0, 0.01);
  const model::Model m = b.Finish();
  EXPECT_EQ(m.name, "circle");
  EXPECT_EQ(m.dimension, 2);
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_TRUE(m.points[0].fixed);
  EXPECT_FALSE(m.points[1].fixed);
  EXPECT_EQ(m.points[1].at[0].value, 1.0);
  ASSERT_EQ(m.constraints.size(), 1u);
  EXPECT_EQ(m.constraints[0].kind, model::Constraint::Kind::kDistance);
  EXPECT_EQ(m.constraints[0].length.value, 1.0);
  ASSERT_EQ(m.drivers.size(), 1u);
  EXPECT_EQ(m.drivers[0].axis, 0);
  EXPECT_EQ(m.settings.t_end.value, 2.0);
  EXPECT_EQ(m.settings.t_incr.value, 0.01);
}

TEST(Builder, FinishRejectsGeneratorBugs) {
  {
    ModelBuilder b = Circle();
    b.Group("g", {"X"}, {"radius"});  // 2 coordinates, 1 equation
    EXPECT_THROW(b.Finish(), std::logic_error);
  }
  {
    ModelBuilder b = Circle();
    b.Group("g", {"X"}, {"radius", "drive"});
    b.Group("h", {"X"}, {});  // X in two groups
    EXPECT_THROW(b.Finish(), std::logic_error);
  }
  {
    ModelBuilder b = Circle();
    b.Group("g", {"X"}, {"radius", "drive"});
    b.Distance("extra", "O", "Y", 1.0);  // unknown point, and an equation in no group
    EXPECT_THROW(b.Finish(), std::logic_error);
  }
  {
    ModelBuilder b = Circle();
    b.Group("g", {"X"}, {"radius", "drive"});
    b.Connect("g", "nowhere");
    EXPECT_THROW(b.Finish(), std::logic_error);
  }
  ModelBuilder b("dup", "", 3);
  b.FixedPoint("O", {0.0, 0.0, 0.0});
  EXPECT_THROW(b.FixedPoint("O", {1.0, 0.0, 0.0}), std::logic_error);
  EXPECT_THROW(b.UnknownPoint("Q", {1.0, 0.0}), std::logic_error);  // 2 coordinates in 3D
  EXPECT_THROW(b.UnknownPoint("R", {1.0, NAN, 0.0}), std::logic_error);
}

}  // namespace
}  // namespace gesim::mechanisms

namespace gesim::mechanisms {
namespace {

TEST(FormatNumberTest, SixSignificantDigits) {
  EXPECT_EQ(FormatNumber(0.123456789), "0.123457");
  EXPECT_EQ(FormatNumber(1500), "1500");
}

}  // namespace
}  // namespace gesim::mechanisms
