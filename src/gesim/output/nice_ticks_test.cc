#include "gesim/output/nice_ticks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gesim::output {
namespace {

TEST(NiceTicksTest, UnitRangeGetsTenthsOrFifths) {
  const Ticks t = NiceTicks(0.0, 1.0, 6);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_DOUBLE_EQ(t.min, 0.0);
  EXPECT_DOUBLE_EQ(t.max, 1.0);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_DOUBLE_EQ(t.values[3], 0.6);
}

TEST(NiceTicksTest, ExpandsToWholeStepsAroundTheData) {
  const Ticks t = NiceTicks(0.93, 1.37, 6);
  EXPECT_DOUBLE_EQ(t.step, 0.1);
  EXPECT_NEAR(t.min, 0.9, 1e-12);
  EXPECT_NEAR(t.max, 1.4, 1e-12);
  EXPECT_EQ(t.values.size(), 6u);
  for (double v : t.values) {
    const double k = v / t.step;
    EXPECT_NEAR(k, std::round(k), 1e-9) << v;  // every tick is a multiple of the step
  }
}

TEST(NiceTicksTest, WithoutExpandTicksStayInsideTheRange) {
  const Ticks t = NiceTicks(0.0, 0.73, 8, /*expand=*/false);
  EXPECT_DOUBLE_EQ(t.min, 0.0);
  EXPECT_DOUBLE_EQ(t.max, 0.73);
  EXPECT_DOUBLE_EQ(t.step, 0.1);
  EXPECT_EQ(t.values.size(), 8u);  // 0, 0.1, ..., 0.7
  EXPECT_LE(t.values.back(), 0.73);
}

TEST(NiceTicksTest, NegativeAndFlatRanges) {
  const Ticks neg = NiceTicks(-37.0, 12.0, 6);
  EXPECT_DOUBLE_EQ(neg.step, 10.0);
  EXPECT_DOUBLE_EQ(neg.min, -40.0);
  EXPECT_DOUBLE_EQ(neg.max, 20.0);
  const Ticks flat = NiceTicks(2.0, 2.0);
  EXPECT_LT(flat.min, 2.0);
  EXPECT_GT(flat.max, 2.0);
  const Ticks zero = NiceTicks(0.0, 0.0);
  EXPECT_LT(zero.min, 0.0);
  EXPECT_GT(zero.max, 0.0);
}

TEST(NiceTicksTest, OriginIsExactlyZero) {
  const Ticks t = NiceTicks(-0.3, 0.3, 7);
  bool has_zero = false;
  for (double v : t.values) has_zero = has_zero || v == 0.0;
  EXPECT_TRUE(has_zero);
}

TEST(NiceTicksTest, LabelsUseTheDecimalsTheStepNeeds) {
  EXPECT_EQ(FormatTick(0.2, 0.2), "0.2");
  EXPECT_EQ(FormatTick(3.0, 1.0), "3");
  EXPECT_EQ(FormatTick(40.0, 20.0), "40");
  EXPECT_EQ(FormatTick(0.005, 0.005), "0.005");
  EXPECT_EQ(FormatTick(-0.0, 0.5), "0.0");
  EXPECT_EQ(FormatTick(2e6, 1e6), "2e+06");
}

}  // namespace
}  // namespace gesim::output
