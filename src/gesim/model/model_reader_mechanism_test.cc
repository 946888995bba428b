// The mechanism's sections of a model file (model_reader_mechanism.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "gesim/model/model_reader.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Dump;
using fixture::FirstError;

TEST(ModelReaderTest, WrongArrayLengthMustEqualTheDimension) {
  Diagnostic d =
      FirstError(ReadModelText("gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n  - "
                               "{name: B, at: [0, 0, 1]}\n"));
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.element, "B");
  EXPECT_NE(d.message.find("has 3 entries but the model's dimension is 2"), std::string::npos)
      << d.message;
}

TEST(ModelReaderTest, AngleOfADotConstraintIsStoredAsItsCosine) {
  ReadResult r = ReadModelText(
      "gesim: 1\nconstraints:\n  - {name: right, kind: dot, a: u, b: v, angle: \"pi/3\"}\n"
      "  - {name: flat, kind: dot, a: u, b: v, angle: 0}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.constraints[0].value.value, std::cos(std::numbers::pi / 3));
  EXPECT_EQ(r.model.constraints[0].value.text, "cos(pi/3)");
  EXPECT_EQ(r.model.constraints[1].value.value, 1.0);
  EXPECT_EQ(r.model.constraints[1].value.text, "cos(0)");
  Diagnostic d = FirstError(ReadModelText(
      "gesim: 1\nconstraints:\n  - {name: bad, kind: dot, a: u, b: [A, B], angle: 1}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("only meaningful between two unit vectors"), std::string::npos);
}

TEST(ModelReaderTest, LinearTermsAndOperands) {
  ReadResult r = ReadModelText(
      "gesim: 1\nconstraints:\n"
      "  - {name: Bdef, kind: linear, target: B, base: P, terms: [[b1, u], [0.5, [P, Q]]]}\n"
      "parameters:\n  - {name: b1, value: 2}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  const Constraint& c = r.model.constraints[0];
  EXPECT_EQ(c.target, "B");
  EXPECT_EQ(c.base, "P");
  ASSERT_EQ(c.terms.size(), 2u);
  EXPECT_EQ(c.coefficients[0].value, 2.0);  // parameters are read first, whatever the order
  EXPECT_EQ(c.terms[0].vector, "u");
  EXPECT_EQ(c.terms[1].from, "P");
  EXPECT_EQ(c.terms[1].to, "Q");
  EXPECT_EQ(c.coefficients[1].value, 0.5);
}

}  // namespace
}  // namespace gesim::model
