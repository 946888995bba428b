#include "gesim/kinematics/system.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "gesim/core/error.h"
#include "gesim/kinematics/decomposition.h"
#include "gesim/kinematics/system_data.h"
#include "gesim/model/group_resolution.h"

namespace gesim::kinematics {

namespace {

using model::Constraint;
using model::Driver;

const char* const kAxisNames[3] = {"x", "y", "z"};

// A linear form sum c_i q_i + k over global coordinates.
struct Lin {
  std::vector<std::pair<int, double>> c;
  double k = 0.0;
};

Lin operator-(Lin x, const Lin& y) {
  for (auto [i, v] : y.c) x.c.emplace_back(i, -v);
  x.k -= y.k;
  return x;
}

// Compiles the elements of a model into coordinates, equations and terms.
class Compiler {
 public:
  Compiler(const model::Model& m, const std::string& file, SystemData& d)
      : m_(m), file_(file), d_(d) {}

  void Run() {
    d_.file = file_;
    d_.model = m_;
    d_.space = m_.dimension;
    if (m_.dimension != 2 && m_.dimension != 3) {
      Fail(m_.settings.where.line, "",
           "the model dimension must be 2 or 3, not " + std::to_string(m_.dimension));
    }
    for (const auto& p : m_.points) AddElement(p, false);
    for (const auto& v : m_.vectors) AddElement(v, true);
    d_.dimension = static_cast<int>(d_.coordinates.size());
    one_ = d_.dimension;
    d_.slots.push_back(TimeSlot{});  // slot 0: the constant 1
    for (const auto& c : m_.constraints) CompileConstraint(c);
    for (const auto& dr : m_.drivers) CompileDriver(dr);
    for (const auto& o : m_.outputs) CompileOutput(o);
  }

 private:
  [[noreturn]] void Fail(int line, const std::string& element, const std::string& message) const {
    throw ModelError(file_, line, element, message);
  }

  void AddElement(const model::Point& p, bool is_vector) {
    const char* what = is_vector ? "vector" : "point";
    if (elements_.count(p.name)) {
      Fail(p.where.line, p.name, std::string("duplicate name '") + p.name + "'");
    }
    if (static_cast<int>(p.at.size()) != m_.dimension) {
      Fail(p.where.line, p.name,
           std::string(what) + " '" + p.name + "' has " + std::to_string(p.at.size()) +
               " coordinates in a model of dimension " + std::to_string(m_.dimension) +
               "; give exactly " + std::to_string(m_.dimension));
    }
    Element e{is_vector, p.fixed, p.where.line, static_cast<int>(d_.coordinates.size())};
    elements_[p.name] = e;
    for (int k = 0; k < m_.dimension; ++k) {
      Coordinate c;
      c.name = p.name + "." + kAxisNames[k];
      c.element = p.name;
      c.axis = k;
      c.fixed = p.fixed;
      c.initial = p.at[k].value;
      if (!std::isfinite(c.initial)) {
        Fail(p.where.line, p.name, "coordinate " + c.name + " is not a finite number");
      }
      d_.coordinate_index[c.name] = static_cast<int>(d_.coordinates.size());
      d_.coordinates.push_back(std::move(c));
    }
  }

  struct Element {
    bool is_vector = false;
    bool fixed = false;
    int line = 0;
    int first = 0;  // index of its x coordinate
  };

  // The element `name`, which must be a point (kind 0), a vector (1) or either (2).
  const Element& Get(const std::string& name, int kind, int line, const std::string& owner) const {
    auto it = elements_.find(name);
    if (name.empty()) Fail(line, owner, "'" + owner + "' is missing a point or vector name");
    if (it == elements_.end()) {
      Fail(line, owner, "'" + owner + "' refers to '" + name + "', which is not a point or vector");
    }
    if (kind == 0 && it->second.is_vector) {
      Fail(line, owner, "'" + owner + "' needs a point, but '" + name + "' is a vector");
    }
    if (kind == 1 && !it->second.is_vector) {
      Fail(line, owner, "'" + owner + "' needs a vector, but '" + name + "' is a point");
    }
    return it->second;
  }

  Lin Comp(const Element& e, int k) const { return Lin{{{e.first + k, 1.0}}, 0.0}; }

  // Component k of an operand (a vector, or to - from of two points).
  Lin OperandComp(const model::Operand& op, int k, int line, const std::string& owner) const {
    if (op.is_vector()) return Comp(Get(op.vector, 1, line, owner), k);
    return Comp(Get(op.to, 0, line, owner), k) - Comp(Get(op.from, 0, line, owner), k);
  }

  OperandData OperandCoords(const model::Operand& op, int line, const std::string& owner) const {
    OperandData o;
    for (int k = 0; k < m_.dimension; ++k) {
      if (op.is_vector()) {
        o.to[k] = Get(op.vector, 1, line, owner).first + k;
      } else {
        o.to[k] = Get(op.to, 0, line, owner).first + k;
        o.from[k] = Get(op.from, 0, line, owner).first + k;
      }
    }
    return o;
  }

  // ---- equation building
  void Begin(const std::string& element, int count, bool driver, int line) {
    for (int i = 0; i < count; ++i) {
      Equation e;
      e.name = count == 1 ? element : element + "[" + std::to_string(i) + "]";
      e.element = element;
      e.is_driver = driver;
      e.line = line;
      d_.equations.push_back(std::move(e));
      d_.equation_terms.emplace_back();
    }
    current_ = static_cast<int>(d_.equations.size()) - count;
  }
  std::vector<RawTerm>& Eq(int i) { return d_.equation_terms[current_ + i]; }

