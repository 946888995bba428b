// The mechanism's sections of a model file: points, vectors, constraints, drivers (with their
// motion laws) and outputs.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "gesim/core/text.h"
#include "gesim/model/model_reader_internal.h"

namespace gesim::model::internal {

namespace {

using CKind = Constraint::Kind;
using DKind = Driver::Kind;
using OKind = Output::Kind;
using LType = MotionLaw::Type;

const std::vector<KindSpec<CKind>>& ConstraintKinds() {
  static const std::vector<KindSpec<CKind>> kinds = {
      {"distance", CKind::kDistance, {"points", "length"}},
      {"unit", CKind::kUnit, {"vector"}},
      {"dot", CKind::kDot, {"a", "b", "value", "angle"}},
      {"linear", CKind::kLinear, {"target", "base", "terms"}},
      {"spherical", CKind::kSpherical, {"points"}},
      {"revolute", CKind::kRevolute, {"points", "vectors"}},
      {"universal", CKind::kUniversal, {"points", "vectors"}},
      {"cylindrical", CKind::kCylindrical, {"points", "vectors", "normals"}},
      {"prismatic", CKind::kPrismatic, {"points", "vectors", "normals", "lock"}},
  };
  return kinds;
}

const std::vector<KindSpec<DKind>>& DriverKinds() {
  static const std::vector<KindSpec<DKind>> kinds = {
      {"coordinate", DKind::kCoordinate, {"point", "axis", "law"}},
      {"distance", DKind::kDistance, {"points", "law"}},
      {"angle", DKind::kAngle, {"a", "b", "axis", "law"}},
      {"orientation", DKind::kOrientation, {"vectors", "roll", "pitch", "yaw"}},
  };
  return kinds;
}

const std::vector<KindSpec<OKind>>& OutputKinds() {
  static const std::vector<KindSpec<OKind>> kinds = {
      {"distance", OKind::kDistance, {"points"}},
      {"coordinate", OKind::kCoordinate, {"point", "axis"}},
      {"angle", OKind::kAngle, {"a", "b"}},
  };
  return kinds;
}

const std::vector<KindSpec<LType>>& LawTypes() {
  static const std::vector<KindSpec<LType>> types = {
      {"constant", LType::kConstant, {"value"}},
      {"linear", LType::kLinear, {"value", "rate"}},
      {"harmonic", LType::kHarmonic, {"offset", "amplitude", "frequency", "phase"}},
      {"polynomial", LType::kPolynomial, {"coefficients"}},
      {"table", LType::kTable, {"t", "values"}},
  };
  return types;
}

template <typename K>
std::vector<std::string> KindNames(const std::vector<KindSpec<K>>& kinds) {
  std::vector<std::string> names;
  for (const auto& k : kinds) names.push_back(k.name);
  return names;
}

}  // namespace

template <typename K>
const KindSpec<K>* Reader::Kind(const YAML::Node& map, const std::vector<KindSpec<K>>& kinds,
                                const std::string& what, const std::string& element) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!(it->first.IsScalar() && it->first.Scalar() == "kind")) continue;
    const YAML::Node v = it->second;
    if (v.IsScalar()) {
      for (const auto& k : kinds) {
        if (v.Scalar() == k.name) return &k;
      }
    }
    Error(v, element, "unknown " + what + " kind " + Describe(v),
          "kinds are: " + Join(KindNames(kinds)));
    return nullptr;
  }
  Error(map, element, "a " + what + " needs a 'kind'",
        "add kind: one of " + Join(KindNames(kinds)));
  return nullptr;
}

template <typename K>
std::vector<std::string> Reader::KeysOf(const KindSpec<K>& spec) {
  std::vector<std::string> keys = {"name", "kind"};
  keys.insert(keys.end(), spec.keys.begin(), spec.keys.end());
  return keys;
}

std::optional<Operand> Reader::ReadOperand(const YAML::Node& n, const std::string& key,
                                           const std::string& element) {
  Operand op;
  if (n.IsScalar() && !n.Scalar().empty()) {
    op.vector = n.Scalar();
    return op;
  }
  if (n.IsSequence() && n.size() == 2 && n[0].IsScalar() && n[1].IsScalar() &&
      !n[0].Scalar().empty() && !n[1].Scalar().empty()) {
    op.from = n[0].Scalar();
    op.to = n[1].Scalar();
    return op;
  }
  Error(n, element,
        "'" + key + "' must be a vector name or [FROM, TO] (two points), not " + Describe(n),
        "write " + key + ": u (a vector) or " + key + ": [A, B] (the vector from A to B)");
  return std::nullopt;
}

