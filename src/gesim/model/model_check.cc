#include "gesim/model/model_check.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gesim/core/number_text.h"
#include "gesim/core/text.h"
#include "gesim/model/edit.h"
#include "gesim/model/group_resolution.h"
#include "gesim/model/model_check_run_sections.h"
#include "gesim/model/structure_report.h"
#include "gesim/model/utf8.h"

namespace gesim::model {

using edit::References;

namespace {

constexpr double kUnitTolerance = 1e-9;
constexpr double kMaxSteps = 1e8;

// The shortest text that reads back as exactly x (std::to_string's %f would print -1e-7 as
// "-0.000000").
std::string Number(double x) { return NumberText(x); }

// "1 equation", "2 equations"; `plural` for irregular nouns.
std::string Count(int n, const std::string& noun, const std::string& plural = "") {
  return std::to_string(n) + " " + (n == 1 ? noun : plural.empty() ? noun + "s" : plural);
}

const char* AxisName(int axis) {
  static const char* const kNames[] = {"x", "y", "z"};
  return axis >= 0 && axis < 3 ? kNames[axis] : "?";
}

// The points and vectors an equation's terms read: its references less those it names without
// using. An orientation driver's third vector completes the frame, but its three equations
// (u . R e2, u . R e3, v . R e3) read u and v only; a cylindrical or prismatic joint with one
// shared axis vector writes no axis equation; a linear term with coefficient 0 adds nothing.
// These are the sets the compiled equations use, so the groups of the automatic decomposition
// (made from the compiled terms) pass the ancestor check.
std::vector<Reference> Uses(const Constraint& c) {
  using K = Constraint::Kind;
  if (c.kind == K::kLinear) {
    Constraint used;
    used.kind = c.kind;
    used.target = c.target;
    used.base = c.base;
    for (size_t k = 0; k < c.terms.size(); ++k) {
      if (k < c.coefficients.size() && c.coefficients[k].value == 0.0) continue;
      used.terms.push_back(c.terms[k]);
    }
    return References(used);
  }
  std::vector<Reference> refs = References(c);
  const bool shared_axis = (c.kind == K::kCylindrical || c.kind == K::kPrismatic) &&
                           c.vectors.size() == 2 && c.vectors[0] == c.vectors[1];
  if (shared_axis) std::erase_if(refs, [](const Reference& r) { return r.role == "vectors"; });
  return refs;
}

std::vector<Reference> Uses(const Driver& d) {
  std::vector<Reference> refs = References(d);
  if (d.kind == Driver::Kind::kOrientation && refs.size() == 3) refs.pop_back();
  return refs;
}

class Checker : private StructureReport {
 public:
  explicit Checker(const Model& m) : m_(m) {}

  Diagnostics Run() {
    CheckModel();
    CheckText();
    CheckParameters();
    CheckPoints();
    for (const Constraint& c : m_.constraints) CheckConstraint(c);
    for (const Driver& d : m_.drivers) CheckDriver(d);
    CheckEquationNames();
    CheckOutputs();
    CheckSettings();
    if (m_.is_synthetic()) {
      CheckScenario(m_, *this);
      CheckNoMechanism(m_, *this);
    }
    if (m_.groups.empty()) {
      if (m_.is_synthetic() && m_.auto_groups) {
        Add(m_.auto_groups_where, "",
            "'groups: auto' decomposes a mechanism's equations; a synthetic scenario has none",
            "leave groups out for the scenario's DAG (T followed by SG1..SGn), or list the "
            "groups");
      }
      ReportDagProblems();
      if (!m_.is_synthetic()) CheckGlobal();
    } else {
      ReportDagProblems();
      if (m_.is_synthetic()) {
        CheckSyntheticGroups(m_, *this);
      } else {
        CheckGroups();
      }
      if (!m_.is_synthetic()) CheckAncestors();
    }
    CheckScripts(m_, *this);
    CheckConfig(m_, *this);
    return Finish();
  }

