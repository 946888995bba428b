#include "gesim/model/model.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace gesim::model {

std::optional<TrajectoryLevels> ParseTrajectoryLevels(std::string_view text) {
  TrajectoryLevels levels{false, false, false};
  bool any = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view word = text.substr(start, end - start);
    while (!word.empty() && word.front() == ' ') word.remove_prefix(1);
    while (!word.empty() && word.back() == ' ') word.remove_suffix(1);
    bool* level = word == "q"   ? &levels.q
                  : word == "v" ? &levels.v
                  : word == "a" ? &levels.a
                                : nullptr;
    if (level == nullptr || *level) return std::nullopt;  // unknown, empty or repeated
    *level = true;
    any = true;
    start = end + 1;
  }
  if (!any) return std::nullopt;
  return levels;
}

std::string FormatTrajectoryLevels(const TrajectoryLevels& levels) {
  std::string text;
  for (const auto& [on, name] : {std::pair{levels.q, "q"}, {levels.v, "v"}, {levels.a, "a"}}) {
    if (!on) continue;
    if (!text.empty()) text += ',';
    text += name;
  }
  return text;
}

namespace {

template <typename T>
const T* FindByName(const std::vector<T>& items, const std::string& name) {
  auto it = std::find_if(items.begin(), items.end(), [&](const T& x) { return x.name == name; });
  return it == items.end() ? nullptr : &*it;
}

// Exact equality of numbers; two NaNs count as equal so that a model equals itself.
bool Same(const Scalar& a, const Scalar& b) {
  return a.value == b.value || (std::isnan(a.value) && std::isnan(b.value));
}

bool Same(const std::vector<Scalar>& a, const std::vector<Scalar>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!Same(a[i], b[i])) return false;
  }
  return true;
}

bool Same(const Operand& a, const Operand& b) {
  return a.vector == b.vector && a.from == b.from && a.to == b.to;
}

bool Same(const std::vector<Operand>& a, const std::vector<Operand>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!Same(a[i], b[i])) return false;
  }
  return true;
}

bool Same(const Parameter& a, const Parameter& b) {
  return a.name == b.name && Same(a.value, b.value);
}

bool Same(const Point& a, const Point& b) {
  return a.name == b.name && a.fixed == b.fixed && Same(a.at, b.at);
}

bool Same(const MotionLaw& a, const MotionLaw& b) {
  return a.type == b.type && Same(a.value, b.value) && Same(a.rate, b.rate) &&
         Same(a.offset, b.offset) && Same(a.amplitude, b.amplitude) &&
         Same(a.frequency, b.frequency) && Same(a.phase, b.phase) &&
         Same(a.coefficients, b.coefficients) && Same(a.times, b.times) && Same(a.values, b.values);
}

bool Same(const Constraint& a, const Constraint& b) {
  return a.name == b.name && a.kind == b.kind && a.points == b.points && a.vectors == b.vectors &&
         a.normals == b.normals && a.lock == b.lock && Same(a.a, b.a) && Same(a.b, b.b) &&
         a.target == b.target && a.base == b.base && Same(a.coefficients, b.coefficients) &&
         Same(a.terms, b.terms) && Same(a.length, b.length) && Same(a.value, b.value);
}

bool Same(const Driver& a, const Driver& b) {
  return a.name == b.name && a.kind == b.kind && a.point == b.point && a.axis == b.axis &&
         a.points == b.points && a.vectors == b.vectors && Same(a.a, b.a) && Same(a.b, b.b) &&
         a.rotation_axis == b.rotation_axis && Same(a.law, b.law) && Same(a.roll, b.roll) &&
         Same(a.pitch, b.pitch) && Same(a.yaw, b.yaw);
}

bool Same(const Group& a, const Group& b) {
  return a.name == b.name && a.unknowns == b.unknowns && a.equations == b.equations &&
         a.size == b.size && a.sparsity == b.sparsity;
}

bool Same(const Connection& a, const Connection& b) { return a.from == b.from && a.to == b.to; }

bool Same(const Output& a, const Output& b) {
  return a.name == b.name && a.kind == b.kind && a.points == b.points && a.point == b.point &&
         a.axis == b.axis && Same(a.a, b.a) && Same(a.b, b.b);
}

bool Same(const Settings& a, const Settings& b) {
  return Same(a.t_end, b.t_end) && Same(a.t_incr, b.t_incr) &&
         Same(a.absolute_tolerance, b.absolute_tolerance) &&
         Same(a.relative_tolerance, b.relative_tolerance) &&
         Same(a.residual_tolerance, b.residual_tolerance) && a.max_iterations == b.max_iterations &&
         a.stop_on_failure == b.stop_on_failure && a.write_coordinates == b.write_coordinates &&
         a.trajectory_every == b.trajectory_every && a.trajectory_levels == b.trajectory_levels &&
         a.trajectory_format == b.trajectory_format;
}

bool Same(const Scenario& a, const Scenario& b) {
  return a.num_sg == b.num_sg && a.dim_t == b.dim_t && a.dim_sg == b.dim_sg &&
         a.sparsity == b.sparsity && a.n_int_iter == b.n_int_iter && a.pattern == b.pattern &&
         a.routines == b.routines && a.seed == b.seed;
}

