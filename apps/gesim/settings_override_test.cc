#include "settings_override.h"

#include <gtest/gtest.h>

#include <variant>

#include "usage_error.h"

namespace gesim::cli {
namespace {

TEST(SettingsOverrideTest, SortsSettingsFromParameters) {
  const Overrides o = ParseOverrides({"tEnd=0.01", "L1=0.3", "onFailure=continue", "L2=-1"});
  ASSERT_EQ(o.settings.size(), 2u);
  EXPECT_EQ(o.settings[0].first, "tEnd");
  EXPECT_EQ(std::get<double>(o.settings[0].second), 0.01);
  EXPECT_EQ(std::get<std::string>(o.settings[1].second), "continue");
  EXPECT_EQ(o.parameters.at("L1"), 0.3);
  EXPECT_EQ(o.parameters.at("L2"), -1.0);
}

TEST(SettingsOverrideTest, BadAssignmentsAreUsageErrorsNamingTheOption) {
  const auto message = [](const std::string& assignment) {
    try {
      ParseOverrides({assignment});
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("onFailure=retry"), "--set onFailure must be stop or continue, not 'retry'");
  EXPECT_EQ(message("trajectory=all"),
            "--set trajectory must be coordinates or outputs, not 'all'");
  EXPECT_NE(message("tEnd=soon").find("--set tEnd needs a finite number"), std::string::npos);
  EXPECT_NE(message("maxIterations=2.5").find("--set maxIterations needs a whole number"),
            std::string::npos);
  EXPECT_NE(message("L1=abc").find("--set L1 needs a finite number"), std::string::npos);
  EXPECT_NE(message("tEnd").find("--set needs KEY=VALUE"), std::string::npos);
  EXPECT_NE(message("=3").find("--set needs KEY=VALUE"), std::string::npos);
}

}  // namespace
}  // namespace gesim::cli
