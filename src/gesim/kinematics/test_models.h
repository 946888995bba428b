// Small models built in C++ for the kinematics tests (test-only header).
#ifndef GESIM_KINEMATICS_TEST_MODELS_H_
#define GESIM_KINEMATICS_TEST_MODELS_H_

#include <cmath>
#include <string>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::kinematics::testing {

inline model::Point MakePoint(const std::string& name, std::vector<double> at, bool fixed,
                              int line = 0) {
  model::Point p;
  p.name = name;
  for (double x : at) p.at.emplace_back(x);
  p.fixed = fixed;
  p.where.line = line;
  return p;
}

inline model::Constraint Distance(const std::string& name, const std::string& p0,
                                  const std::string& p1, double length, int line = 0) {
  model::Constraint c;
  c.name = name;
  c.kind = model::Constraint::Kind::kDistance;
  c.points = {p0, p1};
  c.length = length;
  c.where.line = line;
  return c;
}

inline model::Constraint Unit(const std::string& name, const std::string& v, int line = 0) {
  model::Constraint c;
  c.name = name;
  c.kind = model::Constraint::Kind::kUnit;
  c.vectors = {v};
  c.where.line = line;
  return c;
}

inline model::Operand Vec(const std::string& v) { return model::Operand{v, "", ""}; }
inline model::Operand Diff(const std::string& from, const std::string& to) {
  return model::Operand{"", from, to};
}

inline model::Constraint Dot(const std::string& name, model::Operand a, model::Operand b,
                             double value, int line = 0) {
  model::Constraint c;
  c.name = name;
  c.kind = model::Constraint::Kind::kDot;
  c.a = std::move(a);
  c.b = std::move(b);
  c.value = value;
  c.where.line = line;
  return c;
}

inline model::MotionLaw Polynomial(std::vector<double> coefficients) {
  model::MotionLaw law;
  law.type = model::MotionLaw::Type::kPolynomial;
  for (double c : coefficients) law.coefficients.emplace_back(c);
  return law;
}

inline model::MotionLaw Harmonic(double offset, double amplitude, double frequency, double phase) {
  model::MotionLaw law;
  law.type = model::MotionLaw::Type::kHarmonic;
  law.offset = offset;
  law.amplitude = amplitude;
  law.frequency = frequency;
  law.phase = phase;
  return law;
}

inline model::MotionLaw Linear(double value, double rate) {
  model::MotionLaw law;
  law.type = model::MotionLaw::Type::kLinear;
  law.value = value;
  law.rate = rate;
  return law;
}

inline model::Driver CoordinateDriver(const std::string& name, const std::string& point, int axis,
                                      model::MotionLaw law, int line = 0) {
  model::Driver d;
  d.name = name;
  d.kind = model::Driver::Kind::kCoordinate;
  d.point = point;
  d.axis = axis;
  d.law = std::move(law);
  d.where.line = line;
  return d;
}

inline model::Group MakeGroup(const std::string& name, std::vector<std::string> unknowns,
                              std::vector<std::string> equations, int line = 0) {
  model::Group g;
  g.name = name;
  g.unknowns = std::move(unknowns);
  g.equations = std::move(equations);
  g.where.line = line;
  return g;
}

// The model with every unknown and equation in one explicit group "global" (a model without
// groups is decomposed automatically instead).
inline model::Model OneGroup(model::Model m) {
  model::Group g;
  g.name = "global";
  for (const auto* list : {&m.points, &m.vectors}) {
    for (const auto& p : *list) {
      if (!p.fixed) g.unknowns.push_back(p.name);
    }
  }
  for (const auto& c : m.constraints) g.equations.push_back(c.name);
  for (const auto& d : m.drivers) g.equations.push_back(d.name);
  m.groups = {g};
  m.connections.clear();
  return m;
}

