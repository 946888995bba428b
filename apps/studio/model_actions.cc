#include "model_actions.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <utility>

#include "document.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/decomposition.h"
#include "gesim/model/expression.h"
#include "gesim/model/group_resolution.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"

namespace gesim::studio {
namespace {

using model::Model;

ActionResult Refuse(const Model& m, std::string error) {
  ActionResult r;
  r.model = m;
  r.error = std::move(error);
  return r;
}

ActionResult Done(Model m, std::string summary) {
  ActionResult r;
  r.model = std::move(m);
  r.summary = std::move(summary);
  return r;
}

bool Contains(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

void Erase(std::vector<std::string>& list, const std::string& name) {
  list.erase(std::remove(list.begin(), list.end(), name), list.end());
}

std::string Quoted(const std::string& name) { return "'" + name + "'"; }

bool IsPoint(const Model& m, const std::string& n) { return m.FindPoint(n) != nullptr; }
bool IsVector(const Model& m, const std::string& n) { return m.FindVector(n) != nullptr; }
bool IsPointOrVector(const Model& m, const std::string& n) {
  return IsPoint(m, n) || IsVector(m, n);
}
bool IsEquation(const Model& m, const std::string& n) {
  return m.FindConstraint(n) != nullptr || m.FindDriver(n) != nullptr;
}

// The group that owns `name` as an unknown or an equation; "" when none.
std::string OwnerOf(const Model& m, const std::string& name) {
  for (const auto& g : m.groups) {
    if (Contains(g.unknowns, name) || Contains(g.equations, name)) return g.name;
  }
  return "";
}

// Every point or vector name an operand uses.
void OperandNames(const model::Operand& o, std::vector<std::pair<std::string, bool>>* out) {
  if (o.is_vector()) {
    out->emplace_back(o.vector, false);
  } else {
    if (!o.from.empty()) out->emplace_back(o.from, true);
    if (!o.to.empty()) out->emplace_back(o.to, true);
  }
}

// The names an element refers to, each with whether it must be a point (true), a vector
// (false); `either` lists names that may be either.
struct References {
  std::vector<std::pair<std::string, bool>> typed;
  std::vector<std::string> either;
  std::vector<std::string> All() const {
    std::vector<std::string> out = either;
    for (const auto& [n, is_point] : typed) out.push_back(n);
    return out;
  }
};

References ReferencesOf(const model::Constraint& c) {
  References r;
  for (const auto& p : c.points) r.typed.emplace_back(p, true);
  for (const auto* list : {&c.vectors, &c.normals, &c.lock}) {
    for (const auto& v : *list) r.typed.emplace_back(v, false);
  }
  if (c.kind == model::Constraint::Kind::kDot) {
    OperandNames(c.a, &r.typed);
    OperandNames(c.b, &r.typed);
  }
  if (!c.target.empty()) r.either.push_back(c.target);
  if (!c.base.empty()) r.either.push_back(c.base);
  for (const auto& t : c.terms) OperandNames(t, &r.typed);
  return r;
}

References ReferencesOf(const model::Driver& d) {
  References r;
  if (!d.point.empty()) r.either.push_back(d.point);
  for (const auto& p : d.points) r.typed.emplace_back(p, true);
  for (const auto& v : d.vectors) r.typed.emplace_back(v, false);
  if (d.kind == model::Driver::Kind::kAngle) {
    OperandNames(d.a, &r.typed);
    OperandNames(d.b, &r.typed);
  }
  if (!d.rotation_axis.empty()) r.typed.emplace_back(d.rotation_axis, false);
  return r;
}

References ReferencesOf(const model::Output& o) {
  References r;
  for (const auto& p : o.points) r.typed.emplace_back(p, true);
  if (!o.point.empty()) r.either.push_back(o.point);
  if (o.kind == model::Output::Kind::kAngle) {
    OperandNames(o.a, &r.typed);
    OperandNames(o.b, &r.typed);
  }
  return r;
}

// "" when every reference names an existing point or vector of the right sort.
std::string CheckReferences(const Model& m, const References& r, const std::string& what) {
  for (const auto& [name, is_point] : r.typed) {
    if (is_point && !IsPoint(m, name)) {
      return what + " uses " + Quoted(name) + ", which is not a point of the model; add it first";
    }
    if (!is_point && !IsVector(m, name)) {
      return what + " uses " + Quoted(name) + ", which is not a vector of the model; add it first";
    }
  }
  for (const auto& name : r.either) {
    if (!IsPointOrVector(m, name)) {
      return what + " uses " + Quoted(name) +
             ", which is neither a point nor a vector of the model; add it first";
    }
  }
  return "";
}

// Adds `name` to `group`'s member list (unknowns or equations); "" or the refusal.
std::string JoinGroup(Model& m, const std::string& group, const std::string& name, bool is_unknown,
                      const std::string& what) {
  if (group.empty()) return "";
  if (m.is_synthetic()) return what + ": the groups of a scenario own no elements";
  for (auto& g : m.groups) {
    if (g.name != group) continue;
    (is_unknown ? g.unknowns : g.equations).push_back(name);
    return "";
  }
  return what + ": there is no group " + Quoted(group) + "; add the group first";
}

std::string CheckNewPointOrVector(const Model& m, const model::Point& p, const char* sort) {
  const std::string what = std::string(sort) + " " + Quoted(p.name);
  if (m.is_synthetic()) return what + ": a scenario model has no points or vectors";
  if (p.name.empty()) return std::string("a ") + sort + " needs a name";
  if (IsPointOrVector(m, p.name)) {
    return what + ": the name is taken (points and vectors share one namespace); choose another";
  }
  if (static_cast<int>(p.at.size()) != m.dimension) {
    return what + " has " + std::to_string(p.at.size()) + " coordinates; the model is " +
           std::to_string(m.dimension) + "D: give " + std::to_string(m.dimension);
  }
  return "";
}

std::string CheckNewEquation(const Model& m, const std::string& name, const char* sort) {
  if (m.is_synthetic()) return std::string("a scenario model has no ") + sort + "s";
  if (name.empty()) return std::string("a ") + sort + " needs a name";
  if (IsEquation(m, name)) {
    return std::string(sort) + " " + Quoted(name) +
           ": the name is taken (constraints and drivers share one namespace); choose another";
  }
  return "";
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) {
    return false;
  }
  return std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
  });
}