 private:
  using StructureReport::Add;
  using StructureReport::At;

  struct Equation {
    Location where;
    int count = 0;
    bool driver = false;
  };

  // The coordinates and equations of a group, or of the whole model.
  struct Census {
    int unknowns = 0;
    int coordinates = 0;
    int constraint_equations = 0;
    int driver_equations = 0;
    std::vector<std::string> counts;  // "NAME: equations", in the order given
    std::vector<std::pair<std::string, Equation>> drivers;

    void Add(const std::string& name, const Equation& e) {
      (e.driver ? driver_equations : constraint_equations) += e.count;
      counts.push_back(name + ": " + std::to_string(e.count));
      if (e.driver) drivers.push_back({name, e});
    }
    int equations() const { return constraint_equations + driver_equations; }
  };

  static Location At(const Scalar& s, const Location& fallback) {
    return s.where.line > 0 ? s.where : fallback;
  }

  bool DimensionOk() const { return m_.dimension == 2 || m_.dimension == 3; }

  // A finite number; `what` names it in the message.
  bool Finite(const Scalar& s, const Location& where, const std::string& element,
              const std::string& what) {
    if (std::isfinite(s.value)) return true;
    std::string written = s.text.empty() ? "" : " ('" + s.text + "')";
    Add(At(s, where), element, what + " is not a finite number" + written,
        "write a finite number; check for a division by zero or sqrt/log/acos of a value out of "
        "range");
    return false;
  }

  void FiniteAll(const std::vector<Scalar>& values, const Location& where,
                 const std::string& element, const std::string& what) {
    for (const Scalar& s : values) {
      if (!Finite(s, where, element, what)) return;
    }
  }

  void CheckModel() {
    if (m_.format_version != kFormatVersion) {
      Add({}, "", "unsupported format version " + std::to_string(m_.format_version),
          "write 'gesim: " + std::to_string(kFormatVersion) + "'");
    }
    if (!DimensionOk()) {
      Add(m_.dimension_where, "", "dimension must be 2 or 3, not " + std::to_string(m_.dimension),
          "write dimension: 2 for a planar model or dimension: 3 for a spatial one");
    }
  }

  // The text a run writes into JSON (summary.json, progress events, the database) must be
  // UTF-8: the reader refuses a file that is not, this catches a model built in code.
  void CheckText() {
    auto check = [&](const std::string& text, const Location& where, const std::string& what) {
      const std::size_t bad = FirstInvalidUtf8(text);
      if (bad == text.size()) return;
      std::string shown;  // the text with each bad byte as \\xHH, so the message is UTF-8
      for (std::string_view rest = text; !rest.empty();) {
        const std::size_t good = FirstInvalidUtf8(rest);
        shown += rest.substr(0, good);
        if (good == rest.size()) break;
        static const char* const kHex = "0123456789ABCDEF";
        const auto c = static_cast<unsigned char>(rest[good]);
        shown += std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
        rest.remove_prefix(good + 1);
      }
      Add(where, "", what + " '" + shown + "' is not UTF-8 text",
          "write it in UTF-8 (results are JSON, which is UTF-8 only)");
    };
    check(m_.name, {}, "the model's name");
    check(m_.description, {}, "the model's description");
    for (const Parameter& p : m_.parameters) check(p.name, p.where, "the parameter name");
    for (const Point& p : m_.points) check(p.name, p.where, "the point name");
    for (const Vector& v : m_.vectors) check(v.name, v.where, "the vector name");
    for (const Constraint& c : m_.constraints) check(c.name, c.where, "the constraint name");
    for (const Driver& d : m_.drivers) check(d.name, d.where, "the driver name");
    for (const Group& g : m_.groups) check(g.name, g.where, "the group name");
    for (const Output& o : m_.outputs) check(o.name, o.where, "the output name");
  }

