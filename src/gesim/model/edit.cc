#include "gesim/model/edit.h"

#include <algorithm>
#include <set>
#include <utility>

#include "gesim/core/diagnostic.h"
#include "gesim/model/expression.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"

namespace gesim::model {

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

EditResult EditResult::Refused(const Model& unchanged, std::string why) {
  EditResult r;
  r.model = unchanged;
  r.error = std::move(why);
  return r;
}

EditResult EditResult::Done(Model edited, std::string summary) {
  EditResult r;
  r.model = std::move(edited);
  r.summary = std::move(summary);
  return r;
}

namespace edit {
namespace {

// Calls visit(name, want, role) for every point and vector name the element mentions, in the
// order of its keys. One walk for reading (a const element: References) and for renaming in
// place (a mutable one), so the two cannot disagree on what an element refers to.
template <typename O, typename F>
void VisitOperand(O& op, const char* role, F& visit) {
  if (op.is_vector()) {
    visit(op.vector, Want::kVector, role);
  } else {
    visit(op.from, Want::kPoint, role);
    visit(op.to, Want::kPoint, role);
  }
}

template <typename L, typename F>
void VisitNames(L& names, Want want, const char* role, F& visit) {
  for (auto& n : names) visit(n, want, role);
}

template <typename C, typename F>
void VisitConstraint(C& c, F&& visit) {
  VisitNames(c.points, Want::kPoint, "points", visit);
  VisitNames(c.vectors, Want::kVector, c.kind == Constraint::Kind::kUnit ? "vector" : "vectors",
             visit);
  VisitNames(c.normals, Want::kVector, "normals", visit);
  VisitNames(c.lock, Want::kVector, "lock", visit);
  if (c.kind == Constraint::Kind::kDot) {
    VisitOperand(c.a, "a", visit);
    VisitOperand(c.b, "b", visit);
  }
  if (c.kind == Constraint::Kind::kLinear) {
    visit(c.target, Want::kPointOrVector, "target");
    if (!c.base.empty()) visit(c.base, Want::kPointOrVector, "base");
    for (auto& t : c.terms) VisitOperand(t, "terms", visit);
  }
}

template <typename D, typename F>
void VisitDriver(D& d, F&& visit) {
  switch (d.kind) {
    case Driver::Kind::kCoordinate:
      visit(d.point, Want::kPointOrVector, "point");
      break;
    case Driver::Kind::kDistance:
      VisitNames(d.points, Want::kPoint, "points", visit);
      break;
    case Driver::Kind::kAngle:
      VisitOperand(d.a, "a", visit);
      VisitOperand(d.b, "b", visit);
      if (!d.rotation_axis.empty()) visit(d.rotation_axis, Want::kVector, "axis");
      break;
    case Driver::Kind::kOrientation:
      VisitNames(d.vectors, Want::kVector, "vectors", visit);
      break;
  }
}

template <typename O, typename F>
void VisitOutput(O& o, F&& visit) {
  switch (o.kind) {
    case Output::Kind::kDistance:
      VisitNames(o.points, Want::kPoint, "points", visit);
      break;
    case Output::Kind::kCoordinate:
      visit(o.point, Want::kPointOrVector, "point");
      break;
    case Output::Kind::kAngle:
      VisitOperand(o.a, "a", visit);
      VisitOperand(o.b, "b", visit);
      break;
  }
}

// A visitor that collects the references.
struct Collect {
  std::vector<Reference>* out;
  void operator()(const std::string& name, Want want, const char* role) const {
    out->push_back({name, want, role});
  }
};

}  // namespace

std::vector<Reference> References(const Constraint& c) {
  std::vector<Reference> refs;
  VisitConstraint(c, Collect{&refs});
  return refs;
}

std::vector<Reference> References(const Driver& d) {
  std::vector<Reference> refs;
  VisitDriver(d, Collect{&refs});
  return refs;
}

std::vector<Reference> References(const Output& o) {
  std::vector<Reference> refs;
  VisitOutput(o, Collect{&refs});
  return refs;
}

std::vector<Reference> References(const Model& m, const ElementRef& element) {
  switch (element.kind) {
    case ElementKind::kConstraint:
      if (const Constraint* c = m.FindConstraint(element.name)) return References(*c);
      break;
    case ElementKind::kDriver:
      if (const Driver* d = m.FindDriver(element.name)) return References(*d);
      break;
    case ElementKind::kOutput:
      for (const Output& o : m.outputs) {
        if (o.name == element.name) return References(o);
      }
      break;
    default:
      break;
  }
  return {};
}

namespace {

EditResult Refuse(const Model& m, std::string error) {
  return EditResult::Refused(m, std::move(error));
}

EditResult Done(Model m, std::string summary) {
  return EditResult::Done(std::move(m), std::move(summary));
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

// "" when every reference names an existing point or vector of the right sort. A missing name
// is the reader's and the checker's to report.
std::string CheckReferences(const Model& m, const std::vector<Reference>& refs,
                            const std::string& what) {
  for (const Reference& r : refs) {
    if (r.name.empty()) continue;
    if (r.want == Want::kPoint && !IsPoint(m, r.name)) {
      return what + " uses " + Quoted(r.name) + ", which is not a point of the model; add it first";
    }
    if (r.want == Want::kVector && !IsVector(m, r.name)) {
      return what + " uses " + Quoted(r.name) +
             ", which is not a vector of the model; add it first";
    }
    if (r.want == Want::kPointOrVector && !IsPointOrVector(m, r.name)) {
      return what + " uses " + Quoted(r.name) +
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

std::string CheckNewPointOrVector(const Model& m, const Point& p, const char* sort) {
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
  without.parameters.erase(std::remove_if(without.parameters.begin(), without.parameters.end(),
                                          [&](const Parameter& p) { return p.name == name; }),
                           without.parameters.end());
  const ReadResult read = ReadModelText(WriteModelText(without));
  std::vector<std::string> users;
  const std::string needle = "unknown parameter '" + name + "'";
  for (const Diagnostic& d : read.diagnostics) {
    if (d.message.find(needle) == std::string::npos) continue;
    const std::string user = d.element.empty() ? "line " + std::to_string(d.line) : d.element;
    if (!Contains(users, user)) users.push_back(user);
  }
  return users;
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

EditResult AddParameter(const Model& m, const Parameter& p) {
  if (!IsIdentifier(p.name) || IsReservedName(p.name)) {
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

EditResult AddPointOrVector(const Model& m, const Point& p, const std::string& group,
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

EditResult AddPoint(const Model& m, const Point& p, const std::string& group) {
  return AddPointOrVector(m, p, group, false);
}

EditResult AddVector(const Model& m, const Vector& v, const std::string& group) {
  return AddPointOrVector(m, v, group, true);
}

EditResult AddConstraint(const Model& m, const Constraint& c, const std::string& group) {
  if (std::string e = CheckNewEquation(m, c.name, "constraint"); !e.empty()) return Refuse(m, e);
  const std::string what = "constraint " + Quoted(c.name);
  if (std::string e = CheckReferences(m, References(c), what); !e.empty()) return Refuse(m, e);
  Model out = m;
  out.constraints.push_back(c);
  if (std::string e = JoinGroup(out, group, c.name, false, what); !e.empty()) return Refuse(m, e);
  return Done(std::move(out), "add constraint " + c.name);
}

EditResult AddDriver(const Model& m, const Driver& d, const std::string& group) {
  if (std::string e = CheckNewEquation(m, d.name, "driver"); !e.empty()) return Refuse(m, e);
  const std::string what = "driver " + Quoted(d.name);
  if (std::string e = CheckReferences(m, References(d), what); !e.empty()) return Refuse(m, e);
  Model out = m;
  out.drivers.push_back(d);
  if (std::string e = JoinGroup(out, group, d.name, false, what); !e.empty()) return Refuse(m, e);
  return Done(std::move(out), "add driver " + d.name);
}

EditResult AddGroup(const Model& m, const Group& g) {
  const std::string what = "group " + Quoted(g.name);
  if (g.name.empty()) return Refuse(m, "a group needs a name");
  if (m.FindGroup(g.name) != nullptr) return Refuse(m, what + " exists already");
  if (m.is_synthetic()) {
    if (!g.unknowns.empty() || !g.equations.empty()) {
      return Refuse(m, what +
                           ": the groups of a scenario own no elements (give size and "
                           "sparsity only)");
    }
    if (g.size < 0 || g.sparsity < -1 || g.sparsity > 99) {
      return Refuse(m, what +
                           ": size must be >= 0 (0: dimT or dimSG) and sparsity in 0..99 "
                           "(-1: the scenario's)");
    }
  } else if (g.size != 0 || g.sparsity != -1) {
    return Refuse(m, what + ": size and sparsity belong to the groups of a scenario");
  }
  for (const auto& u : g.unknowns) {
    const Point* p = m.FindPoint(u);
    if (p == nullptr) p = m.FindVector(u);
    if (p == nullptr) return Refuse(m, what + ": no point or vector " + Quoted(u));
    if (p->fixed) return Refuse(m, what + ": " + Quoted(u) + " is fixed; it belongs to no group");
  }
  for (const auto& e : g.equations) {
    if (!IsEquation(m, e)) return Refuse(m, what + ": no constraint or driver " + Quoted(e));
  }
  for (const auto* list : {&g.unknowns, &g.equations}) {
    for (const auto& name : *list) {
      if (const std::string owner = OwnerOf(m, name); !owner.empty()) {
        return Refuse(m, what + ": " + Quoted(name) + " belongs to group " + Quoted(owner) +
                             " already; remove it there first");
      }
    }
  }
  Model out = m;
  out.groups.push_back(g);
  return Done(std::move(out), "add group " + g.name);
}

EditResult AddConnection(const Model& m, const std::string& from, const std::string& to) {
  const std::string what = "connection " + ConnectionName(from, to);
  if (m.FindGroup(from) == nullptr || m.FindGroup(to) == nullptr) {
    return Refuse(m, what + ": both ends must be groups of the model (" + Quoted(from) + ", " +
                         Quoted(to) + "); add the groups first");
  }
  if (from == to) return Refuse(m, what + ": a group cannot follow itself");
  for (const auto& c : m.connections) {
    if (c.from == from && c.to == to) return Refuse(m, what + " exists already");
  }
  if (Reaches(m, to, from)) {
    return Refuse(m, what + " would close a cycle (" + Quoted(to) + " already comes before " +
                         Quoted(from) + "); the groups must form a DAG");
  }
  Model out = m;
  Connection c;
  c.from = from;
  c.to = to;
  out.connections.push_back(c);
  return Done(std::move(out), "add " + what);
}

EditResult AddOutput(const Model& m, const Output& o) {
  const std::string what = "output " + Quoted(o.name);
  if (m.is_synthetic()) return Refuse(m, "a scenario model has no outputs");
  if (o.name.empty()) return Refuse(m, "an output needs a name");
  for (const auto& q : m.outputs) {
    if (q.name == o.name) return Refuse(m, what + " exists already");
  }
  if (std::string e = CheckReferences(m, References(o), what); !e.empty()) return Refuse(m, e);
  Model out = m;
  out.outputs.push_back(o);
  return Done(std::move(out), "add output " + o.name);
}

ModelProperties PropertiesOf(const Model& m) {
  return {m.name, m.description, m.dimension, m.settings};
}

EditResult SetProperties(const Model& m, const ModelProperties& p) {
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
      auto uses = [&](const std::vector<Reference>& refs) {
        return std::any_of(refs.begin(), refs.end(),
                           [&](const Reference& r) { return r.name == element.name; });
      };
      for (const auto& c : m.constraints) {
        if (uses(References(c))) users.push_back("constraint " + c.name);
      }
      for (const auto& d : m.drivers) {
        if (uses(References(d))) users.push_back("driver " + d.name);
      }
      for (const auto& o : m.outputs) {
        if (uses(References(o))) users.push_back("output " + o.name);
      }
      break;
    }
    default:
      break;  // equations, groups, connections and outputs are used by nothing but structure
  }
  return users;
}

EditResult RemoveElement(const Model& m, const ElementRef& element) {
  const std::string what = std::string(ToString(element.kind)) + " " + Quoted(element.name);
  const std::vector<std::string> users = UsersOf(m, element);
  if (!users.empty()) {
    return Refuse(m, "cannot remove " + what + ": it is used by " + Join(users) +
                         "; remove or change those first");
  }
  Model out = m;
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
                                           [&](const Connection& c) {
                                             return c.from == element.name || c.to == element.name;
                                           }),
                            out.connections.end());
      break;
    case ElementKind::kConnection: {
      const auto it = std::find_if(
          out.connections.begin(), out.connections.end(),
          [&](const Connection& c) { return ConnectionName(c.from, c.to) == element.name; });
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

namespace {

// Replaces `from` by `to` in every name of `names`.
void Replace(std::vector<std::string>& names, const std::string& from, const std::string& to) {
  std::replace(names.begin(), names.end(), from, to);
}

template <typename T>
T* FindByName(std::vector<T>& items, const std::string& name) {
  const auto it =
      std::find_if(items.begin(), items.end(), [&](const T& x) { return x.name == name; });
  return it == items.end() ? nullptr : &*it;
}

}  // namespace

EditResult RenameElement(const Model& m, const ElementRef& element, const std::string& new_name) {
  const std::string& old_name = element.name;
  const std::string what = std::string(ToString(element.kind)) + " " + Quoted(old_name);
  if (element.kind == ElementKind::kConnection) {
    return Refuse(m, "cannot rename " + what + ": a connection is named by its groups");
  }
  if (new_name.empty()) return Refuse(m, "cannot rename " + what + ": give the new name");
  if (new_name == old_name) return Refuse(m, what + " has that name already");
  Model out = m;
  bool found = false;
  auto rename = [&](auto* item) {
    if (item != nullptr) item->name = new_name;
    found = item != nullptr;
  };
  switch (element.kind) {
    case ElementKind::kParameter: {
      if (!IsIdentifier(new_name) || IsReservedName(new_name)) {
        return Refuse(m, "parameter " + Quoted(new_name) +
                             ": a parameter name must be an identifier ([A-Za-z_][A-Za-z0-9_]*) "
                             "other than pi, deg and the function names");
      }
      if (FindByName(out.parameters, new_name) != nullptr) {
        return Refuse(m, "parameter " + Quoted(new_name) + " exists already");
      }
      if (FindByName(out.parameters, old_name) != nullptr) {
        if (const auto users = ParameterUsers(m, old_name); !users.empty()) {
          return Refuse(m, "cannot rename " + what + ": it is used by " + Join(users) +
                               " (expressions keep their text); change those first");
        }
      }
      rename(FindByName(out.parameters, old_name));
      break;
    }
    case ElementKind::kPoint:
    case ElementKind::kVector: {
      if (IsPointOrVector(m, new_name)) {
        return Refuse(m, what + ": the name " + Quoted(new_name) +
                             " is taken (points and vectors share one namespace); choose another");
      }
      rename(FindByName(element.kind == ElementKind::kPoint ? out.points : out.vectors, old_name));
      if (!found) break;
      auto replace = [&](std::string& name, Want, const char*) {
        if (name == old_name) name = new_name;
      };
      for (Constraint& c : out.constraints) VisitConstraint(c, replace);
      for (Driver& d : out.drivers) VisitDriver(d, replace);
      for (Output& o : out.outputs) VisitOutput(o, replace);
      for (Group& g : out.groups) Replace(g.unknowns, old_name, new_name);
      break;
    }
    case ElementKind::kConstraint:
    case ElementKind::kDriver:
      if (IsEquation(m, new_name)) {
        return Refuse(m, what + ": the name " + Quoted(new_name) +
                             " is taken (constraints and drivers share one namespace); choose "
                             "another");
      }
      if (element.kind == ElementKind::kConstraint) {
        rename(FindByName(out.constraints, old_name));
      } else {
        rename(FindByName(out.drivers, old_name));
      }
      if (found) {
        for (Group& g : out.groups) Replace(g.equations, old_name, new_name);
      }
      break;
    case ElementKind::kGroup:
      if (m.FindGroup(new_name) != nullptr) {
        return Refuse(m, "group " + Quoted(new_name) + " exists already");
      }
      rename(FindByName(out.groups, old_name));
      for (Connection& c : out.connections) {
        if (c.from == old_name) c.from = new_name;
        if (c.to == old_name) c.to = new_name;
      }
      break;
    case ElementKind::kOutput:
      if (FindByName(out.outputs, new_name) != nullptr) {
        return Refuse(m, "output " + Quoted(new_name) + " exists already");
      }
      rename(FindByName(out.outputs, old_name));
      break;
    case ElementKind::kConnection:
      break;
  }
  if (!found) return Refuse(m, "cannot rename " + what + ": the model has no such element");
  return Done(std::move(out),
              "rename " + std::string(ToString(element.kind)) + " " + old_name + " to " + new_name);
}

}  // namespace edit
}  // namespace gesim::model
