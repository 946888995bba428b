#include "gesim/mechanisms/builder.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace gesim::mechanisms {

namespace {

std::vector<model::Scalar> Scalars(const std::vector<double>& values) {
  return std::vector<model::Scalar>(values.begin(), values.end());
}

}  // namespace

model::MotionLaw ConstantLaw(double value) {
  model::MotionLaw law;
  law.type = model::MotionLaw::Type::kConstant;
  law.value = value;
  return law;
}

model::MotionLaw LinearLaw(double value, double rate) {
  model::MotionLaw law;
  law.type = model::MotionLaw::Type::kLinear;
  law.value = value;
  law.rate = rate;
  return law;
}

model::MotionLaw HarmonicLaw(double offset, double amplitude, double frequency, double phase) {
  model::MotionLaw law;
  law.type = model::MotionLaw::Type::kHarmonic;
  law.offset = offset;
  law.amplitude = amplitude;
  law.frequency = frequency;
  law.phase = phase;
  return law;
}

LawValue EvaluateLaw(const model::MotionLaw& law, double t) {
  switch (law.type) {
    case model::MotionLaw::Type::kConstant:
      return {law.value.value, 0.0, 0.0};
    case model::MotionLaw::Type::kLinear:
      return {law.value.value + law.rate.value * t, law.rate.value, 0.0};
    case model::MotionLaw::Type::kHarmonic: {
      const double a = law.amplitude.value, w = law.frequency.value;
      const double arg = w * t + law.phase.value;
      return {law.offset.value + a * std::sin(arg), a * w * std::cos(arg),
              -a * w * w * std::sin(arg)};
    }
    default:
      break;
  }
  throw std::logic_error("EvaluateLaw: the generators use constant, linear and harmonic laws only");
}

model::Operand VectorOperand(const std::string& vector) {
  model::Operand op;
  op.vector = vector;
  return op;
}

model::Operand PointDifference(const std::string& from, const std::string& to) {
  model::Operand op;
  op.from = from;
  op.to = to;
  return op;
}

ModelBuilder::ModelBuilder(std::string name, std::string description, int dimension) {
  model_.name = std::move(name);
  model_.description = std::move(description);
  model_.dimension = dimension;
}

void ModelBuilder::AddCoordinateOwner(const std::string& name, bool fixed,
                                      const std::vector<double>& at) {
  if (static_cast<int>(at.size()) != model_.dimension) {
    throw std::logic_error(model_.name + ": '" + name + "' needs " +
                           std::to_string(model_.dimension) + " coordinates");
  }
  for (double v : at) {
    if (!std::isfinite(v)) throw std::logic_error(model_.name + ": '" + name + "' is not finite");
  }
  if (!point_is_fixed_.emplace(name, fixed).second) {
    throw std::logic_error(model_.name + ": duplicate point or vector '" + name + "'");
  }
}

void ModelBuilder::FixedPoint(const std::string& name, const std::vector<double>& at) {
  AddCoordinateOwner(name, true, at);
  model_.points.push_back({name, Scalars(at), true, {}});
}

void ModelBuilder::UnknownPoint(const std::string& name, const std::vector<double>& at) {
  AddCoordinateOwner(name, false, at);
  model_.points.push_back({name, Scalars(at), false, {}});
}

void ModelBuilder::FixedVector(const std::string& name, const std::vector<double>& at) {
  AddCoordinateOwner(name, true, at);
  model_.vectors.push_back({name, Scalars(at), true, {}});
}

void ModelBuilder::UnknownVector(const std::string& name, const std::vector<double>& at) {
  AddCoordinateOwner(name, false, at);
  model_.vectors.push_back({name, Scalars(at), false, {}});
}

void ModelBuilder::AddElementName(const std::string& name, int equations) {
  if (!equation_count_.emplace(name, equations).second) {
    throw std::logic_error(model_.name + ": duplicate constraint or driver '" + name + "'");
  }
}

void ModelBuilder::Distance(const std::string& name, const std::string& from, const std::string& to,
                            double length) {
  AddElementName(name, 1);
  model::Constraint c;
  c.name = name;
  c.kind = model::Constraint::Kind::kDistance;
  c.points = {from, to};
  c.length = length;
  model_.constraints.push_back(std::move(c));
}

