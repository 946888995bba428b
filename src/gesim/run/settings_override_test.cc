#include "gesim/run/settings_override.h"

#include <gtest/gtest.h>

#include "gesim/core/argument_error.h"

namespace gesim::run {
namespace {

TEST(SettingsOverride, NumericSettingsAreTheKeysThatTakeNumbers) {
  EXPECT_TRUE(IsNumericSetting("tEnd"));
  EXPECT_TRUE(IsNumericSetting("maxIterations"));
  EXPECT_FALSE(IsNumericSetting("onFailure"));
  EXPECT_FALSE(IsNumericSetting("trajectory"));
  EXPECT_FALSE(IsNumericSetting("L1"));
  EXPECT_TRUE(IsSettingKey("onFailure"));
  EXPECT_EQ(SettingKeys().size(), 8u);
}

TEST(SettingsOverride, SetsTheValueAndForgetsTheWrittenText) {
  model::Settings s;
  s.t_end.text = "2*T";
  SetNumericSetting(s, "tEnd", 3.5);
  SetNumericSetting(s, "residualTolerance", 1e-9);
  SetNumericSetting(s, "maxIterations", 40);
  EXPECT_EQ(s.t_end.value, 3.5);
  EXPECT_TRUE(s.t_end.text.empty());
  EXPECT_EQ(s.residual_tolerance.value, 1e-9);
  EXPECT_EQ(s.max_iterations, 40);
}

TEST(SettingsOverride, RefusesWordsFractionsAndUnknownKeys) {
  model::Settings s;
  EXPECT_THROW(SetNumericSetting(s, "maxIterations", 2.5), ArgumentError);
  EXPECT_THROW(SetNumericSetting(s, "maxIterations", 0), ArgumentError);
  EXPECT_THROW(SetNumericSetting(s, "onFailure", 1), ArgumentError);
  EXPECT_THROW(SetNumericSetting(s, "L1", 1), ArgumentError);
  EXPECT_EQ(s.max_iterations, 25);  // untouched by the refusals
}

}  // namespace
}  // namespace gesim::run
