// Hyper-dual numbers x = a + b e1 + c e2 + d e1e2 (e1^2 = e2^2 = 0, e1e2 != 0): evaluating a
// function at t + e1 + e2 gives its value, its first derivative (twice) and its second
// derivative exactly, with no step size. The tests use them to differentiate closed forms, as a
// method independent of the solver's velocity and acceleration equations. Works as an Eigen
// scalar (NumTraits below), so rotations can be built with Eigen::AngleAxis.
#ifndef GESIM_MECHANISMS_TESTING_HYPER_DUAL_H_
#define GESIM_MECHANISMS_TESTING_HYPER_DUAL_H_

#include <Eigen/Core>
#include <cmath>

namespace gesim::mechanisms::testing {

struct HyperDual {
  double v = 0.0;    // value
  double d1 = 0.0;   // e1 part
  double d2 = 0.0;   // e2 part
  double d12 = 0.0;  // e1e2 part

  HyperDual() = default;
  HyperDual(double value) : v(value) {}  // NOLINT(google-explicit-constructor): constants
  HyperDual(double value, double e1, double e2, double e12) : v(value), d1(e1), d2(e2), d12(e12) {}

  // The independent variable at t: derivatives of f(Variable(t)) are f'(t) (d1) and f''(t) (d12).
  static HyperDual Variable(double t) { return {t, 1.0, 1.0, 0.0}; }
  double value() const { return v; }
  double first() const { return d1; }
  double second() const { return d12; }

  HyperDual& operator+=(const HyperDual& o) { return *this = *this + o; }
  HyperDual& operator-=(const HyperDual& o) { return *this = *this - o; }
  HyperDual& operator*=(const HyperDual& o) { return *this = *this * o; }
  HyperDual& operator/=(const HyperDual& o) { return *this = *this / o; }

  friend HyperDual operator+(const HyperDual& a, const HyperDual& b) {
    return {a.v + b.v, a.d1 + b.d1, a.d2 + b.d2, a.d12 + b.d12};
  }
  friend HyperDual operator-(const HyperDual& a, const HyperDual& b) {
    return {a.v - b.v, a.d1 - b.d1, a.d2 - b.d2, a.d12 - b.d12};
  }
  friend HyperDual operator-(const HyperDual& a) { return {-a.v, -a.d1, -a.d2, -a.d12}; }
  friend HyperDual operator*(const HyperDual& a, const HyperDual& b) {
    return {a.v * b.v, a.v * b.d1 + a.d1 * b.v, a.v * b.d2 + a.d2 * b.v,
            a.v * b.d12 + a.d1 * b.d2 + a.d2 * b.d1 + a.d12 * b.v};
  }
  friend HyperDual operator/(const HyperDual& a, const HyperDual& b) {
    return a * Apply(b, 1.0 / b.v, -1.0 / (b.v * b.v), 2.0 / (b.v * b.v * b.v));
  }
  friend bool operator<(const HyperDual& a, const HyperDual& b) { return a.v < b.v; }
  friend bool operator>(const HyperDual& a, const HyperDual& b) { return a.v > b.v; }
  friend bool operator<=(const HyperDual& a, const HyperDual& b) { return a.v <= b.v; }
  friend bool operator>=(const HyperDual& a, const HyperDual& b) { return a.v >= b.v; }
  friend bool operator==(const HyperDual& a, const HyperDual& b) { return a.v == b.v; }
  friend bool operator!=(const HyperDual& a, const HyperDual& b) { return a.v != b.v; }

  // f(x) from f(x.v), f'(x.v), f''(x.v).
  static HyperDual Apply(const HyperDual& x, double f, double df, double ddf) {
    return {f, df * x.d1, df * x.d2, df * x.d12 + ddf * x.d1 * x.d2};
  }
};

inline HyperDual sin(const HyperDual& x) {
  return HyperDual::Apply(x, std::sin(x.v), std::cos(x.v), -std::sin(x.v));
}
inline HyperDual cos(const HyperDual& x) {
  return HyperDual::Apply(x, std::cos(x.v), -std::sin(x.v), -std::cos(x.v));
}
inline HyperDual sqrt(const HyperDual& x) {
  const double s = std::sqrt(x.v);
  return HyperDual::Apply(x, s, 0.5 / s, -0.25 / (s * x.v));
}
inline HyperDual atan(const HyperDual& x) {
  const double q = 1.0 / (1.0 + x.v * x.v);
  return HyperDual::Apply(x, std::atan(x.v), q, -2.0 * x.v * q * q);
}
// atan2(y, x) = atan2(y0, x0) + atan((x0 y - y0 x) / (x0 x + y0 y)): the correction vanishes at
// the value, so its derivatives are those of the angle, with no branch cut near the value.
inline HyperDual atan2(const HyperDual& y, const HyperDual& x) {
  const HyperDual w = (x.v * y - y.v * x) / (x.v * x + y.v * y);
  return std::atan2(y.v, x.v) + atan(w);
}
inline HyperDual abs(const HyperDual& x) { return x.v < 0.0 ? -x : x; }

}  // namespace gesim::mechanisms::testing

namespace Eigen {
template <>
struct NumTraits<gesim::mechanisms::testing::HyperDual> : NumTraits<double> {
  using Real = gesim::mechanisms::testing::HyperDual;
  using NonInteger = gesim::mechanisms::testing::HyperDual;
  using Nested = gesim::mechanisms::testing::HyperDual;
  using Literal = gesim::mechanisms::testing::HyperDual;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 4,
    AddCost = 4,
    MulCost = 10
  };
  static Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
};
}  // namespace Eigen

#endif  // GESIM_MECHANISMS_TESTING_HYPER_DUAL_H_
