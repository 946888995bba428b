#include "settings_override.h"

#include <gtest/gtest.h>

#include "gesim/core/error.h"
#include "usage_error.h"

namespace gesim::cli {
namespace {

TEST(SettingsOverrideTest, AppliesEverySettingKey) {
  model::Settings s;
  s.t_end.where.line = 40;
  ApplySetting(s, "tEnd", "2.5");
  ApplySetting(s, "tIncr", "0.005");
  ApplySetting(s, "absoluteTolerance", "1e-9");
  ApplySetting(s, "relativeTolerance", "1e-8");
  ApplySetting(s, "residualTolerance", "1e-7");
  ApplySetting(s, "maxIterations", "7");
  ApplySetting(s, "onFailure", "continue");
  ApplySetting(s, "trajectory", "outputs");
  EXPECT_EQ(s.t_end.value, 2.5);
  EXPECT_EQ(s.t_end.where.line, 40);  // still names the line of the file
  EXPECT_EQ(s.t_incr.value, 0.005);
  EXPECT_EQ(s.absolute_tolerance.value, 1e-9);
  EXPECT_EQ(s.relative_tolerance.value, 1e-8);
  EXPECT_EQ(s.residual_tolerance.value, 1e-7);
  EXPECT_EQ(s.max_iterations, 7);
  EXPECT_FALSE(s.stop_on_failure);
  EXPECT_FALSE(s.write_coordinates);
  for (const auto& key : SettingKeys()) EXPECT_TRUE(IsSettingKey(key)) << key;
}

TEST(SettingsOverrideTest, BadValuesAreUsageErrors) {
  model::Settings s;
  EXPECT_THROW(ApplySetting(s, "tEnd", "soon"), UsageError);
  EXPECT_THROW(ApplySetting(s, "maxIterations", "2.5"), UsageError);
  EXPECT_THROW(ApplySetting(s, "onFailure", "retry"), UsageError);
  EXPECT_THROW(ApplySetting(s, "trajectory", "all"), UsageError);
  EXPECT_THROW(ApplySetting(s, "L1", "1"), UsageError);
}

TEST(SettingsOverrideTest, SortsSettingsFromParameters) {
  const Overrides o = ParseOverrides({"tEnd=0.01", "L1=0.3", "onFailure=continue", "L2=-1"});
  EXPECT_EQ(o.settings.size(), 2u);
  EXPECT_EQ(o.settings[0], (std::pair<std::string, std::string>{"tEnd", "0.01"}));
  EXPECT_EQ(o.parameters.at("L1"), 0.3);
  EXPECT_EQ(o.parameters.at("L2"), -1.0);
  EXPECT_THROW(ParseOverrides({"tEnd"}), UsageError);
  EXPECT_THROW(ParseOverrides({"=3"}), UsageError);
  EXPECT_THROW(ParseOverrides({"tEnd=x"}), UsageError);
  EXPECT_THROW(ParseOverrides({"L1=abc"}), UsageError);
}

}  // namespace
}  // namespace gesim::cli