  void AddConst(int eq, double v, int slot) { Eq(eq).push_back({v, slot, one_, one_, false}); }
  void AddLinear(int eq, const Lin& l, double s, int slot) {
    for (auto [i, c] : l.c) Eq(eq).push_back({s * c, slot, i, one_, false});
    if (l.k != 0.0) AddConst(eq, s * l.k, slot);
  }
  // q_i - q_j with i != j, and no constant.
  static bool IsDifference(const Lin& l) {
    return l.c.size() == 2 && l.k == 0.0 && l.c[0].second == 1.0 && l.c[1].second == -1.0 &&
           l.c[0].first != l.c[1].first;
  }
  void AddProduct(int eq, const Lin& x, const Lin& y, double s, int slot) {
    if (IsDifference(x) && x.c == y.c) {
      // (q_i - q_j)^2 as a square: expanded, it would cancel digits far from the origin.
      Eq(eq).push_back({s, slot, x.c[0].first, x.c[1].first, true});
      return;
    }
    for (auto [i, ci] : x.c) {
      for (auto [j, cj] : y.c) Eq(eq).push_back({s * ci * cj, slot, i, j, false});
    }
    if (y.k != 0.0) AddLinear(eq, Lin{x.c, 0.0}, s * y.k, slot);
    if (x.k != 0.0) AddLinear(eq, Lin{y.c, 0.0}, s * x.k, slot);
    if (x.k != 0.0 && y.k != 0.0) AddConst(eq, s * x.k * y.k, slot);
  }
  // x . y over all components.
  void AddDot(int eq, const std::vector<Lin>& x, const std::vector<Lin>& y, double s, int slot) {
    for (size_t k = 0; k < x.size(); ++k) AddProduct(eq, x[k], y[k], s, slot);
  }

  std::vector<Lin> PointDiff(const std::string& from, const std::string& to, int line,
                             const std::string& owner) const {
    const Element& a = Get(from, 0, line, owner);
    const Element& b = Get(to, 0, line, owner);
    std::vector<Lin> r;
    for (int k = 0; k < m_.dimension; ++k) r.push_back(Comp(b, k) - Comp(a, k));
    return r;
  }
  std::vector<Lin> VectorOf(const std::string& name, int line, const std::string& owner) const {
    const Element& v = Get(name, 1, line, owner);
    std::vector<Lin> r;
    for (int k = 0; k < m_.dimension; ++k) r.push_back(Comp(v, k));
    return r;
  }
  std::vector<Lin> OperandOf(const model::Operand& op, int line, const std::string& owner) const {
    std::vector<Lin> r;
    for (int k = 0; k < m_.dimension; ++k) r.push_back(OperandComp(op, k, line, owner));
    return r;
  }

  void Need(bool ok, int line, const std::string& owner, const std::string& message) const {
    if (!ok) Fail(line, owner, "'" + owner + "': " + message);
  }