std::optional<MotionLaw> Reader::Law(const YAML::Node& n, const std::string& key,
                                     const std::string& element) {
  const std::string example = "{type: linear, value: 0, rate: 1}";
  if (!n.IsMap()) {
    Error(n, element, "'" + key + "' must be a motion law map, not " + Describe(n),
          "write " + key + ": " + example);
    return std::nullopt;
  }
  MotionLaw law;
  law.where = Where(n);
  // A copy: yaml-cpp's iterator yields temporaries, so a pointer into one would dangle.
  std::optional<YAML::Node> type_copy;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == "type") type_copy = it->second;
  }
  const YAML::Node* type_node = type_copy ? &*type_copy : nullptr;
  std::vector<std::string> types = KindNames(LawTypes());
  if (type_node == nullptr || !type_node->IsScalar()) {
    Error(n, element, "the motion law '" + key + "' needs a 'type'",
          "add type: one of " + Join(types));
    return std::nullopt;
  }
  const std::string type = type_node->Scalar();
  auto spec = std::find_if(LawTypes().begin(), LawTypes().end(),
                           [&](const auto& k) { return type == k.name; });
  if (spec == LawTypes().end()) {
    Error(*type_node, element, "unknown motion law type '" + type + "'",
          "use one of " + Join(types));
    return std::nullopt;
  }
  law.type = spec->kind;
  std::vector<std::string> allowed = {"type"};
  allowed.insert(allowed.end(), spec->keys.begin(), spec->keys.end());
  const std::string what = type + " law '" + key + "'";
  Entries e = Map(n, allowed, what, element);
  const size_t errors = diagnostics_.size();
  auto scalar = [&](const std::string& k, Scalar& out, bool required) {
    const YAML::Node* v =
        required ? Require(e, n, k, "a " + what, element, k + ": NUMBER") : e.Find(k);
    if (v == nullptr) return;
    if (std::optional<Scalar> s = Number(*v, k, element)) out = *s;
  };
  auto list = [&](const std::string& k, std::vector<Scalar>& out) {
    const YAML::Node* v = Require(e, n, k, "a " + what, element, k + ": [...]");
    if (v == nullptr) return;
    if (auto s = Numbers(*v, k, element, -1)) out = *s;
  };
  switch (law.type) {
    case LType::kConstant:
      scalar("value", law.value, true);
      break;
    case LType::kLinear:
      scalar("value", law.value, true);
      scalar("rate", law.rate, true);
      break;
    case LType::kHarmonic:
      // offset and phase default to 0: a plain sine is the common case.
      law.offset = 0.0;
      law.phase = 0.0;
      scalar("offset", law.offset, false);
      scalar("amplitude", law.amplitude, true);
      scalar("frequency", law.frequency, true);
      scalar("phase", law.phase, false);
      break;
    case LType::kPolynomial:
      list("coefficients", law.coefficients);
      break;
    case LType::kTable:
      list("t", law.times);
      list("values", law.values);
      break;
  }
  if (diagnostics_.size() != errors) return std::nullopt;
  return law;
}

void Reader::ReadPointList(const YAML::Node& n, const std::string& section, const std::string& what,
                           std::vector<Point>& out) {
  const std::string example = "{name: A, fixed: [0, 0, 0]} or {name: B, at: [1, 0, 0]}";
  for (const YAML::Node& item : Items(n, section, example)) {
    Point p;
    p.where = Where(item);
    p.name = ElementName(item, what, example);
    Entries e = Map(item, {"name", "fixed", "at"}, "a " + what, p.name);
    const YAML::Node* fixed = e.Find("fixed");
    const YAML::Node* at = e.Find("at");
    if ((fixed == nullptr) == (at == nullptr)) {
      Error(item, p.name,
            fixed ? "a " + what + " is either fixed or an unknown, not both"
                  : "a " + what + " needs its coordinates",
            "write fixed: [...] for a constant, or at: [...] for an unknown and its initial "
            "guess");
    } else {
      p.fixed = fixed != nullptr;
      if (auto v = Numbers(fixed ? *fixed : *at, fixed ? "fixed" : "at", p.name, Dimension())) {
        p.at = *v;
      }
    }
    out.push_back(std::move(p));
  }
}

void Reader::ReadPoints(const YAML::Node& n) { ReadPointList(n, "points", "point", model_.points); }

void Reader::ReadVectors(const YAML::Node& n) {
  ReadPointList(n, "vectors", "vector", model_.vectors);
}