bool Same(const std::optional<Scenario>& a, const std::optional<Scenario>& b) {
  return a.has_value() == b.has_value() && (!a || Same(*a, *b));
}

bool Same(const Scripts& a, const Scripts& b) {
  return a.max_threads == b.max_threads && a.threads == b.threads && a.gpus == b.gpus &&
         a.backends == b.backends;
}

bool Same(const RunConfig& a, const RunConfig& b) {
  return a.mode == b.mode && a.repetitions == b.repetitions && a.database == b.database &&
         a.explicit_threads == b.explicit_threads && a.implicit_threads == b.implicit_threads &&
         a.backend == b.backend && a.gpus == b.gpus && a.gpu_interface == b.gpu_interface;
}

template <typename T>
bool SameList(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!Same(a[i], b[i])) return false;
  }
  return true;
}

}  // namespace

const Point* Model::FindPoint(const std::string& n) const { return FindByName(points, n); }
const Vector* Model::FindVector(const std::string& n) const { return FindByName(vectors, n); }
const Constraint* Model::FindConstraint(const std::string& n) const {
  return FindByName(constraints, n);
}
const Driver* Model::FindDriver(const std::string& n) const { return FindByName(drivers, n); }
const Group* Model::FindGroup(const std::string& n) const { return FindByName(groups, n); }

int EquationCount(const Constraint& c, int dimension) {
  const bool shared_vector = c.vectors.size() == 2 && c.vectors[0] == c.vectors[1];
  const int cylindrical = (shared_vector ? 0 : dimension) + (dimension - 1);
  switch (c.kind) {
    case Constraint::Kind::kDistance:
    case Constraint::Kind::kUnit:
    case Constraint::Kind::kDot:
      return 1;
    case Constraint::Kind::kLinear:
    case Constraint::Kind::kSpherical:
      return dimension;
    case Constraint::Kind::kRevolute:
      return dimension == 3 ? 6 : dimension;
    case Constraint::Kind::kUniversal:
      return dimension + 1;
    case Constraint::Kind::kCylindrical:
      return cylindrical;
    case Constraint::Kind::kPrismatic:
      return cylindrical + 1;
  }
  return 0;
}

int EquationCount(const Driver& d, int /*dimension*/) {
  return d.kind == Driver::Kind::kOrientation ? 3 : 1;
}

bool SameModel(const Model& a, const Model& b) {
  return a.format_version == b.format_version && a.name == b.name &&
         a.description == b.description && a.dimension == b.dimension &&
         SameList(a.parameters, b.parameters) && SameList(a.points, b.points) &&
         SameList(a.vectors, b.vectors) && SameList(a.constraints, b.constraints) &&
         SameList(a.drivers, b.drivers) && SameList(a.groups, b.groups) &&
         SameList(a.connections, b.connections) && SameList(a.outputs, b.outputs) &&
         Same(a.settings, b.settings) && Same(a.scenario, b.scenario) &&
         Same(a.scripts, b.scripts) && Same(a.config, b.config);
  // has_scripts and has_config are not compared: an empty `scripts:` section and none mean the
  // same defaults; nor is auto_groups: `groups: auto` and no groups mean the same
  // decomposition.
}

namespace {

template <typename T>
void SortByName(std::vector<T>& items) {
  std::sort(items.begin(), items.end(), [](const T& x, const T& y) { return x.name < y.name; });
}

// The model with every element list (and every group's members) in one canonical order.
Model Canonical(Model m) {
  SortByName(m.parameters);
  SortByName(m.points);
  SortByName(m.vectors);
  SortByName(m.constraints);
  SortByName(m.drivers);
  SortByName(m.outputs);
  for (Group& g : m.groups) {
    std::sort(g.unknowns.begin(), g.unknowns.end());
    std::sort(g.equations.begin(), g.equations.end());
  }
  SortByName(m.groups);
  std::sort(m.connections.begin(), m.connections.end(),
            [](const Connection& x, const Connection& y) {
              return std::tie(x.from, x.to) < std::tie(y.from, y.to);
            });
  return m;
}

}  // namespace

bool SameModelUpToOrder(const Model& a, const Model& b) {
  return SameModel(Canonical(a), Canonical(b));
}

const char* ToString(Constraint::Kind k) {
  switch (k) {
    case Constraint::Kind::kDistance:
      return "distance";
    case Constraint::Kind::kUnit:
      return "unit";
    case Constraint::Kind::kDot:
      return "dot";
    case Constraint::Kind::kLinear:
      return "linear";
    case Constraint::Kind::kSpherical:
      return "spherical";
    case Constraint::Kind::kRevolute:
      return "revolute";
    case Constraint::Kind::kUniversal:
      return "universal";
    case Constraint::Kind::kCylindrical:
      return "cylindrical";
    case Constraint::Kind::kPrismatic:
      return "prismatic";
  }
  return "?";
}

const char* ToString(Driver::Kind k) {
  switch (k) {
    case Driver::Kind::kCoordinate:
      return "coordinate";
    case Driver::Kind::kDistance:
      return "distance";
    case Driver::Kind::kAngle:
      return "angle";
    case Driver::Kind::kOrientation:
      return "orientation";
  }
  return "?";
}

}  // namespace gesim::model