  // ---- constraints
  void CompileConstraint(const Constraint& c) {
    const int line = c.where.line;
    const int dim = m_.dimension;
    const std::string& n = c.name;
    switch (c.kind) {
      case Constraint::Kind::kDistance: {
        Need(c.points.size() == 2, line, n, "a distance needs two points");
        Need(std::isfinite(c.length.value) && c.length.value > 0.0, line, n,
             "the length must be a positive finite number");
        Begin(n, 1, false, line);
        const auto r = PointDiff(c.points[0], c.points[1], line, n);
        AddDot(0, r, r, 1.0, 0);
        AddConst(0, -c.length.value * c.length.value, 0);
        break;
      }
      case Constraint::Kind::kUnit: {
        Need(c.vectors.size() == 1, line, n, "a unit constraint needs one vector");
        Begin(n, 1, false, line);
        const auto u = VectorOf(c.vectors[0], line, n);
        AddDot(0, u, u, 1.0, 0);
        AddConst(0, -1.0, 0);
        break;
      }
      case Constraint::Kind::kDot: {
        Need(std::isfinite(c.value.value), line, n, "the value must be a finite number");
        const auto a = OperandOf(c.a, line, n);
        const auto b = OperandOf(c.b, line, n);
        Begin(n, 1, false, line);
        AddDot(0, a, b, 1.0, 0);
        AddConst(0, -c.value.value, 0);
        break;
      }
      case Constraint::Kind::kLinear: {
        Need(c.coefficients.size() == c.terms.size(), line, n,
             "needs one coefficient per term (" + std::to_string(c.coefficients.size()) +
                 " coefficients, " + std::to_string(c.terms.size()) + " terms)");
        const Element& target = Get(c.target, 2, line, n);
        const Element* base = c.base.empty() ? nullptr : &Get(c.base, 2, line, n);
        Need(base != nullptr || target.is_vector, line, n,
             "a point target needs a base point (target = base + sum c_k term_k)");
        Need(base == nullptr || base->is_vector == target.is_vector, line, n,
             "target and base must both be points or both be vectors");
        for (const auto& s : c.coefficients) {
          Need(std::isfinite(s.value), line, n, "a coefficient is not a finite number");
        }
        std::vector<std::vector<Lin>> terms;
        for (const auto& t : c.terms) terms.push_back(OperandOf(t, line, n));
        Begin(n, dim, false, line);
        for (int k = 0; k < dim; ++k) {
          AddLinear(k, Comp(target, k), 1.0, 0);
          if (base) AddLinear(k, Comp(*base, k), -1.0, 0);
          for (size_t i = 0; i < terms.size(); ++i) {
            AddLinear(k, terms[i][k], -c.coefficients[i].value, 0);
          }
        }
        break;
      }
      case Constraint::Kind::kSpherical: {
        Need(c.points.size() == 2, line, n, "a spherical joint needs two points");
        const auto r = PointDiff(c.points[1], c.points[0], line, n);
        Begin(n, dim, false, line);
        for (int k = 0; k < dim; ++k) AddLinear(k, r[k], 1.0, 0);
        break;
      }
      case Constraint::Kind::kRevolute: {
        Need(c.points.size() == 2, line, n, "a revolute joint needs two points");
        Need(dim == 2 || c.vectors.size() == 2, line, n,
             "a spatial revolute joint needs two vectors (its axis on each body)");
        const auto r = PointDiff(c.points[1], c.points[0], line, n);
        std::vector<Lin> w;
        if (dim == 3) {
          const auto v0 = VectorOf(c.vectors[0], line, n);
          const auto v1 = VectorOf(c.vectors[1], line, n);
          for (int k = 0; k < 3; ++k) w.push_back(v0[k] - v1[k]);
        }
        Begin(n, dim == 3 ? 6 : dim, false, line);
        for (int k = 0; k < dim; ++k) AddLinear(k, r[k], 1.0, 0);
        for (size_t k = 0; k < w.size(); ++k) AddLinear(dim + static_cast<int>(k), w[k], 1.0, 0);
        break;
      }
      case Constraint::Kind::kUniversal: {
        Need(c.points.size() == 2, line, n, "a universal joint needs two points");
        Need(c.vectors.size() == 2, line, n, "a universal joint needs two vectors");
        const auto r = PointDiff(c.points[1], c.points[0], line, n);
        const auto v0 = VectorOf(c.vectors[0], line, n);
        const auto v1 = VectorOf(c.vectors[1], line, n);
        Begin(n, dim + 1, false, line);
        for (int k = 0; k < dim; ++k) AddLinear(k, r[k], 1.0, 0);
        AddDot(dim, v0, v1, 1.0, 0);
        break;
      }
      case Constraint::Kind::kCylindrical:
      case Constraint::Kind::kPrismatic: {
        const bool prismatic = c.kind == Constraint::Kind::kPrismatic;
        Need(c.points.size() == 2, line, n, "needs two points on the axis");
        Need(c.vectors.size() == 2, line, n,
             "needs two vectors (the axis on each body; the same name twice when shared)");
        Need(static_cast<int>(c.normals.size()) == dim - 1, line, n,
             "needs " + std::to_string(dim - 1) + " normals of the axis");
        Need(!prismatic || c.lock.size() == 2, line, n,
             "a prismatic joint needs two lock vectors kept perpendicular");
        const bool shared = c.vectors[0] == c.vectors[1];
        const auto v0 = VectorOf(c.vectors[0], line, n);
        const auto v1 = VectorOf(c.vectors[1], line, n);
        const auto r = PointDiff(c.points[0], c.points[1], line, n);
        std::vector<std::vector<Lin>> normals;
        for (const auto& nm : c.normals) normals.push_back(VectorOf(nm, line, n));
        std::vector<Lin> l0, l1;
        if (prismatic) {
          l0 = VectorOf(c.lock[0], line, n);
          l1 = VectorOf(c.lock[1], line, n);
        }
        const int count = (shared ? 0 : dim) + (dim - 1) + (prismatic ? 1 : 0);
        Begin(n, count, false, line);
        int e = 0;
        if (!shared) {
          for (int k = 0; k < dim; ++k) AddLinear(e++, v0[k] - v1[k], 1.0, 0);
        }
        for (const auto& nv : normals) AddDot(e++, r, nv, 1.0, 0);
        if (prismatic) AddDot(e++, l0, l1, 1.0, 0);
        break;
      }
    }
  }

  // ---- drivers
  int AddLaw(const model::MotionLaw& law, int line, const std::string& owner) {
    try {
      d_.laws.emplace_back(law);
    } catch (const ModelError& e) {
      Fail(e.line() > 0 ? e.line() : line, owner, "'" + owner + "': " + std::string(e.what()) + "");
    }
    const int l = static_cast<int>(d_.laws.size()) - 1;
    d_.law_slot.push_back(Slot({TimeSlot::Kind::kLaw, l, -1, 0}));
    return l;
  }
  int Slot(const TimeSlot& s) {
    for (size_t i = 0; i < d_.slots.size(); ++i) {
      if (d_.slots[i] == s) return static_cast<int>(i);
    }
    d_.slots.push_back(s);
    return static_cast<int>(d_.slots.size()) - 1;
  }