void Reader::ReadConstraints(const YAML::Node& n) {
  const std::string example = "{name: c1, kind: distance, points: [A, B], length: 1}";
  for (const YAML::Node& item : Items(n, "constraints", example)) {
    Constraint c;
    c.where = Where(item);
    c.name = ElementName(item, "constraint", example);
    const KindSpec<CKind>* spec = Kind(item, ConstraintKinds(), "constraint", c.name);
    if (spec == nullptr) {
      model_.constraints.push_back(std::move(c));
      continue;
    }
    c.kind = spec->kind;
    const std::string what = std::string("a ") + spec->name + " constraint";
    Entries e = Map(item, KeysOf(*spec), what, c.name);
    auto req = [&](const std::string& key, const std::string& ex) {
      return Require(e, item, key, what, c.name, ex);
    };
    auto names = [&](const std::string& key, int count, const std::string& kind_of,
                     std::vector<std::string>& out, bool required) {
      const YAML::Node* v = required ? req(key, key + ": [...]") : e.Find(key);
      if (v == nullptr) return;
      if (auto s = Names(*v, key, c.name, count, kind_of)) out = *s;
    };
    auto operand = [&](const std::string& key, Operand& out) {
      if (const YAML::Node* v = req(key, key + ": u or " + key + ": [A, B]")) {
        if (auto op = ReadOperand(*v, key, c.name)) out = *op;
      }
    };
    switch (c.kind) {
      case CKind::kDistance:
        names("points", 2, "point names", c.points, true);
        if (const YAML::Node* v = req("length", "length: 1.0")) {
          if (auto s = Number(*v, "length", c.name)) c.length = *s;
        }
        break;
      case CKind::kUnit:
        if (const YAML::Node* v = req("vector", "vector: u")) {
          if (auto s = Name(*v, "vector", c.name, "a vector name")) c.vectors = {*s};
        }
        break;
      case CKind::kDot:
        ReadDot(item, e, c, operand);
        break;
      case CKind::kLinear:
        ReadLinear(item, e, c);
        break;
      case CKind::kSpherical:
        names("points", 2, "point names", c.points, true);
        break;
      case CKind::kRevolute:
        names("points", 2, "point names", c.points, true);
        names("vectors", 2, "vector names", c.vectors, false);
        break;
      case CKind::kUniversal:
        names("points", 2, "point names", c.points, true);
        names("vectors", 2, "vector names", c.vectors, true);
        break;
      case CKind::kCylindrical:
      case CKind::kPrismatic:
        names("points", 2, "point names", c.points, true);
        names("vectors", 2, "vector names", c.vectors, true);
        names("normals", -1, "vector names", c.normals, true);
        if (c.kind == CKind::kPrismatic) names("lock", 2, "vector names", c.lock, true);
        break;
    }
    model_.constraints.push_back(std::move(c));
  }
}

template <typename F>
void Reader::ReadDot(const YAML::Node& item, const Entries& e, Constraint& c, F&& operand) {
  operand("a", c.a);
  operand("b", c.b);
  const YAML::Node* value = e.Find("value");
  const YAML::Node* angle = e.Find("angle");
  if ((value == nullptr) == (angle == nullptr)) {
    Error(item, c.name,
          value ? "a dot constraint takes 'value' or 'angle', not both"
                : "a dot constraint needs 'value' (the dot product) or 'angle'",
          "write value: 0 (perpendicular), or angle: \"pi/3\" between two vectors");
    return;
  }
  if (value) {
    if (auto s = Number(*value, "value", c.name)) c.value = *s;
    return;
  }
  if (!c.a.is_vector() || !c.b.is_vector()) {
    Error(*angle, c.name, "'angle' is only meaningful between two unit vectors",
          "use value: (the dot product) when an operand is a point difference");
    return;
  }
  if (auto s = Number(*angle, "angle", c.name)) {
    // Stored as the dot product it prescribes; the text keeps the angle readable on saving.
    char buffer[64];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, s->value);
    const std::string angle_text =
        s->text.empty() ? std::string(buffer, ec == std::errc() ? end : buffer) : s->text;
    c.value = Scalar(std::cos(s->value), "cos(" + angle_text + ")");
    c.value.where = s->where;
  }
}

void Reader::ReadLinear(const YAML::Node& item, const Entries& e, Constraint& c) {
  const std::string what = "a linear constraint";
  if (const YAML::Node* v = Require(e, item, "target", what, c.name, "target: B")) {
    if (auto s = Name(*v, "target", c.name, "a point or vector name")) c.target = *s;
  }
  if (const YAML::Node* v = e.Find("base")) {
    if (auto s = Name(*v, "base", c.name, "a point or vector name")) c.base = *s;
  }
  const YAML::Node* terms =
      Require(e, item, "terms", what, c.name, "terms: [[b1, u], [0.5, [P, Q]]]");
  if (terms == nullptr) return;
  const std::string hint =
      "write terms: [[COEFFICIENT, OPERAND], ...], OPERAND a vector or [FROM, TO]";
  if (!terms->IsSequence()) {
    Error(*terms, c.name, "'terms' must be a list, not " + Describe(*terms), hint);
    return;
  }
  for (const YAML::Node& t : *terms) {
    if (!t.IsSequence() || t.size() != 2) {
      Error(t, c.name, "a term must be a pair [COEFFICIENT, OPERAND], not " + Describe(t), hint);
      continue;
    }
    std::optional<Scalar> k = Number(t[0], "a term's coefficient", c.name);
    std::optional<Operand> op = ReadOperand(t[1], "a term's operand", c.name);
    if (k && op) {
      c.coefficients.push_back(*k);
      c.terms.push_back(*op);
    }
  }
}