void ModelBuilder::Unit(const std::string& name, const std::string& vector) {
  AddElementName(name, 1);
  model::Constraint c;
  c.name = name;
  c.kind = model::Constraint::Kind::kUnit;
  c.vectors = {vector};
  model_.constraints.push_back(std::move(c));
}

void ModelBuilder::Dot(const std::string& name, const model::Operand& a, const model::Operand& b,
                       double value) {
  AddElementName(name, 1);
  model::Constraint c;
  c.name = name;
  c.kind = model::Constraint::Kind::kDot;
  c.a = a;
  c.b = b;
  c.value = value;
  model_.constraints.push_back(std::move(c));
}

void ModelBuilder::Linear(const std::string& name, const std::string& target,
                          const std::string& base, const std::vector<double>& coefficients,
                          const std::vector<model::Operand>& terms) {
  if (coefficients.size() != terms.size()) {
    throw std::logic_error(model_.name + ": '" + name + "' has unmatched coefficients and terms");
  }
  AddElementName(name, model_.dimension);
  model::Constraint c;
  c.name = name;
  c.kind = model::Constraint::Kind::kLinear;
  c.target = target;
  c.base = base;
  c.coefficients = Scalars(coefficients);
  c.terms = terms;
  model_.constraints.push_back(std::move(c));
}

void ModelBuilder::CoordinateDriver(const std::string& name, const std::string& point, int axis,
                                    const model::MotionLaw& law) {
  AddElementName(name, 1);
  model::Driver d;
  d.name = name;
  d.kind = model::Driver::Kind::kCoordinate;
  d.point = point;
  d.axis = axis;
  d.law = law;
  model_.drivers.push_back(std::move(d));
}

void ModelBuilder::DistanceDriver(const std::string& name, const std::string& from,
                                  const std::string& to, const model::MotionLaw& law) {
  AddElementName(name, 1);
  model::Driver d;
  d.name = name;
  d.kind = model::Driver::Kind::kDistance;
  d.points = {from, to};
  d.law = law;
  model_.drivers.push_back(std::move(d));
}

void ModelBuilder::AngleDriver(const std::string& name, const model::Operand& a,
                               const model::Operand& b, const std::string& rotation_axis,
                               const model::MotionLaw& law) {
  AddElementName(name, 1);
  model::Driver d;
  d.name = name;
  d.kind = model::Driver::Kind::kAngle;
  d.a = a;
  d.b = b;
  d.rotation_axis = rotation_axis;
  d.law = law;
  model_.drivers.push_back(std::move(d));
}

void ModelBuilder::OrientationDriver(const std::string& name, const std::vector<std::string>& frame,
                                     const model::MotionLaw& roll, const model::MotionLaw& pitch,
                                     const model::MotionLaw& yaw) {
  if (frame.size() != 3) throw std::logic_error(model_.name + ": '" + name + "' needs 3 vectors");
  AddElementName(name, 3);
  model::Driver d;
  d.name = name;
  d.kind = model::Driver::Kind::kOrientation;
  d.vectors = frame;
  d.roll = roll;
  d.pitch = pitch;
  d.yaw = yaw;
  model_.drivers.push_back(std::move(d));
}

void ModelBuilder::Group(const std::string& name, const std::vector<std::string>& unknowns,
                         const std::vector<std::string>& equations) {
  model::Group g;
  g.name = name;
  g.unknowns = unknowns;
  g.equations = equations;
  model_.groups.push_back(std::move(g));
}

void ModelBuilder::Connect(const std::string& from, const std::string& to) {
  model::Connection c;
  c.from = from;
  c.to = to;
  model_.connections.push_back(std::move(c));
}

void ModelBuilder::DistanceOutput(const std::string& name, const std::string& from,
                                  const std::string& to) {
  model::Output o;
  o.name = name;
  o.kind = model::Output::Kind::kDistance;
  o.points = {from, to};
  model_.outputs.push_back(std::move(o));
}

void ModelBuilder::CoordinateOutput(const std::string& name, const std::string& point, int axis) {
  model::Output o;
  o.name = name;
  o.kind = model::Output::Kind::kCoordinate;
  o.point = point;
  o.axis = axis;
  model_.outputs.push_back(std::move(o));
}

