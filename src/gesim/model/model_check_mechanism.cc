// The structural check of a mechanism's elements: points and vectors, the references of
// constraints, drivers and outputs, their numbers and motion laws, the names of equations.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "gesim/model/edit.h"
#include "gesim/model/model_check_internal.h"

namespace gesim::model::internal {

using edit::References;

namespace {

constexpr double kUnitTolerance = 1e-9;

const char* AxisName(int axis) {
  static const char* const kNames[] = {"x", "y", "z"};
  return axis >= 0 && axis < 3 ? kNames[axis] : "?";
}

}  // namespace

void Checker::CheckPoints() {
  for (const auto* list : {&m_.points, &m_.vectors}) {
    const bool vectors = list == &m_.vectors;
    const std::string what = vectors ? "vector" : "point";
    for (const Point& p : *list) {
      if (p.name.empty()) {
        Add(p.where, "", "a " + what + " has no name", "give it a name: {name: A, ...}");
        continue;
      }
      if (auto [it, inserted] = coordinates_.emplace(p.name, &p); !inserted) {
        const bool first_vector = IsVector(*it->second);
        Add(p.where, p.name,
            "duplicate name: a " + std::string(first_vector ? "vector" : "point") + " '" + p.name +
                "' is already defined at line " + std::to_string(it->second->where.line),
            "points and vectors share one namespace; rename one of them");
        continue;
      }
      if (DimensionOk() && p.at.size() != static_cast<size_t>(m_.dimension)) {
        Add(p.where, p.name,
            "has " + std::to_string(p.at.size()) + " coordinates but the model's dimension is " +
                std::to_string(m_.dimension),
            "give exactly " + std::to_string(m_.dimension) + " coordinates");
        continue;
      }
      bool finite = true;
      for (const Scalar& s : p.at) {
        if (!Finite(s, p.where, p.name, "a coordinate")) {
          finite = false;
          break;
        }
      }
      if (vectors && p.fixed && finite) {
        double norm2 = 0.0;
        for (const Scalar& s : p.at) norm2 += s.value * s.value;
        const double norm = std::sqrt(norm2);
        if (std::fabs(norm - 1.0) > kUnitTolerance) {
          Add(p.where, p.name,
              "a fixed vector must have unit length, but its length is " + Number(norm),
              "divide its components by their norm (e.g. [0.6, 0.8, 0])");
        }
      }
    }
  }
}

bool Checker::IsVector(const Point& p) const {
  return !m_.vectors.empty() && &p >= m_.vectors.data() &&
         &p < m_.vectors.data() + m_.vectors.size();
}

const Point* Checker::Coordinate(const std::string& name) const {
  auto it = coordinates_.find(name);
  return it == coordinates_.end() ? nullptr : it->second;
}

void Checker::CheckReferences(const std::vector<Reference>& refs, const Location& where,
                              const std::string& element) {
  for (const Reference& r : refs) {
    const std::string sort = r.want == Want::kPoint    ? "point"
                             : r.want == Want::kVector ? "vector"
                                                       : "point or vector";
    if (r.name.empty()) {
      Add(where, element, "'" + r.role + "' is missing a " + sort, "name a " + sort);
      continue;
    }
    const Point* p = Coordinate(r.name);
    if (p == nullptr) {
      Add(where, element, "'" + r.role + "' names an unknown " + sort + " '" + r.name + "'",
          "declare '" + r.name + "' under " + (r.want == Want::kVector ? "vectors" : "points") +
              ", or fix the spelling");
      continue;
    }
    const bool is_vector = IsVector(*p);
    if ((r.want == Want::kPoint && is_vector) || (r.want == Want::kVector && !is_vector)) {
      Add(where, element,
          "'" + r.role + "' needs a " + sort + ", but '" + r.name + "' is a " +
              (is_vector ? "vector" : "point"),
          r.want == Want::kPoint ? "name a point; a vector operand is written as a plain name, "
                                   "a point difference as [FROM, TO]"
                                 : "name a vector, or write the point difference as [FROM, TO]");
    }
  }
}

bool Checker::Distinct(const std::vector<std::string>& names, size_t count, const std::string& role,
                       const Location& where, const std::string& element, const std::string& sort) {
  if (names.size() != count) {
    Add(where, element,
        "'" + role + "' must list " + std::to_string(count) + " " + sort + ", not " +
            std::to_string(names.size()),
        "write " + role + ": [" + (count == 3 ? "u, v, w" : "A, B") + "]");
    return false;
  }
  for (size_t i = 0; i < names.size(); ++i) {
    for (size_t j = i + 1; j < names.size(); ++j) {
      if (names[i] == names[j] && !names[i].empty()) {
        Add(where, element, "'" + role + "' names '" + names[i] + "' twice",
            "name " + std::to_string(count) + " different " + sort +
                " (an element shared by two bodies needs no joint equation)");
        return false;
      }
    }
  }
  return true;
}

void Checker::Only3D(const Location& where, const std::string& element, const std::string& what,
                     const std::string& hint) {
  if (m_.dimension == 2) {
    Add(where, element, what + " exists only in 3D models (this model is planar)", hint);
  }
}

void Checker::CheckConstraint(const Constraint& c) {
  const std::string& e = c.name;
  const Location& w = c.where;
  using K = Constraint::Kind;
  CheckReferences(References(c), w, e);
  switch (c.kind) {
    case K::kDistance:
      Distinct(c.points, 2, "points", w, e, "points");
      if (Finite(c.length, w, e, "length") && c.length.value <= 0.0) {
        Add(At(c.length, w), e, "length must be positive, not " + Number(c.length.value),
            "give the distance between the two points (> 0); to join two points use a "
            "spherical joint");
      }
      break;
    case K::kUnit:
      Distinct(c.vectors, 1, "vector", w, e, "vector");
      break;
    case K::kDot:
      if (Finite(c.value, w, e, "value") && c.a.is_vector() && c.b.is_vector() &&
          std::fabs(c.value.value) > 1.0) {
        Add(At(c.value, w), e,
            "the dot product of two unit vectors lies in [-1, 1], not " + Number(c.value.value),
            "write the cosine of the angle between them, or angle: ANGLE");
      }
      break;
    case K::kLinear: {
      const Point* target = Coordinate(c.target);
      const Point* base = Coordinate(c.base);
      if (target != nullptr && !IsVector(*target) && c.base.empty()) {
        Add(w, e, "a linear constraint on a point needs a base point",
            "write base: P (target = base + sum of the terms)");
      }
      if (target != nullptr && base != nullptr && IsVector(*target) != IsVector(*base)) {
        Add(w, e, "target and base must be both points or both vectors",
            "change 'base' to a " + std::string(IsVector(*target) ? "vector" : "point"));
      }
      if (c.terms.empty()) {
        Add(w, e, "a linear constraint needs at least one term",
            "write terms: [[COEFFICIENT, OPERAND], ...]");
      }
      if (c.coefficients.size() != c.terms.size()) {
        Add(w, e,
            "has " + std::to_string(c.coefficients.size()) + " coefficients for " +
                std::to_string(c.terms.size()) + " terms",
            "give one coefficient per term");
      }
      FiniteAll(c.coefficients, w, e, "a coefficient");
      break;
    }
    case K::kSpherical:
      Distinct(c.points, 2, "points", w, e, "points");
      break;
    case K::kRevolute:
      Distinct(c.points, 2, "points", w, e, "points");
      if (m_.dimension == 2 && !c.vectors.empty()) {
        Add(w, e, "a planar revolute joint takes points only",
            "remove 'vectors' (in 2D every rotation is about z)");
      } else if (m_.dimension == 3) {
        Distinct(c.vectors, 2, "vectors", w, e, "vectors (the two bodies' axes)");
      }
      break;
    case K::kUniversal:
      Only3D(w, e, "a universal joint", "use a revolute joint in a planar model");
      Distinct(c.points, 2, "points", w, e, "points");
      Distinct(c.vectors, 2, "vectors", w, e, "vectors (one per body, kept perpendicular)");
      break;
    case K::kCylindrical:
    case K::kPrismatic:
      Distinct(c.points, 2, "points", w, e, "points (one on each body's axis)");
      if (c.vectors.size() != 2) {
        Add(w, e,
            "'vectors' must list 2 vectors (the axis on each body), not " +
                std::to_string(c.vectors.size()),
            "write vectors: [u1, u2], or [u, u] when both bodies share the axis vector");
      }
      if (DimensionOk() && c.normals.size() != static_cast<size_t>(m_.dimension - 1)) {
        Add(w, e,
            "'normals' must list " + std::to_string(m_.dimension - 1) + " vector" +
                (m_.dimension == 3 ? "s" : "") + " perpendicular to the axis in " +
                std::to_string(m_.dimension) + "D, not " + std::to_string(c.normals.size()),
            m_.dimension == 3 ? "write normals: [n1, n2]" : "write normals: [n]");
      }
      if (c.kind == K::kPrismatic) {
        Distinct(c.lock, 2, "lock", w, e, "vectors (one per body, kept perpendicular)");
      }
      break;
  }
}

void Checker::CheckLaw(const MotionLaw& law, const Location& fallback, const std::string& e,
                       const std::string& key) {
  const Location w = law.where.line > 0 ? law.where : fallback;
  using T = MotionLaw::Type;
  switch (law.type) {
    case T::kConstant:
      Finite(law.value, w, e, key + ".value");
      break;
    case T::kLinear:
      Finite(law.value, w, e, key + ".value");
      Finite(law.rate, w, e, key + ".rate");
      break;
    case T::kHarmonic:
      Finite(law.offset, w, e, key + ".offset");
      Finite(law.amplitude, w, e, key + ".amplitude");
      Finite(law.frequency, w, e, key + ".frequency");
      Finite(law.phase, w, e, key + ".phase");
      break;
    case T::kPolynomial:
      if (law.coefficients.empty()) {
        Add(w, e, "the polynomial law '" + key + "' has no coefficients",
            "write coefficients: [c0, c1, ...] (c0 + c1 t + ...)");
      }
      FiniteAll(law.coefficients, w, e, key + " coefficient");
      break;
    case T::kTable: {
      if (law.times.size() < 2) {
        Add(w, e,
            "the table law '" + key + "' needs at least 2 knots, not " +
                std::to_string(law.times.size()),
            "give t: [t0, t1, ...] and values: [...] with 2 or more entries");
      }
      if (law.times.size() != law.values.size()) {
        Add(w, e,
            "the table law '" + key + "' has " + std::to_string(law.times.size()) + " times but " +
                std::to_string(law.values.size()) + " values",
            "give one value per time");
      }
      FiniteAll(law.times, w, e, key + " time");
      FiniteAll(law.values, w, e, key + " value");
      for (size_t i = 1; i < law.times.size(); ++i) {
        if (!(law.times[i].value > law.times[i - 1].value)) {
          Add(At(law.times[i], w), e,
              "the times of table law '" + key + "' must increase strictly, but t[" +
                  std::to_string(i) + "] = " + Number(law.times[i].value) + " follows " +
                  Number(law.times[i - 1].value),
              "sort the knots by time and remove repeated times");
          break;
        }
      }
      break;
    }
  }
}

void Checker::CheckAxis(int axis, const Location& w, const std::string& e) {
  if (DimensionOk() && (axis < 0 || axis >= m_.dimension)) {
    Add(w, e,
        std::string("axis ") + AxisName(axis) + " does not exist in a " +
            std::to_string(m_.dimension) + "D model",
        m_.dimension == 2 ? "use axis: x or y" : "use axis: x, y or z");
  }
}

void Checker::CheckDriver(const Driver& d) {
  const std::string& e = d.name;
  const Location& w = d.where;
  using K = Driver::Kind;
  CheckReferences(References(d), w, e);
  switch (d.kind) {
    case K::kCoordinate:
      CheckAxis(d.axis, w, e);
      CheckLaw(d.law, w, e, "law");
      break;
    case K::kDistance:
      Distinct(d.points, 2, "points", w, e, "points");
      CheckLaw(d.law, w, e, "law");
      break;
    case K::kAngle:
      if (m_.dimension == 3 && d.rotation_axis.empty()) {
        Add(w, e, "a spatial angle driver needs the axis it measures about",
            "add axis: N, a fixed unit vector perpendicular to both operands");
      } else if (m_.dimension == 2 && !d.rotation_axis.empty()) {
        Add(w, e, "a planar angle driver takes no axis", "remove 'axis' (in 2D it is z)");
      } else if (const Point* axis = Coordinate(d.rotation_axis);
                 axis != nullptr && IsVector(*axis) && !axis->fixed) {
        Add(w, e, "the axis '" + d.rotation_axis + "' of an angle driver must be a fixed vector",
            "use a fixed vector as the axis");
      }
      CheckLaw(d.law, w, e, "law");
      break;
    case K::kOrientation:
      Only3D(w, e, "an orientation driver", "drive a planar body with an angle driver");
      Distinct(d.vectors, 3, "vectors", w, e, "vectors (the frame u, v, w)");
      CheckLaw(d.roll, w, e, "roll");
      CheckLaw(d.pitch, w, e, "pitch");
      CheckLaw(d.yaw, w, e, "yaw");
      break;
  }
}

void Checker::CheckEquationNames() {
  auto add = [&](const std::string& name, const Location& where, const std::string& what, int count,
                 bool driver) {
    if (name.empty()) {
      Add(where, "", "a " + what + " has no name", "give it a name: {name: c1, ...}");
      return;
    }
    if (auto [it, inserted] = equations_.emplace(name, Equation{where, count, driver}); !inserted) {
      Add(where, name,
          "duplicate name: an equation '" + name + "' is already defined at line " +
              std::to_string(it->second.where.line),
          "constraints and drivers share one namespace; rename one of them");
    }
  };
  const int dim = m_.dimension;
  for (const Constraint& c : m_.constraints) {
    add(c.name, c.where, std::string(ToString(c.kind)) + " constraint", EquationCount(c, dim),
        false);
  }
  for (const Driver& d : m_.drivers) {
    add(d.name, d.where, std::string(ToString(d.kind)) + " driver", EquationCount(d, dim), true);
  }
}

void Checker::CheckOutputs() {
  std::map<std::string, const Output*> seen;
  for (const Output& o : m_.outputs) {
    if (o.name.empty()) {
      Add(o.where, "", "an output has no name", "give it a name: {name: x1, ...}");
    } else if (auto [it, inserted] = seen.emplace(o.name, &o); !inserted) {
      Add(o.where, o.name,
          "duplicate output name (first defined at line " + std::to_string(it->second->where.line) +
              ")",
          "rename one of the outputs");
    }
    CheckReferences(References(o), o.where, o.name);
    if (o.kind == Output::Kind::kCoordinate) CheckAxis(o.axis, o.where, o.name);
    if (o.kind == Output::Kind::kDistance) {
      Distinct(o.points, 2, "points", o.where, o.name, "points");
    }
  }
}

}  // namespace gesim::model::internal