// Planar slider-crank: crank A-B (A fixed at the origin) of length r driven by the angle law
// phi(t) from the fixed x axis; rod B-C of length l; slider C on the line y = e (dot constraint
// with the fixed normal n = (0, 1)). Groups crank {B} -> rod {C} unless `grouped` is false.
// Lines: A 10, ex 11, n 12, B 13, C 14, crank 20, rod 21, slider 22, phi 30, groups 40, 41.
struct SliderCrankParameters {
  double r = 1.0;
  double l = 2.5;
  double e = 0.3;
  model::MotionLaw phi = Polynomial({0.3, 2.0, 1.5});  // rad
  double t_end = 1.0;
  double t_incr = 1e-3;
  bool grouped = true;
};

inline model::Model SliderCrank(const SliderCrankParameters& p = {}) {
  model::Model m;
  m.name = "slider-crank";
  m.dimension = 2;
  const double phi0 = p.phi.type == model::MotionLaw::Type::kPolynomial
                          ? p.phi.coefficients[0].value
                          : p.phi.value.value;
  const double bx = p.r * std::cos(phi0), by = p.r * std::sin(phi0);
  const double cx = bx + std::sqrt(p.l * p.l - (by - p.e) * (by - p.e));
  m.points.push_back(MakePoint("A", {0.0, 0.0}, true, 10));
  m.vectors.push_back(MakePoint("ex", {1.0, 0.0}, true, 11));
  m.vectors.push_back(MakePoint("n", {0.0, 1.0}, true, 12));
  // Rough initial guesses: the assembly at t = 0 must find the configuration.
  m.points.push_back(MakePoint("B", {bx + 0.05, by - 0.04}, false, 13));
  m.points.push_back(MakePoint("C", {cx - 0.1, p.e + 0.05}, false, 14));
  m.constraints.push_back(Distance("crank", "A", "B", p.r, 20));
  m.constraints.push_back(Distance("rod", "B", "C", p.l, 21));
  m.constraints.push_back(Dot("slider", Diff("A", "C"), Vec("n"), p.e, 22));
  model::Driver d;
  d.name = "phi";
  d.kind = model::Driver::Kind::kAngle;
  d.a = Vec("ex");
  d.b = Diff("A", "B");
  d.law = p.phi;
  d.where.line = 30;
  m.drivers.push_back(d);
  if (p.grouped) {
    m.groups.push_back(MakeGroup("crank", {"B"}, {"crank", "phi"}, 40));
    m.groups.push_back(MakeGroup("rod", {"C"}, {"rod", "slider"}, 41));
    m.connections.push_back({"crank", "rod", {}});
  }
  model::Output o;
  o.name = "piston";
  o.kind = model::Output::Kind::kCoordinate;
  o.point = "C";
  o.axis = 0;
  m.outputs.push_back(o);
  model::Output len;
  len.name = "AC";
  len.kind = model::Output::Kind::kDistance;
  len.points = {"A", "C"};
  m.outputs.push_back(len);
  model::Output ang;
  ang.name = "crank_angle";
  ang.kind = model::Output::Kind::kAngle;
  ang.a = Vec("ex");
  ang.b = Diff("A", "B");
  m.outputs.push_back(ang);
  m.settings.t_end = p.t_end;
  m.settings.t_incr = p.t_incr;
  return m;
}

// Planar point C on the unit circle about the fixed origin O, its x prescribed by `law`:
// one group {C} of two equations (distance, coordinate driver x). Lines: C 5, radius 6, drive 7.
inline model::Model CircleDriven(model::MotionLaw law, std::vector<double> guess, double t_end,
                                 double t_incr) {
  model::Model m;
  m.name = "circle";
  m.dimension = 2;
  m.points.push_back(MakePoint("O", {0.0, 0.0}, true, 4));
  m.points.push_back(MakePoint("C", guess, false, 5));
  m.constraints.push_back(Distance("radius", "O", "C", 1.0, 6));
  m.drivers.push_back(CoordinateDriver("drive", "C", 0, std::move(law), 7));
  m.groups.push_back(MakeGroup("circle", {"C"}, {"radius", "drive"}, 8));
  m.settings.t_end = t_end;
  m.settings.t_incr = t_incr;
  return m;
}