void ModelBuilder::AngleOutput(const std::string& name, const model::Operand& a,
                               const model::Operand& b) {
  model::Output o;
  o.name = name;
  o.kind = model::Output::Kind::kAngle;
  o.a = a;
  o.b = b;
  model_.outputs.push_back(std::move(o));
}

void ModelBuilder::Time(double t_end, double t_incr) {
  model_.settings.t_end = t_end;
  model_.settings.t_incr = t_incr;
}

model::Model ModelBuilder::Finish() {
  const std::string& m = model_.name;
  auto fail = [&m](const std::string& what) { throw std::logic_error(m + ": " + what); };
  auto known = [this](const std::string& name) { return point_is_fixed_.count(name) > 0; };
  auto check_operand = [&](const model::Operand& op, const std::string& where) {
    if (op.is_vector() ? !known(op.vector) : !(known(op.from) && known(op.to))) {
      fail("'" + where + "' refers to an unknown point or vector");
    }
  };
  auto check_names = [&](const std::vector<std::string>& names, const std::string& where) {
    for (const std::string& n : names) {
      if (!known(n)) fail("'" + where + "' refers to unknown '" + n + "'");
    }
  };
  for (const model::Constraint& c : model_.constraints) {
    check_names(c.points, c.name);
    check_names(c.vectors, c.name);
    if (c.kind == model::Constraint::Kind::kDot) {
      check_operand(c.a, c.name);
      check_operand(c.b, c.name);
    }
    if (c.kind == model::Constraint::Kind::kLinear) {
      check_names({c.target}, c.name);
      if (!c.base.empty()) check_names({c.base}, c.name);
      for (const model::Operand& t : c.terms) check_operand(t, c.name);
    }
  }
  for (const model::Driver& d : model_.drivers) {
    check_names(d.points, d.name);
    check_names(d.vectors, d.name);
    if (d.kind == model::Driver::Kind::kCoordinate) check_names({d.point}, d.name);
    if (d.kind == model::Driver::Kind::kAngle) {
      check_operand(d.a, d.name);
      check_operand(d.b, d.name);
      if (!d.rotation_axis.empty()) check_names({d.rotation_axis}, d.name);
    }
  }
  for (const model::Output& o : model_.outputs) {
    check_names(o.points, o.name);
    if (o.kind == model::Output::Kind::kCoordinate) check_names({o.point}, o.name);
    if (o.kind == model::Output::Kind::kAngle) {
      check_operand(o.a, o.name);
      check_operand(o.b, o.name);
    }
  }

  // Every unknown and every equation in exactly one group; every group square.
  std::map<std::string, int> unknown_owner_count, equation_owner_count;
  std::set<std::string> group_names;
  for (const model::Group& g : model_.groups) {
    if (!group_names.insert(g.name).second) fail("duplicate group '" + g.name + "'");
    int coordinates = 0, equations = 0;
    for (const std::string& u : g.unknowns) {
      auto it = point_is_fixed_.find(u);
      if (it == point_is_fixed_.end() || it->second) {
        fail("group '" + g.name + "' owns '" + u + "', which is not an unknown");
      }
      ++unknown_owner_count[u];
      coordinates += model_.dimension;
    }
    for (const std::string& e : g.equations) {
      auto it = equation_count_.find(e);
      if (it == equation_count_.end()) {
        fail("group '" + g.name + "' owns unknown equation '" + e + "'");
      }
      ++equation_owner_count[e];
      equations += it->second;
    }
    if (coordinates > equations) {  // more equations: redundant constraints, least squares
      fail("group '" + g.name + "' has " + std::to_string(coordinates) + " coordinates and only " +
           std::to_string(equations) + " equations");
    }
  }
  for (const auto& [name, fixed] : point_is_fixed_) {
    if (!fixed && unknown_owner_count[name] != 1) {
      fail("unknown '" + name + "' is in " + std::to_string(unknown_owner_count[name]) + " groups");
    }
  }
  for (const auto& [name, count] : equation_count_) {
    if (equation_owner_count[name] != 1) {
      fail("equation '" + name + "' is in " + std::to_string(equation_owner_count[name]) +
           " groups");
    }
  }
  for (const model::Connection& c : model_.connections) {
    if (group_names.count(c.from) == 0 || group_names.count(c.to) == 0) {
      fail("connection " + c.from + " -> " + c.to + " names an unknown group");
    }
  }
  return model_;
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace gesim::mechanisms