  void CompileDriver(const Driver& dr) {
    const int line = dr.where.line;
    const int dim = m_.dimension;
    const std::string& n = dr.name;
    switch (dr.kind) {
      case Driver::Kind::kCoordinate: {
        const Element& e = Get(dr.point, 2, line, n);
        Need(dr.axis >= 0 && dr.axis < dim, line, n,
             "axis " + std::to_string(dr.axis) + " is out of range (0 .. " +
                 std::to_string(dim - 1) + ")");
        const int law = AddLaw(dr.law, line, n);
        Begin(n, 1, true, line);
        AddLinear(0, Comp(e, dr.axis), 1.0, 0);
        AddConst(0, -1.0, d_.law_slot[law]);
        break;
      }
      case Driver::Kind::kDistance: {
        Need(dr.points.size() == 2, line, n, "a distance driver needs two points");
        const auto r = PointDiff(dr.points[0], dr.points[1], line, n);
        const int law = AddLaw(dr.law, line, n);
        Begin(n, 1, true, line);
        AddDot(0, r, r, 1.0, 0);
        AddConst(0, -1.0, Slot({TimeSlot::Kind::kLawSquared, law, -1, 0}));
        break;
      }
      case Driver::Kind::kAngle: {
        const auto a = OperandOf(dr.a, line, n);
        const auto b = OperandOf(dr.b, line, n);
        std::vector<double> axis = {0.0, 0.0, 1.0};
        if (dim == 3) {
          const Element& ax = Get(dr.rotation_axis, 1, line, n);
          Need(ax.fixed, line, n,
               "the rotation axis '" + dr.rotation_axis +
                   "' of a spatial angle driver must be "
                   "a fixed vector");
          for (int k = 0; k < 3; ++k) axis[k] = d_.coordinates[ax.first + k].initial;
        }
        const int law = AddLaw(dr.law, line, n);
        const int cos_slot = Slot({TimeSlot::Kind::kCosLaw, law, -1, 0});
        const int sin_slot = Slot({TimeSlot::Kind::kSinLaw, law, -1, 0});
        Begin(n, 1, true, line);
        // cos f * axis . (a x b) - sin f * a . b = sin(theta - f) |a||b| = 0
        if (dim == 2) {
          AddProduct(0, a[0], b[1], 1.0, cos_slot);
          AddProduct(0, a[1], b[0], -1.0, cos_slot);
        } else {
          for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3, k = (i + 2) % 3;
            if (axis[i] == 0.0) continue;
            AddProduct(0, a[j], b[k], axis[i], cos_slot);
            AddProduct(0, a[k], b[j], -axis[i], cos_slot);
          }
        }
        AddDot(0, a, b, -1.0, sin_slot);
        break;
      }
      case Driver::Kind::kOrientation: {
        Need(dim == 3, line, n, "an orientation driver needs a spatial (3D) model");
        Need(dr.vectors.size() == 3, line, n, "an orientation driver needs three vectors u v w");
        const auto u = VectorOf(dr.vectors[0], line, n);
        const auto v = VectorOf(dr.vectors[1], line, n);
        VectorOf(dr.vectors[2], line, n);
        Frame f;
        f.roll = AddLaw(dr.roll, line, n);
        f.pitch = AddLaw(dr.pitch, line, n);
        f.yaw = AddLaw(dr.yaw, line, n);
        d_.frames.push_back(f);
        const int frame = static_cast<int>(d_.frames.size()) - 1;
        const int first = static_cast<int>(d_.slots.size());
        for (int e = 0; e < 9; ++e) d_.slots.push_back({TimeSlot::Kind::kRotation, -1, frame, e});
        auto r = [&](int row, int col) { return first + row * 3 + col; };
        Begin(n, 3, true, line);
        // u . R e2 = 0, u . R e3 = 0, v . R e3 = 0
        for (int k = 0; k < 3; ++k) {
          AddLinear(0, u[k], 1.0, r(k, 1));
          AddLinear(1, u[k], 1.0, r(k, 2));
          AddLinear(2, v[k], 1.0, r(k, 2));
        }
        break;
      }
    }
  }

  void CompileOutput(const model::Output& o) {
    const int line = o.where.line;
    OutputData out;
    out.kind = o.kind;
    switch (o.kind) {
      case model::Output::Kind::kDistance:
        Need(o.points.size() == 2, line, o.name, "a distance output needs two points");
        out.b = OperandCoords(model::Operand{"", o.points[0], o.points[1]}, line, o.name);
        break;
      case model::Output::Kind::kCoordinate: {
        const Element& e = Get(o.point, 2, line, o.name);
        Need(o.axis >= 0 && o.axis < m_.dimension, line, o.name,
             "axis " + std::to_string(o.axis) + " is out of range");
        out.coordinate = e.first + o.axis;
        break;
      }
      case model::Output::Kind::kAngle:
        out.a = OperandCoords(o.a, line, o.name);
        out.b = OperandCoords(o.b, line, o.name);
        break;
    }
    d_.outputs.push_back(out);
    d_.output_names.push_back(o.name);
  }

