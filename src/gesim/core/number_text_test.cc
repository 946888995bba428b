#include "gesim/core/number_text.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "gesim/core/comma_locale_testing.h"

namespace gesim {
namespace {

TEST(NumberTextTest, WritesTheShortestTextThatReadsBack) {
  EXPECT_EQ(NumberText(0.5), "0.5");
  EXPECT_EQ(NumberText(-3.0), "-3");
  EXPECT_EQ(NumberText(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(NumberText(1e-7), "1e-07");
  for (double x : {0.1, 1.0 / 3.0, -2.2250738585072014e-308, 1.7976931348623157e308, 6.02e23}) {
    const std::optional<double> back = ParseNumber(NumberText(x));
    ASSERT_TRUE(back.has_value()) << NumberText(x);
    EXPECT_EQ(*back, x) << NumberText(x);
  }
}

TEST(NumberTextTest, ParsesOnlyAWholeNumber) {
  EXPECT_EQ(ParseNumber("0.5"), 0.5);
  EXPECT_EQ(ParseNumber("+2"), 2.0);
  EXPECT_EQ(ParseNumber("-1e3"), -1000.0);
  EXPECT_FALSE(ParseNumber("").has_value());
  EXPECT_FALSE(ParseNumber("0,5").has_value());
  EXPECT_FALSE(ParseNumber("1.5 ").has_value());
  EXPECT_FALSE(ParseNumber(" 1.5").has_value());
  EXPECT_FALSE(ParseNumber("+-1").has_value());
  EXPECT_FALSE(ParseNumber("1e999").has_value());
}

// Under a comma-decimal locale printf writes "0,5" and strtod stops at "0.5"'s '.'; the number
// text does neither.
TEST(NumberTextTest, IgnoresACommaDecimalLocale) {
  const gesim::testing::CommaDecimalLocale locale;
  ASSERT_TRUE(locale.ok()) << locale.why();
  char printed[16];
  std::snprintf(printed, sizeof printed, "%g", 0.5);
  ASSERT_EQ(std::string(printed), "0,5")
      << "the locale is not comma-decimal: the test proves nothing";
  EXPECT_EQ(NumberText(0.5), "0.5");
  EXPECT_EQ(ParseNumber("0.5"), 0.5);
  EXPECT_EQ(ParseNumber(NumberText(1234.5678)), 1234.5678);
}

}  // namespace
}  // namespace gesim
