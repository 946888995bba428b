#include "gesim/mechanisms/parameters.h"

#include <gtest/gtest.h>

#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::mechanisms {
namespace {

MechanismInfo Info() {
  MechanismInfo info;
  info.name = "widget";
  info.parameters = {{"length", "0.5", "a length (m)"},
                     {"count", "3", "a count"},
                     {"mode", "fast", "fast or slow"},
                     {"flag", "false", "a switch"}};
  for (const ParameterSpec& spec : TimeParameterSpecs()) info.parameters.push_back(spec);
  return info;
}

std::string Message(const Parameters& p, void (*use)(const Parameters&)) {
  try {
    use(p);
  } catch (const ArgumentError& e) {
    return e.what();
  }
  return "(no ArgumentError)";
}

TEST(Parameters, DefaultsAndOverridesParse) {
  const Parameters defaults(Info(), {});
  EXPECT_EQ(defaults.Number("length"), 0.5);
  EXPECT_EQ(defaults.Integer("count", 1, 10), 3);
  EXPECT_EQ(defaults.Choice("mode", {"fast", "slow"}), "fast");
  EXPECT_FALSE(defaults.Bool("flag"));
  EXPECT_EQ(defaults.TEnd(), 1.0);
  EXPECT_EQ(defaults.TIncr(), 1e-3);
  const Parameters p(Info(), {{"length", "+2.5e-1"}, {"count", "7"}, {"flag", "true"}});
  EXPECT_EQ(p.Positive("length"), 0.25);
  EXPECT_EQ(p.Integer("count", 1, 10), 7);
  EXPECT_TRUE(p.Bool("flag"));
  EXPECT_EQ(p.CommandLine(),
            "gesim new widget --length +2.5e-1 --count 7 --mode fast --flag true --t-end 1 "
            "--t-incr 0.001");
}

TEST(Parameters, UnknownParameterNamesItAndListsTheKnownOnes) {
  try {
    Parameters(Info(), {{"lenght", "1"}});
    FAIL() << "expected an ArgumentError";
  } catch (const ArgumentError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("widget"), std::string::npos) << m;
    EXPECT_NE(m.find("'lenght'"), std::string::npos) << m;
    EXPECT_NE(m.find("length, count, mode, flag, t-end, t-incr"), std::string::npos) << m;
    EXPECT_EQ(m.find("--"), std::string::npos) << m;  // the CLI's syntax is the CLI's
  }
}

TEST(Parameters, BadValuesNameTheParameterTheValueAndTheRule) {
  const std::string not_a_number = Message(Parameters(Info(), {{"length", "0.5m"}}),
                                           [](const Parameters& p) { p.Number("length"); });
  EXPECT_NE(not_a_number.find("'0.5m'"), std::string::npos) << not_a_number;
  EXPECT_NE(not_a_number.find("for length (a length (m))"), std::string::npos) << not_a_number;
  EXPECT_EQ(not_a_number.find("--"), std::string::npos) << not_a_number;
  EXPECT_NE(not_a_number.find("expected a number"), std::string::npos) << not_a_number;

  const std::string negative = Message(Parameters(Info(), {{"length", "-1"}}),
                                       [](const Parameters& p) { p.Positive("length"); });
  EXPECT_NE(negative.find("must be > 0"), std::string::npos) << negative;

  const std::string range = Message(Parameters(Info(), {{"length", "3"}}),
                                    [](const Parameters& p) { p.InRange("length", 0, 2); });
  EXPECT_NE(range.find("[0, 2]"), std::string::npos) << range;

  const std::string count = Message(Parameters(Info(), {{"count", "1.5"}}),
                                    [](const Parameters& p) { p.Integer("count", 1, 10); });
  EXPECT_NE(count.find("expected an integer"), std::string::npos) << count;
  const std::string big = Message(Parameters(Info(), {{"count", "11"}}),
                                  [](const Parameters& p) { p.Integer("count", 1, 10); });
  EXPECT_NE(big.find("[1, 10]"), std::string::npos) << big;

  const std::string choice =
      Message(Parameters(Info(), {{"mode", "medium"}}), [](const Parameters& p) {
        p.Choice("mode", {"fast", "slow"});
      });
  EXPECT_NE(choice.find("expected one of fast, slow"), std::string::npos) << choice;

  const std::string flag =
      Message(Parameters(Info(), {{"flag", "yes"}}), [](const Parameters& p) { p.Bool("flag"); });
  EXPECT_NE(flag.find("false, true"), std::string::npos) << flag;

  for (const char* bad : {"nan", "inf", "-inf", "", " 1", "1 ", "0x1p3"}) {
    EXPECT_THROW(Parameters(Info(), {{"length", bad}}).Number("length"), ArgumentError) << bad;
  }
}

TEST(Parameters, TimeSettingsMustBePositiveAndOrdered) {
  EXPECT_THROW(Parameters(Info(), {{"t-end", "0"}}).TEnd(), ArgumentError);
  EXPECT_THROW(Parameters(Info(), {{"t-incr", "-1e-3"}}).TIncr(), ArgumentError);
  EXPECT_THROW(Parameters(Info(), {{"t-incr", "2"}}).TIncr(), ArgumentError);
  EXPECT_THROW(Parameters(Info(), {{"t-end", "1e6"}, {"t-incr", "1e-6"}}).TIncr(), ArgumentError);
  EXPECT_EQ(Parameters(Info(), {{"t-end", "2"}, {"t-incr", "0.5"}}).TIncr(), 0.5);
}

// The quantity at fault as a field, so that a front end spells it its own way without reading
// the message: the name the caller gave for an unknown one, the declared name for a bad value.
TEST(Parameters, ErrorsCarryTheParameterTheyAreAbout) {
  const auto argument_of = [](auto&& use) -> std::string {
    try {
      use();
    } catch (const ArgumentError& e) {
      return e.reason() + ":" + e.argument();
    }
    return "(no ArgumentError)";
  };
  EXPECT_EQ(argument_of([] { Parameters(Info(), {{"lenght", "1"}}); }), "unknown-parameter:lenght");
  EXPECT_EQ(argument_of([] {
              Parameters(Info(), {{"length", "-1"}}).Positive("length");
            }),
            "bad-parameter-value:length");
  EXPECT_EQ(argument_of([] {
              Parameters(Info(), {{"t-incr", "5"}}).TIncr();
            }),
            "bad-parameter-value:t-incr");
  EXPECT_EQ(argument_of([] {
              Parameters(Info(), {{"mode", "medium"}}).Choice("mode", {"fast"});
            }),
            "bad-parameter-value:mode");
}

}  // namespace
}  // namespace gesim::mechanisms