  const model::Model& m_;
  const std::string& file_;
  SystemData& d_;
  std::map<std::string, Element> elements_;
  int one_ = 0;
  int current_ = 0;
};

// Folds fixed coordinates into the coefficients of products (and squares of two fixed
// coordinates, which become constants), orders a <= b, merges equal monomials and squares.
void Normalise(SystemData& d) {
  const int one = d.dimension;
  for (auto& terms : d.equation_terms) {
    for (auto& t : terms) {
      if (t.square) {
        if (d.coordinates[t.a].fixed && d.coordinates[t.b].fixed) {
          const double diff = d.coordinates[t.a].initial - d.coordinates[t.b].initial;
          t = {t.coef * diff * diff, t.slot, one, one, false};
        } else if (t.a > t.b) {
          std::swap(t.a, t.b);
        }
        continue;
      }
      for (int* x : {&t.a, &t.b}) {
        if (*x != one && d.coordinates[*x].fixed) {
          t.coef *= d.coordinates[*x].initial;
          *x = one;
        }
      }
      if (t.a > t.b) std::swap(t.a, t.b);
    }
    std::sort(terms.begin(), terms.end(), [](const RawTerm& x, const RawTerm& y) {
      return std::tie(x.square, x.slot, x.a, x.b) < std::tie(y.square, y.slot, y.a, y.b);
    });
    std::vector<RawTerm> merged;
    for (const auto& t : terms) {
      if (!merged.empty() && merged.back().square == t.square && merged.back().slot == t.slot &&
          merged.back().a == t.a && merged.back().b == t.b) {
        merged.back().coef += t.coef;
      } else {
        merged.push_back(t);
      }
    }
    std::erase_if(merged, [](const RawTerm& t) { return t.coef == 0.0; });
    terms = std::move(merged);
  }
}

// 3x3 matrices, row-major.
using M3 = std::array<double, 9>;

M3 Mul(const M3& x, const M3& y) {
  M3 r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += x[i * 3 + k] * y[k * 3 + j];
      r[i * 3 + j] = s;
    }
  }
  return r;
}

// Rotation about `axis` by the angle jet a: the matrix and its first and second time derivatives.
void RotationJet(int axis, const Jet& a, M3& r, M3& dr, M3& ddr) {
  const double c = std::cos(a.value), s = std::sin(a.value);
  M3 m{}, m1{}, m2{};  // R, dR/dtheta, d2R/dtheta2
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  m[axis * 4] = 1.0;
  m[i * 3 + i] = c;
  m[i * 3 + j] = -s;
  m[j * 3 + i] = s;
  m[j * 3 + j] = c;
  m1[i * 3 + i] = -s;
  m1[i * 3 + j] = -c;
  m1[j * 3 + i] = c;
  m1[j * 3 + j] = -s;
  m2[i * 3 + i] = -c;
  m2[i * 3 + j] = s;
  m2[j * 3 + i] = -s;
  m2[j * 3 + j] = -c;
  r = m;
  for (int k = 0; k < 9; ++k) {
    dr[k] = m1[k] * a.rate;
    ddr[k] = m2[k] * a.rate * a.rate + m1[k] * a.accel;
  }
}

}  // namespace

void SystemData::EvaluateSlots(double t, Jet* out) const {
  const int n = static_cast<int>(slots.size());
  for (int s = 0; s < n; ++s) {
    const TimeSlot& slot = slots[s];
    switch (slot.kind) {
      case TimeSlot::Kind::kOne:
        out[s] = {1.0, 0.0, 0.0};
        break;
      case TimeSlot::Kind::kLaw:
        out[s] = laws[slot.law].Evaluate(t);
        break;
      case TimeSlot::Kind::kLawSquared: {
        const Jet& f = out[law_slot[slot.law]];
        out[s] = {f.value * f.value, 2.0 * f.value * f.rate,
                  2.0 * (f.rate * f.rate + f.value * f.accel)};
        break;
      }
      case TimeSlot::Kind::kCosLaw: {
        const Jet& f = out[law_slot[slot.law]];
        const double c = std::cos(f.value), sn = std::sin(f.value);
        out[s] = {c, -sn * f.rate, -c * f.rate * f.rate - sn * f.accel};
        break;
      }
      case TimeSlot::Kind::kSinLaw: {
        const Jet& f = out[law_slot[slot.law]];
        const double c = std::cos(f.value), sn = std::sin(f.value);
        out[s] = {sn, c * f.rate, -sn * f.rate * f.rate + c * f.accel};
        break;
      }
      case TimeSlot::Kind::kRotation: {
        // The frame's nine slots are consecutive: compute R, R', R'' once at entry 0.
        const Frame& fr = frames[slot.frame];
        M3 z, dz, ddz, y, dy, ddy, x, dx, ddx;
        RotationJet(2, out[law_slot[fr.yaw]], z, dz, ddz);
        RotationJet(1, out[law_slot[fr.pitch]], y, dy, ddy);
        RotationJet(0, out[law_slot[fr.roll]], x, dx, ddx);
        // R = (ZY) X, R' = (ZY)' X + (ZY) X', R'' = (ZY)'' X + 2 (ZY)' X' + (ZY) X''.
        const M3 zy = Mul(z, y);
        const M3 zy1a = Mul(dz, y), zy1b = Mul(z, dy);
        const M3 zy2a = Mul(ddz, y), zy2b = Mul(z, ddy), zy2c = Mul(dz, dy);
        M3 zy1, zy2;
        for (int k = 0; k < 9; ++k) {
          zy1[k] = zy1a[k] + zy1b[k];
          zy2[k] = zy2a[k] + zy2b[k] + 2.0 * zy2c[k];
        }
        const M3 r = Mul(zy, x);
        const M3 p1 = Mul(zy1, x), p2 = Mul(zy, dx);
        const M3 q1 = Mul(zy2, x), q2 = Mul(zy1, dx), q3 = Mul(zy, ddx);
        M3 dr, ddr;
        for (int k = 0; k < 9; ++k) {
          dr[k] = p1[k] + p2[k];
          ddr[k] = q1[k] + 2.0 * q2[k] + q3[k];
        }
        for (int k = 0; k < 9; ++k) out[s + k] = {r[k], dr[k], ddr[k]};
        s += 8;
        break;
      }
    }
  }
}