// A spatial rigid body (point P and orthonormal frame u v w) whose pose is prescribed
// (coordinate drivers on P, an orientation driver on the frame): the terminal group of 12
// coordinates. A point Q fixed on the body by a linear combination (group "tool"), and a point S
// hanging from the fixed point G and from Q (group "arm", distances and a dot product).
inline model::Model SpatialBody() {
  model::Model m;
  m.name = "spatial";
  m.dimension = 3;
  m.points.push_back(MakePoint("P", {0.1, -0.05, 1.0}, false, 10));
  m.vectors.push_back(MakePoint("u", {1.0, 0.02, -0.03}, false, 11));
  m.vectors.push_back(MakePoint("v", {-0.01, 0.98, 0.05}, false, 12));
  m.vectors.push_back(MakePoint("w", {0.04, -0.02, 1.01}, false, 13));
  m.points.push_back(MakePoint("Q", {0.4, 0.1, 0.95}, false, 14));
  m.points.push_back(MakePoint("G", {1.5, 0.0, 0.0}, true, 15));
  m.vectors.push_back(MakePoint("ez", {0.0, 0.0, 1.0}, true, 16));
  m.points.push_back(MakePoint("S", {1.4, 0.8, 0.6}, false, 17));
  m.constraints.push_back(Unit("unit_u", "u", 20));
  m.constraints.push_back(Unit("unit_v", "v", 21));
  m.constraints.push_back(Unit("unit_w", "w", 22));
  m.constraints.push_back(Dot("uv", Vec("u"), Vec("v"), 0.0, 23));
  m.constraints.push_back(Dot("uw", Vec("u"), Vec("w"), 0.0, 24));
  m.constraints.push_back(Dot("vw", Vec("v"), Vec("w"), 0.0, 25));
  model::Constraint lin;
  lin.name = "tool_on_body";
  lin.kind = model::Constraint::Kind::kLinear;
  lin.target = "Q";
  lin.base = "P";
  lin.coefficients = {0.3, 0.2, -0.1};
  lin.terms = {Vec("u"), Vec("v"), Vec("w")};
  lin.where.line = 26;
  m.constraints.push_back(lin);
  m.constraints.push_back(Distance("arm_base", "G", "S", 1.0, 27));
  m.constraints.push_back(Distance("arm_tool", "Q", "S", 1.2, 28));
  m.constraints.push_back(Dot("arm_height", Diff("G", "S"), Vec("ez"), 0.6, 29));
  m.drivers.push_back(CoordinateDriver("px", "P", 0, Harmonic(0.1, 0.05, 3.0, 0.2), 30));
  m.drivers.push_back(CoordinateDriver("py", "P", 1, Polynomial({0.0, 0.1, -0.2}), 31));
  m.drivers.push_back(CoordinateDriver("pz", "P", 2, Harmonic(1.0, 0.04, 2.0, 0.0), 32));
  model::Driver o;
  o.name = "attitude";
  o.kind = model::Driver::Kind::kOrientation;
  o.vectors = {"u", "v", "w"};
  o.roll = Harmonic(0.05, 0.1, 2.5, 0.0);
  o.pitch = Harmonic(-0.02, 0.08, 1.7, 0.5);
  o.yaw = Polynomial({0.1, 0.3, 0.4});
  o.where.line = 33;
  m.drivers.push_back(o);
  m.groups.push_back(MakeGroup(
      "body", {"P", "u", "v", "w"},
      {"unit_u", "unit_v", "unit_w", "uv", "uw", "vw", "px", "py", "pz", "attitude"}, 40));
  m.groups.push_back(MakeGroup("tool", {"Q"}, {"tool_on_body"}, 41));
  m.groups.push_back(MakeGroup("arm", {"S"}, {"arm_base", "arm_tool", "arm_height"}, 42));
  m.connections.push_back({"body", "tool", {}});
  m.connections.push_back({"tool", "arm", {}});
  m.settings.t_end = 0.5;
  m.settings.t_incr = 1e-3;
  return m;
}

}  // namespace gesim::kinematics::testing

#endif  // GESIM_KINEMATICS_TEST_MODELS_H_
