// Building a mechanism model in code: elements added by name with plain numbers, and a final
// self-check (square groups, every unknown and equation in exactly one group, known names) that
// catches a generator bug before the model reaches the user.
#ifndef GESIM_MECHANISMS_BUILDER_H_
#define GESIM_MECHANISMS_BUILDER_H_

#include <map>
#include <string>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::mechanisms {

model::MotionLaw ConstantLaw(double value);
model::MotionLaw LinearLaw(double value, double rate);
// offset + amplitude * sin(frequency * t + phase), frequency in rad/s.
model::MotionLaw HarmonicLaw(double offset, double amplitude, double frequency, double phase);

// Value, first and second derivative of a constant, linear or harmonic law at t (the generators
// use it to place the mechanism at t = 0 and to sample the prescribed motion).
struct LawValue {
  double value = 0.0, rate = 0.0, acceleration = 0.0;
};
LawValue EvaluateLaw(const model::MotionLaw& law, double t);

model::Operand VectorOperand(const std::string& vector);
model::Operand PointDifference(const std::string& from, const std::string& to);  // to - from

class ModelBuilder {
 public:
  ModelBuilder(std::string name, std::string description, int dimension);

  void FixedPoint(const std::string& name, const std::vector<double>& at);
  void UnknownPoint(const std::string& name, const std::vector<double>& at);
  void FixedVector(const std::string& name, const std::vector<double>& at);
  void UnknownVector(const std::string& name, const std::vector<double>& at);

  void Distance(const std::string& name, const std::string& from, const std::string& to,
                double length);
  void Unit(const std::string& name, const std::string& vector);
  void Dot(const std::string& name, const model::Operand& a, const model::Operand& b, double value);
  // target = base + sum coefficients[k] * terms[k]
  void Linear(const std::string& name, const std::string& target, const std::string& base,
              const std::vector<double>& coefficients, const std::vector<model::Operand>& terms);

  void CoordinateDriver(const std::string& name, const std::string& point, int axis,
                        const model::MotionLaw& law);
  void DistanceDriver(const std::string& name, const std::string& from, const std::string& to,
                      const model::MotionLaw& law);
  // rotation_axis: a fixed vector in 3D, empty in 2D.
  void AngleDriver(const std::string& name, const model::Operand& a, const model::Operand& b,
                   const std::string& rotation_axis, const model::MotionLaw& law);
  void OrientationDriver(const std::string& name, const std::vector<std::string>& frame,
                         const model::MotionLaw& roll, const model::MotionLaw& pitch,
                         const model::MotionLaw& yaw);

  void Group(const std::string& name, const std::vector<std::string>& unknowns,
             const std::vector<std::string>& equations);
  void Connect(const std::string& from, const std::string& to);

  void DistanceOutput(const std::string& name, const std::string& from, const std::string& to);
  void CoordinateOutput(const std::string& name, const std::string& point, int axis);
  void AngleOutput(const std::string& name, const model::Operand& a, const model::Operand& b);

  void Time(double t_end, double t_incr);

  // The model, after the self-check; throws std::logic_error naming what is inconsistent.
  model::Model Finish();

 private:
  void AddElementName(const std::string& name, int equations);
  void AddCoordinateOwner(const std::string& name, bool fixed, const std::vector<double>& at);

  model::Model model_;
  std::map<std::string, int> equation_count_;   // constraint/driver -> scalar equations
  std::map<std::string, bool> point_is_fixed_;  // point/vector -> fixed
};

// A number as the generators' messages print it (six significant digits).
std::string FormatNumber(double v);

}  // namespace gesim::mechanisms

#endif  // GESIM_MECHANISMS_BUILDER_H_