std::unique_ptr<SystemData> CompileEquations(const model::Model& model, const std::string& file) {
  auto d = std::make_unique<SystemData>();
  Compiler(model, file, *d).Run();
  Normalise(*d);
  return d;
}

namespace {

[[noreturn]] void Fail(const SystemData& d, int line, const std::string& element,
                       const std::string& message) {
  throw ModelError(d.file, line, element, message);
}

// A group's members as coordinate and equation indices, in the list's order.
struct GroupMembers {
  std::vector<int> unknowns, equations;
};

// The coordinates and equations each group lists; throws for a name that is no unknown point or
// vector, or no constraint or driver.
std::vector<GroupMembers> CollectMembers(const SystemData& d,
                                         const std::vector<model::Group>& groups) {
  const int ncoord = d.dimension;
  const int neq = static_cast<int>(d.equations.size());
  std::map<std::string, std::vector<int>> element_eqs;
  for (int e = 0; e < neq; ++e) element_eqs[d.equations[e].element].push_back(e);
  // An element's coordinates by name: a look-up per listed unknown, not a scan of them all (an
  // automatic decomposition of a long chain has as many groups as elements).
  std::unordered_map<std::string, std::vector<int>> element_coords;
  for (int c = 0; c < ncoord; ++c) element_coords[d.coordinates[c].element].push_back(c);
  const std::vector<int> no_coords;
  std::vector<GroupMembers> members;
  members.reserve(groups.size());
  for (const auto& mg : groups) {
    GroupMembers g;
    for (const auto& u : mg.unknowns) {
      const int line = mg.unknowns_where.line ? mg.unknowns_where.line : mg.where.line;
      auto coords = element_coords.find(u);
      const bool found = coords != element_coords.end();
      for (int c : found ? coords->second : no_coords) {
        if (d.coordinates[c].fixed) {
          Fail(d, line, mg.name,
               "group '" + mg.name + "' lists '" + u +
                   "' as an unknown, but it is fixed; remove it or make it unknown");
        }
        g.unknowns.push_back(c);
      }
      if (!found) {
        Fail(d, line, mg.name,
             "group '" + mg.name + "' lists unknown '" + u + "', which is not a point or vector");
      }
    }
    for (const auto& e : mg.equations) {
      const int line = mg.equations_where.line ? mg.equations_where.line : mg.where.line;
      auto it = element_eqs.find(e);
      if (it == element_eqs.end()) {
        Fail(d, line, mg.name,
             "group '" + mg.name + "' lists equation '" + e +
                 "', which is not a constraint or driver");
      }
      for (int q : it->second) g.equations.push_back(q);
    }
    members.push_back(std::move(g));
  }
  return members;
}

// Every unknown coordinate and every equation in exactly one group, and no group with fewer
// equations than unknowns. Returns the group (list index) of each coordinate, -1 when fixed.
std::vector<int> CheckOwnership(const SystemData& d, const std::vector<model::Group>& groups,
                                const std::vector<GroupMembers>& members) {
  const int ncoord = d.dimension;
  const int neq = static_cast<int>(d.equations.size());
  std::vector<int> coord_group(ncoord, -1), eq_group(neq, -1);
  for (size_t g = 0; g < members.size(); ++g) {
    const model::Group& mg = groups[g];
    for (int c : members[g].unknowns) {
      if (coord_group[c] >= 0) {
        Fail(d, mg.where.line, mg.name,
             "coordinate " + d.coordinates[c].name + " is an unknown of groups '" +
                 groups[coord_group[c]].name + "' and '" + mg.name + "'; keep it in one");
      }
      coord_group[c] = static_cast<int>(g);
    }
    for (int e : members[g].equations) {
      if (eq_group[e] >= 0) {
        Fail(d, mg.where.line, mg.name,
             "equation '" + d.equations[e].element + "' is in groups '" + groups[eq_group[e]].name +
                 "' and '" + mg.name + "'; keep it in one");
      }
      eq_group[e] = static_cast<int>(g);
    }
  }
  for (int c = 0; c < ncoord; ++c) {
    if (!d.coordinates[c].fixed && coord_group[c] < 0) {
      const std::string& el = d.coordinates[c].element;
      const model::Point* p = nullptr;
      for (const auto& x : d.model.points) p = x.name == el ? &x : p;
      for (const auto& x : d.model.vectors) p = x.name == el ? &x : p;
      Fail(d, p ? p->where.line : 0, el,
           "unknown '" + el + "' is in no group; add it to the group that solves it");
    }
  }
  for (int e = 0; e < neq; ++e) {
    if (eq_group[e] < 0) {
      Fail(d, d.equations[e].line, d.equations[e].element,
           "'" + d.equations[e].element + "' is in no group; add it to the group it belongs to");
    }
  }
  for (size_t g = 0; g < members.size(); ++g) {
    // More equations than unknowns is a group with redundant constraints (solved in the
    // least-squares sense, docs/kinematics.md); fewer leaves unknowns undetermined.
    const GroupMembers& m = members[g];
    if (m.unknowns.size() > m.equations.size()) {
      Fail(d, groups[g].where.line, groups[g].name,
           "group '" + groups[g].name + "' has " + std::to_string(m.unknowns.size()) +
               " unknown coordinates and only " + std::to_string(m.equations.size()) +
               " equations; a group needs an equation per unknown");
    }
  }
  return coord_group;
}

// The DAG from the one resolution, by level (the groups of one level contiguous); throws with
// this module's messages for a connection to a missing group, a self-loop or a cycle.
model::GroupResolution ResolveDag(const SystemData& d, const model::GroupList& list) {
  model::GroupResolution r = model::ResolveGroupList(d.model, list, model::GroupOrder::kLevels);
  if (r.ok()) return r;
  // The first connection at fault, in the order they are written.
  int bad = -1;
  bool self_loop = false;
  for (const model::GroupProblem& p : r.problems) {
    if (p.kind == model::GroupProblem::Kind::kUnknownGroup && (bad < 0 || p.connection < bad)) {
      bad = p.connection;
    }
  }
  for (const model::GroupEdge& e : r.edges) {
    if (e.from == e.to && (bad < 0 || e.connection < bad)) {
      bad = e.connection;
      self_loop = true;
    }
  }
  if (bad >= 0) {
    const model::Connection& c = r.connections[bad];
    if (self_loop) {
      Fail(d, c.where.line, c.from, "connection " + c.from + " -> " + c.to + " is a self-loop");
    }
    Fail(d, c.where.line, "",
         "connection " + c.from + " -> " + c.to + " names a group that does not exist");
  }
  const model::GroupProblem& p = *r.first_error();
  if (p.kind == model::GroupProblem::Kind::kCycle) {
    const model::Group& g = r.definitions[p.group];
    Fail(d, g.where.line, g.name,
         "the connections form a cycle through group '" + g.name + "'; the groups must form a DAG");
  }
  Fail(d, p.diagnostic.line, p.diagnostic.element, p.diagnostic.message);
}

// Whether one group is an ancestor of another, to check which coordinates a group's equations
// may use. A direct predecessor answers at once (every use of the automatic groups, and most of
// written ones); otherwise a search up the DAG. No n x n table: a chain of 10 000 groups would
// fill 10^8 entries.
class Ancestry {
 public:
  explicit Ancestry(const std::vector<model::ResolvedGroup>& groups)
      : groups_(groups), visited_(groups.size(), -1) {}