  void CheckParameters() {
    std::map<std::string, const Parameter*> seen;
    for (const Parameter& p : m_.parameters) {
      if (p.name.empty()) {
        Add(p.where, "", "a parameter has no name", "write {name: L1, value: 1.0}");
        continue;
      }
      if (auto [it, inserted] = seen.emplace(p.name, &p); !inserted) {
        Add(p.where, p.name,
            "duplicate parameter name (first defined at line " +
                std::to_string(it->second->where.line) + ")",
            "rename one of the parameters");
      }
      Finite(p.value, p.where, p.name, "the value");
    }
  }

  void CheckPoints() {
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
              "duplicate name: a " + std::string(first_vector ? "vector" : "point") + " '" +
                  p.name + "' is already defined at line " + std::to_string(it->second->where.line),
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

  bool IsVector(const Point& p) const {
    return !m_.vectors.empty() && &p >= m_.vectors.data() &&
           &p < m_.vectors.data() + m_.vectors.size();
  }

  // The element a name refers to, or nullptr.
  const Point* Coordinate(const std::string& name) const {
    auto it = coordinates_.find(name);
    return it == coordinates_.end() ? nullptr : it->second;
  }

  // Checks that every reference names an existing point or vector of the right sort.
  void CheckReferences(const std::vector<Reference>& refs, const Location& where,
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

  // `names` must hold `count` different names.
  bool Distinct(const std::vector<std::string>& names, size_t count, const std::string& role,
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

  void Only3D(const Location& where, const std::string& element, const std::string& what,
              const std::string& hint) {
    if (m_.dimension == 2) {
      Add(where, element, what + " exists only in 3D models (this model is planar)", hint);
    }
  }

  void CheckConstraint(const Constraint& c) {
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

  void CheckLaw(const MotionLaw& law, const Location& fallback, const std::string& e,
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
              "the table law '" + key + "' has " + std::to_string(law.times.size()) +
                  " times but " + std::to_string(law.values.size()) + " values",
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

  void CheckAxis(int axis, const Location& w, const std::string& e) {
    if (DimensionOk() && (axis < 0 || axis >= m_.dimension)) {
      Add(w, e,
          std::string("axis ") + AxisName(axis) + " does not exist in a " +
              std::to_string(m_.dimension) + "D model",
          m_.dimension == 2 ? "use axis: x or y" : "use axis: x, y or z");
    }
  }

  void CheckDriver(const Driver& d) {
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

  void CheckEquationNames() {
    auto add = [&](const std::string& name, const Location& where, const std::string& what,
                   int count, bool driver) {
      if (name.empty()) {
        Add(where, "", "a " + what + " has no name", "give it a name: {name: c1, ...}");
        return;
      }
      if (auto [it, inserted] = equations_.emplace(name, Equation{where, count, driver});
          !inserted) {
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

  void CheckOutputs() {
    std::map<std::string, const Output*> seen;
    for (const Output& o : m_.outputs) {
      if (o.name.empty()) {
        Add(o.where, "", "an output has no name", "give it a name: {name: x1, ...}");
      } else if (auto [it, inserted] = seen.emplace(o.name, &o); !inserted) {
        Add(o.where, o.name,
            "duplicate output name (first defined at line " +
                std::to_string(it->second->where.line) + ")",
            "rename one of the outputs");
      }
      CheckReferences(References(o), o.where, o.name);
      if (o.kind == Output::Kind::kCoordinate) CheckAxis(o.axis, o.where, o.name);
      if (o.kind == Output::Kind::kDistance) {
        Distinct(o.points, 2, "points", o.where, o.name, "points");
      }
    }
  }

  void CheckSettings() {
    const Settings& s = m_.settings;
    auto positive = [&](const Scalar& v, const std::string& key, const std::string& hint) {
      if (!Finite(v, s.where, "settings", key)) return false;
      if (v.value <= 0.0) {
        Add(At(v, s.where), "settings", key + " must be positive, not " + Number(v.value), hint);
        return false;
      }
      return true;
    };
    const bool t_end = positive(s.t_end, "tEnd", "give the duration of the run in seconds");
    const bool t_incr = positive(s.t_incr, "tIncr", "give the time step in seconds");
    if (t_end && t_incr && s.t_incr.value > s.t_end.value) {
      Add(At(s.t_incr, s.where), "settings",
          "tIncr = " + Number(s.t_incr.value) + " is larger than tEnd = " + Number(s.t_end.value) +
              ": the one step would end past tEnd",
          "make tIncr at most tEnd (tIncr is the time step, tEnd the duration of the run)");
    }
    if (t_end && t_incr && s.t_end.value / s.t_incr.value > kMaxSteps) {
      Add(At(s.t_incr, s.where), "settings",
          "tEnd / tIncr = " + Number(s.t_end.value / s.t_incr.value) +
              " steps is more than the limit of 1e8",
          "increase tIncr or shorten tEnd");
    }
    // Each tolerance may be 0 (that test never stops Newton-Raphson on its own), but not all:
    // then only an exact zero would converge.
    auto non_negative = [&](const Scalar& v, const std::string& key, const std::string& hint) {
      if (!Finite(v, s.where, "settings", key)) return false;
      if (v.value < 0.0) {
        Add(At(v, s.where), "settings", key + " must be 0 or positive, not " + Number(v.value),
            hint);
        return false;
      }
      return true;
    };
    const bool abs_ok = non_negative(s.absolute_tolerance, "absoluteTolerance",
                                     "give 0 (the default: the step test is relative), or a "
                                     "length in the model's unit");
    const bool rel_ok = non_negative(s.relative_tolerance, "relativeTolerance",
                                     "give a small tolerance relative to the mechanism's size "
                                     "(the default is 1e-13)");
    const bool res_ok =
        non_negative(s.residual_tolerance, "residualTolerance",
                     "give 0 (the default: only the unit-free step test), or a bound on ||Phi||");
    if (abs_ok && rel_ok && res_ok && s.residual_tolerance.value == 0.0 &&
        s.absolute_tolerance.value + s.relative_tolerance.value == 0.0) {
      Add(At(s.residual_tolerance, s.where), "settings",
          "residualTolerance, absoluteTolerance and relativeTolerance are all 0, so Newton-Raphson "
          "could only stop on an exact solution",
          "give relativeTolerance > 0 (the unit-free step test; 1e-13 is the default)");
    }
    if (s.max_iterations < 1) {
      Add(s.where, "settings",
          "maxIterations must be at least 1, not " + std::to_string(s.max_iterations),
          "give the Newton-Raphson iteration limit per group and step (25)");
    }
  }

  int UnknownCount() const {
    int n = 0;
    for (const auto* list : {&m_.points, &m_.vectors}) {
      for (const Point& p : *list) n += p.fixed ? 0 : 1;
    }
    return n;
  }

  void CheckGlobal() {
    if (!DimensionOk()) return;
    Census census;
    census.unknowns = UnknownCount();
    census.coordinates = census.unknowns * m_.dimension;
    for (const Constraint& c : m_.constraints) {
      census.Add(c.name, {c.where, EquationCount(c, m_.dimension), false});
    }
    for (const Driver& d : m_.drivers) {
      census.Add(d.name, {d.where, EquationCount(d, m_.dimension), true});
    }
    // More equations than coordinates may be redundant constraints that still let the mechanism
    // move: only the rank of the Jacobian can tell, so the numerical check decides.
    if (census.equations() >= census.coordinates) return;
    // The drivers set the mobility, so the mismatch is reported where they are.
    Location where;
    if (!m_.drivers.empty()) {
      where = m_.drivers.back().where;
    } else if (!m_.constraints.empty()) {
      where = m_.constraints.front().where;
    } else if (!m_.points.empty()) {
      where = m_.points.front().where;
    }
    NotSquare(where, "", "the model has too few equations", census, /*list=*/false);
  }

  // A group (or the model) with fewer equations than unknown coordinates. More equations than
  // coordinates are left to the numerical check: they may be redundant constraints of a
  // mechanism that still moves, or drivers beyond its mobility, which only the Jacobian's rank
  // tells apart.
  void NotSquare(const Location& where, const std::string& element, const std::string& subject,
                 const Census& c, bool list) {
    const int equations = c.equations();
    const std::string coordinates = Count(c.coordinates, "unknown coordinate") + " (" +
                                    Count(c.unknowns, "unknown") + " x " +
                                    std::to_string(m_.dimension) + ")";
    const std::string breakdown =
        list ? " (" + Join(c.counts) + ")"
             : " (" + Count(c.constraint_equations, "constraint equation") + ", " +
                   Count(c.driver_equations, "driver equation") + ")";
    Add(where, element,
        subject + ": " + coordinates + " but " + Count(equations, "equation") + breakdown,
        "add " + Count(c.coordinates - equations, "driver or constraint equation") +
            (list ? ", or move unknowns to another group" : ", or fix more points"));
  }

  // The DAG rules, the same for both kinds of model (and the connections a model without
  // groups may not have), from the one resolution of the groups.
  void ReportDagProblems() {
    const GroupResolution r = ResolveGroups(m_);
    for (const GroupProblem& p : r.problems) Add(p.diagnostic);
    edges_ = r.edges;
  }

  void CheckGroups() {
    std::map<std::string, size_t> equation_owner;
    for (size_t gi = 0; gi < m_.groups.size(); ++gi) {
      const Group& g = m_.groups[gi];
      const Location uw = g.unknowns_where.line > 0 ? g.unknowns_where : g.where;
      const Location ew = g.equations_where.line > 0 ? g.equations_where : g.where;
      if (g.size != 0 || g.sparsity != -1) {
        Add(g.where, g.name,
            std::string("'") + (g.size != 0 ? "size" : "sparsity") +
                "' is only for the groups of a synthetic model (one with a scenario); a "
                "mechanism group's matrices follow from its unknowns and equations",
            "remove size and sparsity, or add a scenario section to make this a synthetic "
            "workload");
      }
      Census census;
      for (const std::string& u : g.unknowns) {
        const Point* p = Coordinate(u);
        if (p == nullptr) {
          Add(uw, g.name, "unknowns names '" + u + "', which is neither a point nor a vector",
              "declare '" + u + "' under points or vectors, or fix the spelling");
          continue;
        }
        if (p->fixed) {
          Add(uw, g.name, "'" + u + "' is fixed, so it cannot be an unknown of a group",
              "remove '" + u + "' from unknowns, or make it an unknown with at: [...]");
          continue;
        }
        if (auto [it, inserted] = owner_.emplace(u, gi); !inserted) {
          const std::string other = m_.groups[it->second].name;
          Add(uw, g.name,
              "'" + u + "' is already an unknown of group '" + other + "'" +
                  (it->second == gi ? " (listed twice)" : ""),
              "list each unknown in exactly one group");
          continue;
        }
        census.unknowns += 1;
        census.coordinates += m_.dimension;
      }
      for (const std::string& q : g.equations) {
        auto eq = equations_.find(q);
        if (eq == equations_.end()) {
          Add(ew, g.name, "equations names '" + q + "', which is neither a constraint nor a driver",
              "declare '" + q + "' under constraints or drivers, or fix the spelling");
          continue;
        }
        if (auto [it, inserted] = equation_owner.emplace(q, gi); !inserted) {
          Add(ew, g.name,
              "the equation '" + q + "' already belongs to group '" + m_.groups[it->second].name +
                  "'" + (it->second == gi ? " (listed twice)" : ""),
              "list each constraint and driver in exactly one group");
          continue;
        }
        census.Add(q, eq->second);
      }
      if (DimensionOk() && census.coordinates > census.equations()) {
        NotSquare(g.where, g.name, "the group has too few equations", census, /*list=*/true);
      }
    }
    for (const auto* list : {&m_.points, &m_.vectors}) {
      for (const Point& p : *list) {
        if (!p.fixed && !p.name.empty() && owner_.count(p.name) == 0 && Coordinate(p.name) == &p) {
          Add(p.where, p.name,
              std::string("the unknown ") + (IsVector(p) ? "vector" : "point") +
                  " belongs to no group",
              "add '" + p.name + "' to the unknowns of the group that solves it");
        }
      }
    }
    auto unowned = [&](const std::string& name, const Location& where) {
      if (!name.empty() && equation_owner.count(name) == 0 &&
          equations_.at(name).where.line == where.line) {
        Add(where, name, "the equation belongs to no group",
            "add '" + name + "' to the equations of one group");
      }
    };
    for (const Constraint& c : m_.constraints) unowned(c.name, c.where);
    for (const Driver& d : m_.drivers) unowned(d.name, d.where);
    equation_owner_ = std::move(equation_owner);
  }

  // Whether `a` is solved before `g`: `a` reaches `g` through connections.
  bool IsAncestor(size_t a, size_t g) {
    auto it = ancestors_.find(g);
    if (it == ancestors_.end()) {
      if (preds_.empty()) {
        preds_.resize(m_.groups.size());
        for (const GroupEdge& e : edges_) preds_[e.to].push_back(static_cast<size_t>(e.from));
      }
      std::vector<bool> reach(m_.groups.size(), false);
      std::vector<size_t> stack = {g};
      while (!stack.empty()) {
        const size_t v = stack.back();
        stack.pop_back();
        for (size_t p : preds_[v]) {
          if (!reach[p]) {
            reach[p] = true;
            stack.push_back(p);
          }
        }
      }
      it = ancestors_.emplace(g, std::move(reach)).first;
    }
    return it->second[a];
  }

  template <typename E>
  void CheckUses(const E& eq, const char* what) {
    auto owner = equation_owner_.find(eq.name);
    if (owner == equation_owner_.end()) return;
    const size_t g = owner->second;
    const Group& group = m_.groups[g];
    std::set<std::string> reported;
    for (const Reference& r : Uses(eq)) {
      auto it = owner_.find(r.name);
      if (it == owner_.end() || it->second == g || IsAncestor(it->second, g)) continue;
      if (!reported.insert(r.name).second) continue;
      const std::string other = m_.groups[it->second].name;
      Add(group.equations_where.line > 0 ? group.equations_where : group.where, group.name,
          std::string(what) + " '" + eq.name + "' of group '" + group.name + "' uses '" + r.name +
              "', an unknown of group '" + other + "', which is not solved before '" + group.name +
              "'",
          "add the connection {from: " + other + ", to: " + group.name + "}, or move '" + eq.name +
              "' to group '" + other + "'");
    }
  }

  void CheckAncestors() {
    for (const Constraint& c : m_.constraints) CheckUses(c, "constraint");
    for (const Driver& d : m_.drivers) CheckUses(d, "driver");
  }

  const Model& m_;
  std::map<std::string, const Point*> coordinates_;  // points and vectors, first definition
  std::map<std::string, Equation> equations_;        // constraints and drivers, first definition
  std::map<std::string, size_t> owner_;              // unknown -> group
  std::map<std::string, size_t> equation_owner_;     // equation -> group
  std::vector<GroupEdge> edges_;                     // by group index, each pair once
  std::vector<std::vector<size_t>> preds_;
  std::map<size_t, std::vector<bool>> ancestors_;
};

}  // namespace

Diagnostics CheckStructure(const Model& model) { return Checker(model).Run(); }

}  // namespace gesim::model
