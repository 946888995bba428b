#include "gesim/run/settings_override.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/model/model_testing.h"

namespace gesim::run {
namespace {

TEST(SettingsOverride, NumericSettingsAreTheKeysThatTakeNumbers) {
  EXPECT_TRUE(IsNumericSetting("tEnd"));
  EXPECT_TRUE(IsNumericSetting("maxIterations"));
  EXPECT_FALSE(IsNumericSetting("onFailure"));
  EXPECT_FALSE(IsNumericSetting("trajectory"));
  EXPECT_FALSE(IsNumericSetting("L1"));
  EXPECT_TRUE(IsSettingKey("onFailure"));
  EXPECT_TRUE(IsNumericSetting("trajectoryEvery"));
  EXPECT_FALSE(IsNumericSetting("trajectoryLevels"));
  EXPECT_FALSE(IsNumericSetting("trajectoryFormat"));
  EXPECT_EQ(SettingKeys().size(), 11u);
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

std::string Refusal(const std::function<void()>& f, std::string* reason = nullptr) {
  try {
    f();
  } catch (const ArgumentError& e) {
    if (reason) *reason = e.reason();
    return e.what();
  }
  return "no error";
}

TEST(SettingsOverride, WordsAndNumbersGoWhereTheKeySays) {
  model::Settings s;
  ApplySetting(s, "onFailure", std::string("continue"));
  ApplySetting(s, "trajectory", std::string("outputs"));
  ApplySetting(s, "tIncr", 0.002);
  EXPECT_FALSE(s.stop_on_failure);
  EXPECT_FALSE(s.write_coordinates);
  EXPECT_EQ(s.t_incr.value, 0.002);
  std::string reason;
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "onFailure", std::string("retry")); }, &reason),
            "onFailure must be stop or continue, not 'retry'");
  EXPECT_EQ(reason, "setting-value");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "trajectory", 1.0); }),
            "trajectory must be coordinates or outputs, not a number");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "tEnd", std::string("soon")); }),
            "tEnd takes a number, not 'soon'");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "maxIterations", 2.5); }),
            "maxIterations must be a whole number of at least 1");
  EXPECT_TRUE(s.write_coordinates == false && s.t_incr.value == 0.002);  // refusals change nothing
}

TEST(SettingsOverride, TheTrajectorysSamplingLevelsAndFormat) {
  model::Settings s;
  ApplySetting(s, "trajectoryEvery", 10.0);
  ApplySetting(s, "trajectoryLevels", std::string("a, q"));
  ApplySetting(s, "trajectoryFormat", std::string("hdf5"));
  EXPECT_EQ(s.trajectory_every, 10);
  EXPECT_EQ(s.trajectory_levels, (model::TrajectoryLevels{true, false, true}));
  EXPECT_EQ(s.trajectory_format, "hdf5");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "trajectoryEvery", 0.0); }),
            "trajectoryEvery must be a whole number of at least 1");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "trajectoryEvery", 2.5); }),
            "trajectoryEvery must be a whole number of at least 1");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "trajectoryLevels", std::string("q,q")); }),
            "trajectoryLevels must list some of q, v, a once each (such as q,v), not 'q,q'");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "trajectoryLevels", std::string("")); }),
            "trajectoryLevels must list some of q, v, a once each (such as q,v), not ''");
  EXPECT_EQ(Refusal([&] { ApplySetting(s, "trajectoryFormat", std::string("npz")); }),
            "trajectoryFormat must be csv or hdf5, not 'npz'");
  EXPECT_EQ(s.trajectory_every, 10);  // refusals change nothing
  EXPECT_EQ(s.trajectory_format, "hdf5");
}

TEST(SettingsOverride, OverridesSortSettingsFromParametersAndCheckValuesFirst) {
  Overrides o;
  AddOverride(o, "tEnd", 0.5);
  AddOverride(o, "L1", 0.3);
  AddOverride(o, "onFailure", std::string("continue"));
  ASSERT_EQ(o.settings.size(), 2u);
  EXPECT_EQ(o.settings[0].first, "tEnd");
  EXPECT_EQ(o.settings[1].first, "onFailure");
  EXPECT_EQ(o.parameters.at("L1"), 0.3);
  std::string reason;
  EXPECT_EQ(Refusal([&] { AddOverride(o, "L2", std::string("long")); }, &reason),
            "L2 is a parameter: it needs a finite number");
  EXPECT_EQ(reason, "parameter-value");
  EXPECT_EQ(Refusal([&] { AddOverride(o, "tEnd", std::string("x")); }),
            "tEnd takes a number, not 'x'");
  EXPECT_EQ(o.settings.size(), 2u);
}

TEST(SettingsOverride, CheckOptionsApplyTheOverridesAndRefuseAnUnknownParameter) {
  Overrides o;
  AddOverride(o, "L1", 1.5);
  AddOverride(o, "tEnd", 0.25);
  AddOverride(o, "onFailure", std::string("continue"));
  const CheckedModel checked =
      CheckModelText(model::fixture::kFourBar, "p.yaml", OverrideCheckOptions(o, "p.yaml"));
  ASSERT_TRUE(checked.coherent());
  ASSERT_FALSE(checked.model.parameters.empty());
  EXPECT_EQ(checked.model.parameters[0].name, "L1");
  EXPECT_EQ(checked.model.parameters[0].value.value, 1.5);
  EXPECT_EQ(checked.model.settings.t_end.value, 0.25);
  EXPECT_FALSE(checked.model.settings.stop_on_failure);

  Overrides unknown;
  AddOverride(unknown, "L9", 1.0);
  std::string reason;
  const std::string message = Refusal(
      [&] {
        CheckModelText(model::fixture::kFourBar, "p.yaml", OverrideCheckOptions(unknown, "p.yaml"));
      },
      &reason);
  EXPECT_EQ(reason, "unknown-override");
  EXPECT_EQ(message.rfind("'L9' is neither a setting (tEnd, ", 0), 0u) << message;
  EXPECT_NE(message.find("nor a parameter of p.yaml (L1, L2, L3, L4"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace gesim::run