  bool IsAncestor(int g, int a) {
    const std::vector<int>& preds = groups_[g].predecessors;
    if (std::binary_search(preds.begin(), preds.end(), a)) return true;
    ++stamp_;
    search_.assign(preds.begin(), preds.end());
    for (int p : search_) visited_[p] = stamp_;
    for (size_t i = 0; i < search_.size(); ++i) {
      for (int q : groups_[search_[i]].predecessors) {
        if (q == a) return true;
        if (visited_[q] == stamp_) continue;
        visited_[q] = stamp_;
        search_.push_back(q);
      }
    }
    return false;
  }

 private:
  const std::vector<model::ResolvedGroup>& groups_;
  std::vector<int> visited_, search_;
  int stamp_ = 0;
};

// The Jacobian entries (column, row) of group `g` (resolved index) in its local numbering
// `local`; throws when an equation uses an unknown of a group that is not solved before it.
std::set<std::pair<int, int>> JacobianEntries(const SystemData& d,
                                              const std::vector<model::ResolvedGroup>& groups,
                                              const GroupInfo& info, int g,
                                              const std::vector<int>& local, Ancestry& ancestry) {
  std::set<std::pair<int, int>> entries;
  for (size_t r = 0; r < info.equations.size(); ++r) {
    const int e = info.equations[r];
    for (const RawTerm& t : d.equation_terms[e]) {
      for (int x : {t.a, t.b}) {
        if (x == d.dimension) continue;  // the sentinel "1"
        if (local[x] >= 0) {
          entries.insert({local[x], static_cast<int>(r)});
          continue;
        }
        const int owner = d.coordinate_group[x];
        if (owner >= 0 && !ancestry.IsAncestor(g, owner)) {
          const std::string& other = groups[owner].name;
          Fail(d, d.equations[e].line, d.equations[e].element,
               "'" + d.equations[e].element + "' (group '" + info.name + "') uses " +
                   d.coordinates[x].name + " of group '" + other +
                   "', which is not a predecessor; add the connection " + other + " -> " +
                   info.name + " or move the equation");
        }
      }
    }
  }
  return entries;
}

// Orders a group's terms by class (both own, one own, none), then round-robin over the rows.
void OrderTerms(std::vector<Term>& terms, int rows, int dummy, int& own2, int& own1) {
  std::vector<std::tuple<int, int, int, int>> key;  // class, rank in row, row, index
  std::vector<int> seen(3 * rows, 0);
  for (size_t i = 0; i < terms.size(); ++i) {
    const Term& t = terms[i];
    const int cls = t.jb != dummy ? 0 : (t.ja != dummy ? 1 : 2);
    key.emplace_back(cls, seen[cls * rows + t.row]++, t.row, static_cast<int>(i));
  }
  std::sort(key.begin(), key.end());
  std::vector<Term> sorted;
  for (const auto& k : key) sorted.push_back(terms[std::get<3>(k)]);
  own2 = 0;
  own1 = 0;
  for (const auto& k : key) {
    if (std::get<0>(k) == 0) ++own2;
    if (std::get<0>(k) <= 1) ++own1;
  }
  terms = std::move(sorted);
}

// A group's Jacobian pattern (CSC) from its entries, and its terms in local numbering.
GroupData BuildGroupData(const SystemData& d, const GroupInfo& info,
                         const std::set<std::pair<int, int>>& entries,
                         const std::vector<int>& local) {
  GroupData gd;
  const int n = static_cast<int>(info.unknowns.size());
  const int rows = static_cast<int>(info.equations.size());  // > n with redundant constraints
  gd.pattern.rows = rows;
  gd.pattern.cols = n;
  gd.pattern.column_starts.assign(n + 1, 0);
  for (const auto& [col, row] : entries) {
    gd.pattern.column_starts[col + 1]++;
    gd.pattern.row_indices.push_back(row);
  }
  for (int j = 0; j < n; ++j) gd.pattern.column_starts[j + 1] += gd.pattern.column_starts[j];
  const int dummy = gd.pattern.nonzeros();
  for (int r = 0; r < rows; ++r) {
    for (const RawTerm& t : d.equation_terms[info.equations[r]]) {
      Term term;
      term.coef = t.coef;
      term.slot = t.slot;
      term.row = r;
      term.a = t.a;
      term.b = t.b;
      if (local[term.a] < 0 && local[term.b] >= 0) std::swap(term.a, term.b);
      term.ja = local[term.a] >= 0 ? gd.pattern.Find(term.row, local[term.a]) : dummy;
      term.jb = local[term.b] >= 0 ? gd.pattern.Find(term.row, local[term.b]) : dummy;
      (t.square ? gd.squares : gd.terms).push_back(term);
    }
  }
  OrderTerms(gd.terms, rows, dummy, gd.own2, gd.own1);
  OrderTerms(gd.squares, rows, dummy, gd.square_own2, gd.square_own1);
  return gd;
}

}  // namespace

