// Motion laws f(t) of the drivers, evaluated exactly with their first and second derivatives.
#ifndef GESIM_KINEMATICS_MOTION_LAW_H_
#define GESIM_KINEMATICS_MOTION_LAW_H_

#include <vector>

#include "gesim/model/model.h"

namespace gesim::kinematics {

// A value with its first and second time derivatives.
struct Jet {
  double value = 0.0;
  double rate = 0.0;   // d/dt
  double accel = 0.0;  // d2/dt2
};

// A model::MotionLaw prepared for evaluation: a table's natural cubic spline is computed once,
// so Evaluate neither allocates nor fails.
class MotionLaw {
 public:
  MotionLaw() = default;
  // Throws ModelError (no file) when a table has fewer than two knots, knots that do not
  // increase strictly, or times and values of different lengths.
  explicit MotionLaw(const model::MotionLaw& law);

  Jet Evaluate(double t) const;

 private:
  model::MotionLaw::Type type_ = model::MotionLaw::Type::kConstant;
  double a_ = 0.0, b_ = 0.0, c_ = 0.0, d_ = 0.0;  // constant/linear/harmonic parameters
  std::vector<double> coefficients_;              // polynomial
  std::vector<double> knots_, values_, moments_;  // table: spline second derivatives
};

}  // namespace gesim::kinematics

#endif  // GESIM_KINEMATICS_MOTION_LAW_H_
