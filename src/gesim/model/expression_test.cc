#include "gesim/model/expression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

namespace gesim::model {
namespace {

double Eval(const std::string& text) {
  static const std::map<std::string, double> params = {{"L1", 1.5}, {"b_2", -4.0}};
  ExpressionResult r = Evaluate(text, [](const std::string& n) -> std::optional<double> {
    auto it = params.find(n);
    if (it == params.end()) return std::nullopt;
    return it->second;
  });
  EXPECT_TRUE(r.ok()) << text << ": " << r.error;
  return r.value;
}

std::string Error(const std::string& text) {
  ExpressionResult r = Evaluate(text, [](const std::string&) { return std::nullopt; });
  EXPECT_FALSE(r.ok()) << text;
  return r.error;
}

TEST(ExpressionTest, NumbersAndPrecedence) {
  EXPECT_EQ(Eval("42"), 42.0);
  EXPECT_EQ(Eval("1.5e3"), 1500.0);
  EXPECT_EQ(Eval(".25"), 0.25);
  EXPECT_EQ(Eval("1 + 2 * 3"), 7.0);
  EXPECT_EQ(Eval("(1 + 2) * 3"), 9.0);
  EXPECT_EQ(Eval("7 - 2 - 1"), 4.0);    // left associative
  EXPECT_EQ(Eval("8 / 4 / 2"), 1.0);    // left associative
  EXPECT_EQ(Eval("2 ^ 3 ^ 2"), 512.0);  // right associative
  EXPECT_EQ(Eval("-2 ^ 2"), -4.0);      // ^ binds tighter than unary minus
  EXPECT_EQ(Eval("2 ^ -1"), 0.5);
  EXPECT_EQ(Eval("--3"), 3.0);
  EXPECT_EQ(Eval("+3"), 3.0);
}

TEST(ExpressionTest, ParametersConstantsAndFunctions) {
  EXPECT_EQ(Eval("2*L1"), 3.0);
  EXPECT_EQ(Eval("b_2 + L1"), -2.5);
  EXPECT_EQ(Eval("pi"), std::numbers::pi);
  EXPECT_EQ(Eval("90*deg"), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(Eval("sin(pi/2)"), 1.0);
  EXPECT_DOUBLE_EQ(Eval("cos(pi)"), -1.0);
  EXPECT_DOUBLE_EQ(Eval("tan(pi/4)"), 1.0);
  EXPECT_DOUBLE_EQ(Eval("asin(1)"), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(Eval("acos(0)"), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(Eval("atan(1)"), std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(Eval("atan2(1, -1)"), 3 * std::numbers::pi / 4);
  EXPECT_EQ(Eval("sqrt(16)"), 4.0);
  EXPECT_EQ(Eval("abs(b_2)"), 4.0);
  EXPECT_EQ(Eval("exp(0)"), 1.0);
  EXPECT_DOUBLE_EQ(Eval("log(exp(2))"), 2.0);
  EXPECT_EQ(Eval("min(3, L1)"), 1.5);
  EXPECT_EQ(Eval("max(3, L1)"), 3.0);
  EXPECT_EQ(Eval(" 2 * ( L1 + 0.5 ) "), 4.0);
}

TEST(ExpressionTest, DomainErrorsGiveNonFiniteValuesNotErrors) {
  EXPECT_TRUE(std::isinf(Eval("1/0")));
  EXPECT_TRUE(std::isnan(Eval("sqrt(-1)")));
}

TEST(ExpressionTest, ErrorsNameTheProblemAndThePosition) {
  EXPECT_EQ(Error("2*L3"), "unknown parameter 'L3' at 3");
  EXPECT_EQ(Error("1 + )"), "unexpected ')' at 5");
  EXPECT_EQ(Error(""), "empty expression");
  EXPECT_EQ(Error("  "), "empty expression");
  EXPECT_EQ(Error("1 +"), "unexpected end of expression at 4");
  EXPECT_EQ(Error("(1 + 2"), "missing ')' at 7");
  EXPECT_EQ(Error("2 3"), "unexpected '3' at 3");
  EXPECT_EQ(Error("2x"), "unexpected 'x' at 2");
  EXPECT_EQ(Error("sin(1, 2)"), "sin() takes 1 argument, got 2 at 1");
  EXPECT_EQ(Error("1 + atan2(1)"), "atan2() takes 2 arguments, got 1 at 5");
  EXPECT_EQ(Error("foo(1)"), "unknown function 'foo' at 1");
  EXPECT_EQ(Error("max(1 2)"), "expected ',' or ')' but found '2' at 7");
  EXPECT_EQ(Error("3 $ 4"), "unexpected '$' at 3");
}

std::string Repeat(const std::string& piece, int count) {
  std::string out;
  for (int i = 0; i < count; ++i) out += piece;
  return out;
}

ExpressionResult Raw(const std::string& text) {
  return Evaluate(text, [](const std::string&) { return std::nullopt; });
}

// The nesting the format allows evaluates; one level more is refused as a limit, whichever way
// the nesting is written (these crashed the parser, issue 16).
TEST(ExpressionTest, NestingUpToTheLimitEvaluatesAndOneMoreIsRefused) {
  const int n = kMaxExpressionDepth;
  EXPECT_EQ(Eval(Repeat("(", n) + "0.3" + Repeat(")", n)), 0.3);
  EXPECT_EQ(Eval(Repeat("abs(", n) + "-2" + Repeat(")", n)), 2.0);
  EXPECT_EQ(Eval(Repeat("1^", n) + "5"), 1.0);
  for (const std::string& text :
       {Repeat("(", n + 1) + "0.3" + Repeat(")", n + 1),
        Repeat("abs(", n + 1) + "-2" + Repeat(")", n + 1), Repeat("1^", n + 1) + "5",
        Repeat("max(1, ", n + 1) + "2" + Repeat(")", n + 1)}) {
    const ExpressionResult r = Raw(text);
    EXPECT_FALSE(r.ok()) << text.substr(0, 20);
    EXPECT_TRUE(r.limit) << r.error;
    EXPECT_NE(r.error.find("nested more than 200 deep"), std::string::npos) << r.error;
  }
}

// Deeper than any stack: refused at the limit, quickly, without recursing further.
TEST(ExpressionTest, HostileNestingIsRefusedWithoutRecursion) {
  const int deep = static_cast<int>(kMaxExpressionLength / 2) - 2;
  for (const std::string& text : {Repeat("(", deep) + "0.3" + Repeat(")", deep),
                                  Repeat("1^", deep) + "1", Repeat("-(", deep / 2) + "1"}) {
    ASSERT_LE(text.size(), kMaxExpressionLength);
    const ExpressionResult r = Raw(text);
    EXPECT_TRUE(r.limit) << r.error;
  }
  // 19 400 parentheses, as the probe found, and a million unary minuses: over the length limit.
  for (const std::string& text :
       {Repeat("(", 19400) + "0.3" + Repeat(")", 19400), Repeat("-", 1000000) + "1"}) {
    const ExpressionResult r = Raw(text);
    EXPECT_TRUE(r.limit);
    EXPECT_NE(r.error.find("more than the limit of 10000"), std::string::npos) << r.error;
  }
}

// Signs are a loop, not a recursion: as many as the length allows.
TEST(ExpressionTest, LongRunsOfSignsEvaluate) {
  EXPECT_EQ(Eval(Repeat("-", 9998) + "1"), 1.0);
  EXPECT_EQ(Eval(Repeat("-", 9999) + "1"), -1.0);
  EXPECT_EQ(Eval(Repeat("+-", 4000) + "2"), 2.0);
  EXPECT_EQ(Eval("-+-+-2 ^ 2"), -4.0);
  const std::string longest = "1" + Repeat(" ", static_cast<int>(kMaxExpressionLength) - 1);
  EXPECT_EQ(Eval(longest), 1.0);
  EXPECT_TRUE(Raw(longest + " ").limit);
}

TEST(ExpressionTest, ReservedNames) {
  EXPECT_TRUE(IsReservedName("pi"));
  EXPECT_TRUE(IsReservedName("deg"));
  EXPECT_TRUE(IsReservedName("atan2"));
  EXPECT_FALSE(IsReservedName("L1"));
}

}  // namespace
}  // namespace gesim::model