void Reader::ReadDrivers(const YAML::Node& n) {
  const std::string example =
      "{name: d1, kind: coordinate, point: P, axis: x, law: {type: constant, value: 0}}";
  for (const YAML::Node& item : Items(n, "drivers", example)) {
    Driver d;
    d.where = Where(item);
    d.name = ElementName(item, "driver", example);
    const KindSpec<DKind>* spec = Kind(item, DriverKinds(), "driver", d.name);
    if (spec == nullptr) {
      model_.drivers.push_back(std::move(d));
      continue;
    }
    d.kind = spec->kind;
    const std::string what = std::string("a ") + spec->name + " driver";
    Entries e = Map(item, KeysOf(*spec), what, d.name);
    auto req = [&](const std::string& key, const std::string& ex) {
      return Require(e, item, key, what, d.name, ex);
    };
    auto law = [&](const std::string& key, MotionLaw& out) {
      if (const YAML::Node* v = req(key, key + ": {type: constant, value: 0}")) {
        if (auto l = Law(*v, key, d.name)) out = *l;
      }
    };
    auto operand = [&](const std::string& key, Operand& out) {
      if (const YAML::Node* v = req(key, key + ": u or " + key + ": [A, B]")) {
        if (auto op = ReadOperand(*v, key, d.name)) out = *op;
      }
    };
    switch (d.kind) {
      case DKind::kCoordinate:
        if (const YAML::Node* v = req("point", "point: P")) {
          if (auto s = Name(*v, "point", d.name, "a point or vector name")) d.point = *s;
        }
        if (const YAML::Node* v = req("axis", "axis: x")) {
          if (auto a = Axis(*v, d.name)) d.axis = *a;
        }
        law("law", d.law);
        break;
      case DKind::kDistance:
        if (const YAML::Node* v = req("points", "points: [A, B]")) {
          if (auto s = Names(*v, "points", d.name, 2, "point names")) d.points = *s;
        }
        law("law", d.law);
        break;
      case DKind::kAngle:
        operand("a", d.a);
        operand("b", d.b);
        if (const YAML::Node* v = e.Find("axis")) {
          if (auto s = Name(*v, "axis", d.name, "a fixed vector name")) d.rotation_axis = *s;
        }
        law("law", d.law);
        break;
      case DKind::kOrientation:
        if (const YAML::Node* v = req("vectors", "vectors: [u, v, w]")) {
          if (auto s = Names(*v, "vectors", d.name, 3, "vector names")) d.vectors = *s;
        }
        law("roll", d.roll);
        law("pitch", d.pitch);
        law("yaw", d.yaw);
        break;
    }
    model_.drivers.push_back(std::move(d));
  }
}

void Reader::ReadOutputs(const YAML::Node& n) {
  const std::string example = "{name: Cx, kind: coordinate, point: C, axis: x}";
  for (const YAML::Node& item : Items(n, "outputs", example)) {
    Output o;
    o.where = Where(item);
    o.name = ElementName(item, "output", example);
    const KindSpec<OKind>* spec = Kind(item, OutputKinds(), "output", o.name);
    if (spec == nullptr) {
      model_.outputs.push_back(std::move(o));
      continue;
    }
    o.kind = spec->kind;
    const std::string what = std::string("a ") + spec->name + " output";
    Entries e = Map(item, KeysOf(*spec), what, o.name);
    auto req = [&](const std::string& key, const std::string& ex) {
      return Require(e, item, key, what, o.name, ex);
    };
    switch (o.kind) {
      case OKind::kDistance:
        if (const YAML::Node* v = req("points", "points: [A, B]")) {
          if (auto s = Names(*v, "points", o.name, 2, "point names")) o.points = *s;
        }
        break;
      case OKind::kCoordinate:
        if (const YAML::Node* v = req("point", "point: P")) {
          if (auto s = Name(*v, "point", o.name, "a point or vector name")) o.point = *s;
        }
        if (const YAML::Node* v = req("axis", "axis: x")) {
          if (auto a = Axis(*v, o.name)) o.axis = *a;
        }
        break;
      case OKind::kAngle:
        for (const char* key : {"a", "b"}) {
          if (const YAML::Node* v = req(key, std::string(key) + ": u")) {
            if (auto op = ReadOperand(*v, key, o.name)) (key[0] == 'a' ? o.a : o.b) = *op;
          }
        }
        break;
    }
    model_.outputs.push_back(std::move(o));
  }
}

}  // namespace gesim::model::internal
