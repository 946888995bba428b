// The YAML values of a model file (model_reader_values.cc): keys, types, numbers and
// expressions, each refused with its line and a hint.
#include <gtest/gtest.h>

#include <string>

#include "gesim/model/model_reader.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Dump;
using fixture::FirstError;
using fixture::Repeat;

// The circle of kFourBar's first lines with `length` as written.
std::string WithLength(const std::string& length) {
  return "gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n  - {name: B, at: [1, "
         "0]}\nconstraints:\n  - name: c\n    kind: distance\n    points: [A, B]\n    length: \"" +
         length + "\"\n";
}

TEST(ModelReaderTest, TypoInAKeyIsReportedWithItsLineAndTheAllowedKeys) {
  ReadResult r = ReadModelText(
      "gesim: 1\n"
      "constraints:\n"
      "  - {name: crank, kind: distance, points: [A, B], length: 1}\n"
      "  - {name: coupler, kind: distance, points: [B, C], lenght: 2}\n");
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.element, "coupler");
  EXPECT_NE(d.message.find("unknown key 'lenght'"), std::string::npos) << d.message;
  EXPECT_NE(d.hint.find("name, kind, points, length"), std::string::npos) << d.hint;
  // And the required key it replaced is missing.
  ASSERT_EQ(r.diagnostics.size(), 2u) << Dump(r.diagnostics);
  EXPECT_NE(r.diagnostics[1].message.find("needs 'length'"), std::string::npos);
}

TEST(ModelReaderTest, RepeatedKeyIsReported) {
  Diagnostic d =
      FirstError(ReadModelText("gesim: 1\npoints:\n  - {name: A, at: [0, 0, 0], at: [1, 1, 1]}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("appears twice"), std::string::npos) << d.message;
}

TEST(ModelReaderTest, WrongTypesAreReported) {
  Diagnostic d = FirstError(ReadModelText(
      "gesim: 1\nconstraints:\n  - {name: c, kind: distance, points: A, length: 1}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.element, "c");
  EXPECT_NE(d.message.find("'points' must be a list of 2 point names"), std::string::npos)
      << d.message;
  d = FirstError(ReadModelText("gesim: 1\npoints:\n  - {name: A, fixed: [0, [1], 0]}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("must be a number or an expression"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\ndimension: three\n"));
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("whole number"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\npoints: {A: 1}\n"));
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("must be a list"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nsettings: {onFailure: maybe}\n"));
  EXPECT_NE(d.message.find("stop or continue"), std::string::npos);
  d = FirstError(
      ReadModelText("gesim: 1\ndrivers:\n  - {name: d, kind: coordinate, point: P, axis: w, "
                    "law: {type: constant, value: 0}}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("x, y or z"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nconstraints:\n  - {name: c, kind: distanse}\n"));
  EXPECT_NE(d.message.find("unknown constraint kind 'distanse'"), std::string::npos);
  EXPECT_NE(d.hint.find("distance, unit, dot"), std::string::npos);
  d = FirstError(ReadModelText(
      "gesim: 1\ndrivers:\n  - {name: d, kind: distance, points: [A, B], law: {type: sine}}\n"));
  EXPECT_NE(d.message.find("unknown motion law type 'sine'"), std::string::npos);
}

TEST(ModelReaderTest, BadExpressionsAndUnknownParametersAreReported) {
  Diagnostic d = FirstError(
      ReadModelText("gesim: 1\nparameters:\n  - {name: L1, value: 1}\nconstraints:\n"
                    "  - {name: c, kind: distance, points: [A, B], length: \"2*L3\"}\n"));
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.element, "c");
  EXPECT_NE(d.message.find("unknown parameter 'L3'"), std::string::npos) << d.message;
  EXPECT_NE(d.hint.find("define 'L3' under parameters"), std::string::npos) << d.hint;
  d = FirstError(ReadModelText("gesim: 1\nparameters:\n  - {name: L1, value: \"(1 + \"}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("unexpected end of expression"), std::string::npos) << d.message;
}

// The expressions that crashed the reader (issue 16) are refused at their line, with a hint,
// the message quoting only the start of the expression.
TEST(ModelReaderTest, ExpressionLimitsAreLocatedErrors) {
  for (const std::string& expression :
       {Repeat("(", 19400) + "0.3" + Repeat(")", 19400), Repeat("-", 1000000) + "1",
        Repeat("1^", 4000) + "1", Repeat("abs(", 2000) + "1" + Repeat(")", 2000)}) {
    const Diagnostic d = FirstError(ReadModelText(WithLength(expression)));
    EXPECT_EQ(d.line, 10) << d.message.substr(0, 80);
    EXPECT_EQ(d.element, "c");
    EXPECT_TRUE(d.message.find("more than the limit of 10000") != std::string::npos ||
                d.message.find("nested more than 200 deep") != std::string::npos)
        << d.message.substr(0, 200);
    EXPECT_LT(d.message.size(), 200u);
    EXPECT_NE(d.hint.find("split the expression"), std::string::npos) << d.hint;
  }
  ReadResult ok = ReadModelText(WithLength(Repeat("(", 200) + "0.3" + Repeat(")", 200)));
  ASSERT_TRUE(ok.ok()) << Dump(ok.diagnostics);
  EXPECT_EQ(ok.model.constraints[0].length.value, 0.3);
}

}  // namespace
}  // namespace gesim::model
