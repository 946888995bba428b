#include "gesim/kinematics/motion_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gesim/core/error.h"

namespace gesim::kinematics {
namespace {

using Type = model::MotionLaw::Type;

// Central differences of the value and of the rate.
void ExpectDerivativesMatchDifferences(const MotionLaw& f, double t, double tol) {
  const double h = 1e-5;
  const Jet j = f.Evaluate(t);
  const double rate_fd = (f.Evaluate(t + h).value - f.Evaluate(t - h).value) / (2 * h);
  const double accel_fd = (f.Evaluate(t + h).rate - f.Evaluate(t - h).rate) / (2 * h);
  EXPECT_NEAR(j.rate, rate_fd, tol * (1 + std::abs(j.rate))) << "t = " << t;
  EXPECT_NEAR(j.accel, accel_fd, tol * (1 + std::abs(j.accel))) << "t = " << t;
}

model::MotionLaw Table(std::vector<double> t, std::vector<double> v) {
  model::MotionLaw law;
  law.type = Type::kTable;
  for (double x : t) law.times.emplace_back(x);
  for (double x : v) law.values.emplace_back(x);
  return law;
}

TEST(MotionLaw, ConstantAndLinear) {
  model::MotionLaw c;
  c.value = 2.5;
  const Jet jc = MotionLaw(c).Evaluate(7.0);
  EXPECT_EQ(jc.value, 2.5);
  EXPECT_EQ(jc.rate, 0.0);
  EXPECT_EQ(jc.accel, 0.0);
  model::MotionLaw l;
  l.type = Type::kLinear;
  l.value = 1.0;
  l.rate = -3.0;
  const Jet jl = MotionLaw(l).Evaluate(0.5);
  EXPECT_DOUBLE_EQ(jl.value, -0.5);
  EXPECT_DOUBLE_EQ(jl.rate, -3.0);
  EXPECT_EQ(jl.accel, 0.0);
}

TEST(MotionLaw, HarmonicMatchesClosedFormAndDifferences) {
  model::MotionLaw law;
  law.type = Type::kHarmonic;
  law.offset = 0.3;
  law.amplitude = 2.0;
  law.frequency = 2 * std::numbers::pi;
  law.phase = 0.4;
  const MotionLaw f(law);
  for (double t : {0.0, 0.13, 0.5, 1.7}) {
    const double w = 2 * std::numbers::pi;
    const Jet j = f.Evaluate(t);
    EXPECT_NEAR(j.value, 0.3 + 2.0 * std::sin(w * t + 0.4), 1e-14);
    EXPECT_NEAR(j.rate, 2.0 * w * std::cos(w * t + 0.4), 1e-13);
    EXPECT_NEAR(j.accel, -2.0 * w * w * std::sin(w * t + 0.4), 1e-12);
    ExpectDerivativesMatchDifferences(f, t, 1e-7);
  }
}

TEST(MotionLaw, PolynomialMatchesClosedForm) {
  model::MotionLaw law;
  law.type = Type::kPolynomial;
  law.coefficients = {1.0, -2.0, 0.5, 3.0};  // 1 - 2t + 0.5t^2 + 3t^3
  const MotionLaw f(law);
  for (double t : {-1.0, 0.0, 0.7, 2.0}) {
    const Jet j = f.Evaluate(t);
    EXPECT_NEAR(j.value, 1 - 2 * t + 0.5 * t * t + 3 * t * t * t, 1e-13);
    EXPECT_NEAR(j.rate, -2 + t + 9 * t * t, 1e-13);
    EXPECT_NEAR(j.accel, 1 + 18 * t, 1e-13);
    ExpectDerivativesMatchDifferences(f, t, 1e-7);
  }
  model::MotionLaw empty;
  empty.type = Type::kPolynomial;
  EXPECT_EQ(MotionLaw(empty).Evaluate(3.0).value, 0.0);
}

TEST(MotionLaw, TableMatchesAHandComputedSpline) {
  // Knots (0,0), (1,1), (2,0): natural spline has M1 = -3, so S(0.5) = 0.5 + 1.125/6.
  const MotionLaw f(Table({0, 1, 2}, {0, 1, 0}));
  EXPECT_NEAR(f.Evaluate(0.5).value, 0.6875, 1e-15);
  EXPECT_NEAR(f.Evaluate(1.5).value, 0.6875, 1e-15);
  EXPECT_NEAR(f.Evaluate(1.0).accel, -3.0, 1e-14);
  EXPECT_NEAR(f.Evaluate(0.0).accel, 0.0, 1e-14);  // natural end conditions
  EXPECT_NEAR(f.Evaluate(2.0).accel, 0.0, 1e-14);
  // S'(0) = 1 - (2*0 + (-3))/6 = 1.5.
  EXPECT_NEAR(f.Evaluate(0.0).rate, 1.5, 1e-14);
}

TEST(MotionLaw, TableInterpolatesKnotsWithContinuousDerivatives) {
  const std::vector<double> t = {0.0, 0.3, 0.5, 1.1, 1.6, 2.0};
  const std::vector<double> v = {0.0, 0.4, -0.2, 0.9, 1.0, 0.1};
  const MotionLaw f(Table(t, v));
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(f.Evaluate(t[i]).value, v[i], 1e-14);
  const double e = 1e-9;
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    EXPECT_NEAR(f.Evaluate(t[i] - e).rate, f.Evaluate(t[i] + e).rate, 1e-7);
    EXPECT_NEAR(f.Evaluate(t[i] - e).accel, f.Evaluate(t[i] + e).accel, 1e-6);
  }
  for (double x : {0.1, 0.41, 0.8, 1.3, 1.9}) ExpectDerivativesMatchDifferences(f, x, 1e-6);
}

TEST(MotionLaw, TableExtrapolatesLinearly) {
  const MotionLaw f(Table({0, 1, 2}, {0, 1, 0}));
  const Jet left_end = f.Evaluate(0.0);
  const Jet right_end = f.Evaluate(2.0);
  const Jet left = f.Evaluate(-0.5);
  const Jet right = f.Evaluate(3.0);
  EXPECT_NEAR(left.value, left_end.value - 0.5 * left_end.rate, 1e-14);
  EXPECT_NEAR(left.rate, left_end.rate, 1e-14);
  EXPECT_EQ(left.accel, 0.0);
  EXPECT_NEAR(right.value, right_end.value + right_end.rate, 1e-14);
  EXPECT_NEAR(right.rate, -1.5, 1e-14);  // by symmetry with S'(0) = 1.5
  EXPECT_EQ(right.accel, 0.0);
}

TEST(MotionLaw, TableOfLinearDataIsExactlyLinear) {
  const MotionLaw f(Table({0, 0.5, 2, 3}, {1, 2, 5, 7}));
  for (double x : {-1.0, 0.2, 1.0, 2.5, 4.0}) {
    const Jet j = f.Evaluate(x);
    EXPECT_NEAR(j.value, 1 + 2 * x, 1e-13);
    EXPECT_NEAR(j.rate, 2.0, 1e-13);
    EXPECT_NEAR(j.accel, 0.0, 1e-12);
  }
}

TEST(MotionLaw, TwoKnotTableIsAStraightLine) {
  const MotionLaw f(Table({1, 3}, {2, 6}));
  EXPECT_DOUBLE_EQ(f.Evaluate(2.0).value, 4.0);
  EXPECT_DOUBLE_EQ(f.Evaluate(0.0).value, 0.0);
  EXPECT_DOUBLE_EQ(f.Evaluate(2.0).rate, 2.0);
}

TEST(MotionLaw, RejectsBadTables) {
  EXPECT_THROW(MotionLaw(Table({0}, {1})), ModelError);
  EXPECT_THROW(MotionLaw(Table({0, 1}, {1})), ModelError);
  EXPECT_THROW(MotionLaw(Table({0, 1, 1}, {1, 2, 3})), ModelError);
  auto bad = Table({0, 2, 1}, {1, 2, 3});
  bad.where.line = 17;
  try {
    MotionLaw{bad};
    FAIL() << "decreasing knots accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.line(), 17);
  }
}

}  // namespace
}  // namespace gesim::kinematics