// True when `to` can reach `from` through the connections (so from -> to closes a cycle).
bool Reaches(const Model& m, const std::string& start, const std::string& goal) {
  std::set<std::string> seen{start};
  std::vector<std::string> stack{start};
  while (!stack.empty()) {
    const std::string at = stack.back();
    stack.pop_back();
    if (at == goal) return true;
    for (const auto& c : m.connections) {
      if (c.from == at && seen.insert(c.to).second) stack.push_back(c.to);
    }
  }
  return false;
}

// The elements whose expressions name parameter `name`: the model is written without it and
// read again, and every "unknown parameter" the reader reports names one user.
std::vector<std::string> ParameterUsers(const Model& m, const std::string& name) {
  Model without = m;
  without.parameters.erase(
      std::remove_if(without.parameters.begin(), without.parameters.end(),
                     [&](const model::Parameter& p) { return p.name == name; }),
      without.parameters.end());
  const model::ReadResult read = model::ReadModelText(model::WriteModelText(without));
  std::vector<std::string> users;
  const std::string needle = "unknown parameter '" + name + "'";
  for (const Diagnostic& d : read.diagnostics) {
    if (d.message.find(needle) == std::string::npos) continue;
    const std::string user = d.element.empty() ? "line " + std::to_string(d.line) : d.element;
    if (!Contains(users, user)) users.push_back(user);
  }
  return users;
}

// A scenario without groups runs the default DAG (T, then SG1..SGn, each after T). The first
// edit of its groups writes that DAG out (sizes 0 and sparsity -1 keep dimT, dimSG and the
// scenario's sparsity), so that adding or removing one group keeps the others.
Model WithWrittenScenarioDag(const Model& m) {
  if (!m.is_synthetic() || !m.groups.empty()) return m;
  model::GroupList dag = model::EffectiveGroups(m);
  Model out = m;
  out.groups = std::move(dag.groups);
  out.connections = std::move(dag.connections);
  for (model::Group& g : out.groups) g.where = {};  // new elements: no place in the file yet
  return out;
}

