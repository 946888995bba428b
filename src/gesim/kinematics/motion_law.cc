#include "gesim/kinematics/motion_law.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "gesim/core/error.h"

namespace gesim::kinematics {

using Type = model::MotionLaw::Type;

MotionLaw::MotionLaw(const model::MotionLaw& law) : type_(law.type) {
  switch (law.type) {
    case Type::kConstant:
      a_ = law.value.value;
      break;
    case Type::kLinear:
      a_ = law.value.value;
      b_ = law.rate.value;
      break;
    case Type::kHarmonic:
      a_ = law.offset.value;
      b_ = law.amplitude.value;
      c_ = law.frequency.value;
      d_ = law.phase.value;
      break;
    case Type::kPolynomial:
      for (const auto& s : law.coefficients) coefficients_.push_back(s.value);
      break;
    case Type::kTable: {
      const int line = law.where.line;
      if (law.times.size() != law.values.size()) {
        throw ModelError("", line, "",
                         "a table motion law needs as many values as times (" +
                             std::to_string(law.times.size()) + " times, " +
                             std::to_string(law.values.size()) + " values)");
      }
      if (law.times.size() < 2) {
        throw ModelError("", line, "", "a table motion law needs at least two knots");
      }
      for (size_t i = 0; i < law.times.size(); ++i) {
        knots_.push_back(law.times[i].value);
        values_.push_back(law.values[i].value);
        if (i > 0 && !(knots_[i] > knots_[i - 1])) {
          throw ModelError("", line, "", "the times of a table motion law must increase strictly");
        }
      }
      // Natural cubic spline: tridiagonal system for the second derivatives M_i with
      // M_0 = M_{n-1} = 0 (Thomas algorithm; diagonally dominant, no pivoting needed).
      const size_t n = knots_.size();
      moments_.assign(n, 0.0);
      if (n > 2) {
        std::vector<double> diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
        for (size_t i = 1; i + 1 < n; ++i) {
          const double h0 = knots_[i] - knots_[i - 1];
          const double h1 = knots_[i + 1] - knots_[i];
          diag[i] = 2.0 * (h0 + h1);
          upper[i] = h1;
          rhs[i] = 6.0 * ((values_[i + 1] - values_[i]) / h1 - (values_[i] - values_[i - 1]) / h0);
        }
        // Forward elimination over rows 1..n-2 (row i's lower entry is h0 = knots_[i]-knots_[i-1]).
        for (size_t i = 2; i + 1 < n; ++i) {
          const double lower = knots_[i] - knots_[i - 1];
          const double m = lower / diag[i - 1];
          diag[i] -= m * upper[i - 1];
          rhs[i] -= m * rhs[i - 1];
        }
        for (size_t i = n - 2; i >= 1; --i) {
          moments_[i] = (rhs[i] - upper[i] * moments_[i + 1]) / diag[i];
        }
      }
      break;
    }
  }
}

Jet MotionLaw::Evaluate(double t) const {
  switch (type_) {
    case Type::kConstant:
      return {a_, 0.0, 0.0};
    case Type::kLinear:
      return {a_ + b_ * t, b_, 0.0};
    case Type::kHarmonic: {
      const double s = std::sin(c_ * t + d_);
      const double c = std::cos(c_ * t + d_);
      return {a_ + b_ * s, b_ * c_ * c, -b_ * c_ * c_ * s};
    }
    case Type::kPolynomial: {
      // Horner for p, p', p''.
      double p = 0.0, dp = 0.0, ddp = 0.0;
      for (size_t k = coefficients_.size(); k-- > 0;) {
        ddp = ddp * t + 2.0 * dp;
        dp = dp * t + p;
        p = p * t + coefficients_[k];
      }
      return {p, dp, ddp};
    }
    case Type::kTable: {
      const size_t n = knots_.size();
      // Interval [i, i+1] holding t (clamped to the end intervals).
      size_t i;
      if (t <= knots_.front()) {
        i = 0;
      } else if (t >= knots_.back()) {
        i = n - 2;
      } else {
        i = static_cast<size_t>(std::upper_bound(knots_.begin(), knots_.end(), t) -
                                knots_.begin()) -
            1;
      }
      const double h = knots_[i + 1] - knots_[i];
      const double m0 = moments_[i], m1 = moments_[i + 1];
      const double y0 = values_[i], y1 = values_[i + 1];
      const double a = (knots_[i + 1] - t) / h;  // weight of knot i
      const double b = (t - knots_[i]) / h;      // weight of knot i+1
      if (t < knots_.front() || t > knots_.back()) {
        const bool left = t < knots_.front();
        const double tk = left ? knots_[i] : knots_[i + 1];
        const double yk = left ? y0 : y1;
        // S'(t) = (y1-y0)/h - h/6 * ((3a^2-1) m0 - (3b^2-1) m1), at a = 1 (left) or b = 1 (right).
        const double dk = left ? (y1 - y0) / h - h / 6.0 * (2.0 * m0 + m1)
                               : (y1 - y0) / h + h / 6.0 * (m0 + 2.0 * m1);
        return {yk + dk * (t - tk), dk, 0.0};
      }
      const double value =
          a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
      const double rate =
          (y1 - y0) / h - h / 6.0 * ((3.0 * a * a - 1.0) * m0 - (3.0 * b * b - 1.0) * m1);
      const double accel = a * m0 + b * m1;
      return {value, rate, accel};
    }
  }
  return {};
}

}  // namespace gesim::kinematics