void CompileGroups(SystemData& d) {
  const model::Model& m = d.model;
  if (m.groups.empty()) {
    // Without groups (or with `groups: auto`), the finest DAG of square groups.
    const Decomposition auto_groups = DecomposeEquations(d);
    CompileGroupList(d, {auto_groups.groups, auto_groups.connections, /*implicit=*/true});
  } else {
    CompileGroupList(d, {m.groups, m.connections, /*implicit=*/false});
  }
}

void CompileGroupList(SystemData& d, const model::GroupList& list) {
  const std::vector<GroupMembers> members = CollectMembers(d, list.groups);
  const std::vector<int> coord_group = CheckOwnership(d, list.groups, members);
  const model::GroupResolution dag = ResolveDag(d, list);

  d.groups.clear();
  d.group_data.clear();
  d.coordinate_group.assign(d.dimension, -1);
  for (int c = 0; c < d.dimension; ++c) {
    if (coord_group[c] >= 0) d.coordinate_group[c] = dag.position[coord_group[c]];
  }
  Ancestry ancestry(dag.groups);
  // Local numbering of one group's unknowns (-1: not its own), reset after each group: one
  // array for all groups, not one per group.
  std::vector<int> local(d.dimension + 1, -1);
  for (size_t g = 0; g < dag.groups.size(); ++g) {
    GroupInfo info;
    static_cast<model::ResolvedGroup&>(info) = dag.groups[g];
    info.unknowns = members[dag.source[g]].unknowns;
    info.equations = members[dag.source[g]].equations;
    for (size_t k = 0; k < info.unknowns.size(); ++k) local[info.unknowns[k]] = static_cast<int>(k);
    const std::set<std::pair<int, int>> entries =
        JacobianEntries(d, dag.groups, info, static_cast<int>(g), local, ancestry);
    d.group_data.push_back(BuildGroupData(d, info, entries, local));
    for (int c : info.unknowns) local[c] = -1;
    d.groups.push_back(std::move(info));
  }
}

// ---- System

System::System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;
System::~System() = default;

System System::Compile(const model::Model& model, const std::string& file) {
  System s;
  s.data_ = CompileEquations(model, file);
  CompileGroups(*s.data_);
  return s;
}

const std::string& System::name() const { return data_->model.name; }
int System::dimension() const { return data_->space; }
const std::vector<Coordinate>& System::coordinates() const { return data_->coordinates; }
const std::vector<Equation>& System::equations() const { return data_->equations; }
const std::vector<GroupInfo>& System::groups() const { return data_->groups; }
std::vector<std::vector<int>> System::levels() const {
  std::vector<std::vector<int>> out;
  for (size_t g = 0; g < data_->groups.size(); ++g) {
    const int l = data_->groups[g].level;
    if (static_cast<int>(out.size()) <= l) out.resize(l + 1);
    out[l].push_back(static_cast<int>(g));
  }
  return out;
}
int System::FindCoordinate(const std::string& name) const {
  auto it = data_->coordinate_index.find(name);
  return it == data_->coordinate_index.end() ? -1 : it->second;
}
const model::Settings& System::settings() const { return data_->model.settings; }
const model::Model& System::model() const { return data_->model; }
int System::output_count() const { return static_cast<int>(data_->outputs.size()); }
const std::string& System::output_name(int i) const { return data_->output_names[i]; }

}  // namespace gesim::kinematics