template <typename T>
bool EraseByName(std::vector<T>& items, const std::string& name) {
  const auto it =
      std::find_if(items.begin(), items.end(), [&](const T& x) { return x.name == name; });
  if (it == items.end()) return false;
  items.erase(it);
  return true;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

const char* ToString(ElementKind kind) {
  switch (kind) {
    case ElementKind::kParameter:
      return "parameter";
    case ElementKind::kPoint:
      return "point";
    case ElementKind::kVector:
      return "vector";
    case ElementKind::kConstraint:
      return "constraint";
    case ElementKind::kDriver:
      return "driver";
    case ElementKind::kGroup:
      return "group";
    case ElementKind::kConnection:
      return "connection";
    case ElementKind::kOutput:
      return "output";
  }
  return "?";
}

bool ElementKindFromString(const std::string& text, ElementKind* kind) {
  for (ElementKind k : kAllElementKinds) {
    if (text == ToString(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

std::string ConnectionName(const std::string& from, const std::string& to) {
  return from + " -> " + to;
}

ActionResult AddParameter(const Model& m, const model::Parameter& p) {
  if (!IsIdentifier(p.name) || model::IsReservedName(p.name)) {
    return Refuse(m, "parameter " + Quoted(p.name) +
                         ": a parameter name must be an identifier ([A-Za-z_][A-Za-z0-9_]*) "
                         "other than pi, deg and the function names");
  }
  for (const auto& q : m.parameters) {
    if (q.name == p.name) return Refuse(m, "parameter " + Quoted(p.name) + " exists already");
  }
  Model out = m;
  out.parameters.push_back(p);
  return Done(std::move(out), "add parameter " + p.name);
}

namespace {

ActionResult AddPointOrVector(const Model& m, const model::Point& p, const std::string& group,
                              bool is_vector) {
  const char* sort = is_vector ? "vector" : "point";
  const std::string what = std::string(sort) + " " + Quoted(p.name);
  if (std::string e = CheckNewPointOrVector(m, p, sort); !e.empty()) return Refuse(m, e);
  if (p.fixed && !group.empty()) {
    return Refuse(m, what + " is fixed: a constant of the model belongs to no group");
  }
  Model out = m;
  (is_vector ? out.vectors : out.points).push_back(p);
  if (std::string e = JoinGroup(out, group, p.name, true, what); !e.empty()) return Refuse(m, e);
  return Done(std::move(out), std::string("add ") + sort + " " + p.name);
}

}  // namespace

ActionResult AddPoint(const Model& m, const model::Point& p, const std::string& group) {
  return AddPointOrVector(m, p, group, false);
}

ActionResult AddVector(const Model& m, const model::Vector& v, const std::string& group) {
  return AddPointOrVector(m, v, group, true);
}

ActionResult AddConstraint(const Model& m, const model::Constraint& c, const std::string& group) {
  if (std::string e = CheckNewEquation(m, c.name, "constraint"); !e.empty()) return Refuse(m, e);
  const std::string what = "constraint " + Quoted(c.name);
  if (std::string e = CheckReferences(m, ReferencesOf(c), what); !e.empty()) return Refuse(m, e);
  Model out = m;
  out.constraints.push_back(c);
  if (std::string e = JoinGroup(out, group, c.name, false, what); !e.empty()) return Refuse(m, e);
  return Done(std::move(out), "add constraint " + c.name);
}

ActionResult AddDriver(const Model& m, const model::Driver& d, const std::string& group) {
  if (std::string e = CheckNewEquation(m, d.name, "driver"); !e.empty()) return Refuse(m, e);
  const std::string what = "driver " + Quoted(d.name);
  if (std::string e = CheckReferences(m, ReferencesOf(d), what); !e.empty()) return Refuse(m, e);
  Model out = m;
  out.drivers.push_back(d);
  if (std::string e = JoinGroup(out, group, d.name, false, what); !e.empty()) return Refuse(m, e);
  return Done(std::move(out), "add driver " + d.name);
}

ActionResult AddGroup(const Model& original, const model::Group& g) {
  const Model m = WithWrittenScenarioDag(original);
  const std::string what = "group " + Quoted(g.name);
  if (g.name.empty()) return Refuse(original, "a group needs a name");
  if (m.FindGroup(g.name) != nullptr) return Refuse(original, what + " exists already");
  if (m.is_synthetic()) {
    if (!g.unknowns.empty() || !g.equations.empty()) {
      return Refuse(original, what +
                                  ": the groups of a scenario own no elements (give size and "
                                  "sparsity only)");
    }
    if (g.size < 0 || g.sparsity < -1 || g.sparsity > 99) {
      return Refuse(original, what +
                                  ": size must be >= 0 (0: dimT or dimSG) and sparsity in 0..99 "
                                  "(-1: the scenario's)");
    }
  } else if (g.size != 0 || g.sparsity != -1) {
    return Refuse(original, what + ": size and sparsity belong to the groups of a scenario");
  }
  for (const auto& u : g.unknowns) {
    const model::Point* p = m.FindPoint(u);
    if (p == nullptr) p = m.FindVector(u);
    if (p == nullptr) return Refuse(original, what + ": no point or vector " + Quoted(u));
    if (p->fixed)
      return Refuse(original, what + ": " + Quoted(u) + " is fixed; it belongs to no group");
  }
  for (const auto& e : g.equations) {
    if (!IsEquation(m, e)) return Refuse(original, what + ": no constraint or driver " + Quoted(e));
  }
  for (const auto* list : {&g.unknowns, &g.equations}) {
    for (const auto& name : *list) {
      if (const std::string owner = OwnerOf(m, name); !owner.empty()) {
        return Refuse(original, what + ": " + Quoted(name) + " belongs to group " + Quoted(owner) +
                                    " already; remove it there first");
      }
    }
  }
  Model out = m;
  out.groups.push_back(g);
  return Done(std::move(out), "add group " + g.name);
}

ActionResult AddConnection(const Model& original, const std::string& from, const std::string& to) {
  const Model m = WithWrittenScenarioDag(original);
  const std::string what = "connection " + ConnectionName(from, to);
  if (m.FindGroup(from) == nullptr || m.FindGroup(to) == nullptr) {
    return Refuse(original, what + ": both ends must be groups of the model (" + Quoted(from) +
                                ", " + Quoted(to) + "); add the groups first");
  }
  if (from == to) return Refuse(original, what + ": a group cannot follow itself");
  for (const auto& c : m.connections) {
    if (c.from == from && c.to == to) return Refuse(original, what + " exists already");
  }
  if (Reaches(m, to, from)) {
    return Refuse(original, what + " would close a cycle (" + Quoted(to) +
                                " already comes before " + Quoted(from) +
                                "); the groups must form a DAG");
  }
  Model out = m;
  model::Connection c;
  c.from = from;
  c.to = to;
  out.connections.push_back(c);
  return Done(std::move(out), "add " + what);
}

ActionResult AddOutput(const Model& m, const model::Output& o) {
  const std::string what = "output " + Quoted(o.name);
  if (m.is_synthetic()) return Refuse(m, "a scenario model has no outputs");
  if (o.name.empty()) return Refuse(m, "an output needs a name");
  for (const auto& q : m.outputs) {
    if (q.name == o.name) return Refuse(m, what + " exists already");
  }
  if (std::string e = CheckReferences(m, ReferencesOf(o), what); !e.empty()) return Refuse(m, e);
  Model out = m;
  out.outputs.push_back(o);
  return Done(std::move(out), "add output " + o.name);
}

ModelProperties PropertiesOf(const Model& m) {
  return {m.name, m.description, m.dimension, m.settings};
}

ActionResult SetProperties(const Model& m, const ModelProperties& p) {
  if (p.dimension != 2 && p.dimension != 3) return Refuse(m, "the dimension must be 2 or 3");
  if (p.dimension != m.dimension && (!m.points.empty() || !m.vectors.empty())) {
    return Refuse(m,
                  "the dimension cannot change while the model has points or vectors (their "
                  "coordinates follow it); remove them first");
  }
  Model out = m;
  out.name = p.name;
  out.description = p.description;
  out.dimension = p.dimension;
  out.settings = p.settings;
  return Done(std::move(out), "edit the model's properties");
}

std::vector<std::string> UsersOf(const Model& m, const ElementRef& element) {
  std::vector<std::string> users;
  switch (element.kind) {
    case ElementKind::kParameter:
      for (const std::string& u : ParameterUsers(m, element.name)) users.push_back(u);
      break;
    case ElementKind::kPoint:
    case ElementKind::kVector: {
      auto uses = [&](const References& r) { return Contains(r.All(), element.name); };
      for (const auto& c : m.constraints) {
        if (uses(ReferencesOf(c))) users.push_back("constraint " + c.name);
      }
      for (const auto& d : m.drivers) {
        if (uses(ReferencesOf(d))) users.push_back("driver " + d.name);
      }
      for (const auto& o : m.outputs) {
        if (uses(ReferencesOf(o))) users.push_back("output " + o.name);
      }
      break;
    }
    default:
      break;  // equations, groups, connections and outputs are used by nothing but structure
  }
  return users;
}

ActionResult RemoveElement(const Model& m, const ElementRef& element) {
  const std::string what = std::string(ToString(element.kind)) + " " + Quoted(element.name);
  const std::vector<std::string> users = UsersOf(m, element);
  if (!users.empty()) {
    return Refuse(m, "cannot remove " + what + ": it is used by " + Join(users) +
                         "; remove or change those first");
  }
  Model out = element.kind == ElementKind::kGroup ? WithWrittenScenarioDag(m) : m;
  bool found = false;
  switch (element.kind) {
    case ElementKind::kParameter:
      found = EraseByName(out.parameters, element.name);
      break;
    case ElementKind::kPoint:
    case ElementKind::kVector:
    case ElementKind::kConstraint:
    case ElementKind::kDriver: {
      if (element.kind == ElementKind::kPoint) found = EraseByName(out.points, element.name);
      if (element.kind == ElementKind::kVector) found = EraseByName(out.vectors, element.name);
      if (element.kind == ElementKind::kConstraint) {
        found = EraseByName(out.constraints, element.name);
      }
      if (element.kind == ElementKind::kDriver) found = EraseByName(out.drivers, element.name);
      // Its place in a group goes with it (a structural reference).
      for (auto& g : out.groups) {
        Erase(g.unknowns, element.name);
        Erase(g.equations, element.name);
      }
      break;
    }
    case ElementKind::kGroup:
      found = EraseByName(out.groups, element.name);
      out.connections.erase(std::remove_if(out.connections.begin(), out.connections.end(),
                                           [&](const model::Connection& c) {
                                             return c.from == element.name || c.to == element.name;
                                           }),
                            out.connections.end());
      break;
    case ElementKind::kConnection: {
      const auto it = std::find_if(
          out.connections.begin(), out.connections.end(),
          [&](const model::Connection& c) { return ConnectionName(c.from, c.to) == element.name; });
      found = it != out.connections.end();
      if (found) out.connections.erase(it);
      break;
    }
    case ElementKind::kOutput:
      found = EraseByName(out.outputs, element.name);
      break;
  }
  if (!found) {
    return Refuse(m, "cannot remove " + what + ": the model has no such element" +
                         (element.kind == ElementKind::kGroup
                              ? " (a group drawn but not written in the file is the default)"
                              : ""));
  }
  return Done(std::move(out), "remove " + std::string(ToString(element.kind)) + " " + element.name);
}

ActionResult Decompose(const Model& m) {
  if (m.is_synthetic()) {
    return Refuse(m,
                  "cannot decompose a synthetic scenario: its groups run generated matrices, "
                  "it has no equations");
  }
  kinematics::Decomposition d;
  try {
    d = kinematics::Decompose(m);
  } catch (const Error& e) {
    return Refuse(m, std::string("cannot decompose the model: ") + e.what());
  }
  const std::size_t groups = d.groups.size();
  return Done(kinematics::WithGroups(m, d),
              "decompose into " + std::to_string(groups) + " group" + (groups == 1 ? "" : "s"));
}

bool ApplyAction(Document* document, const ActionResult& result, QString* error) {
  if (!result.ok()) {
    if (error) *error = QString::fromStdString(result.error);
    return false;
  }
  document->Edit(result.model, QString::fromStdString(result.summary));
  return true;
}

}  // namespace gesim::studio
