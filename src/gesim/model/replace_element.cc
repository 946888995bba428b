#include "gesim/model/replace_element.h"

#include <algorithm>
#include <functional>
#include <set>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"

namespace gesim::model::edit {
namespace {

template <typename T>
int IndexOf(const std::vector<T>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// Moves the last item of `items` to `index`.
template <typename T>
void MoveLastTo(std::vector<T>* items, int index) {
  if (items->empty() || index < 0 || index >= static_cast<int>(items->size())) return;
  std::rotate(items->begin() + index, items->end() - 1, items->end());
}

// The element of `list` called `name` becomes `item`, added back through `add` (the Add
// action's checks) with the group that owned it, then moved to its old places.
template <typename T>
EditResult Replace(
    const Model& m, const ElementRef& element, const T& item, std::vector<T> Model::*list,
    bool in_group, bool unknown,
    const std::function<EditResult(const Model&, const T&, const std::string&)>& add) {
  const std::string what = std::string(ToString(element.kind)) + " '" + element.name + "'";
  if (IndexOf(m.*list, element.name) < 0) {
    return EditResult::Refused(m, "cannot edit " + what + ": the model has none");
  }
  Model work = m;
  if (item.name != element.name) {
    EditResult renamed = RenameElement(m, element, item.name);
    if (!renamed.ok()) return EditResult::Refused(m, renamed.error);
    work = std::move(renamed.model);
  }
  const int index = IndexOf(work.*list, item.name);
  std::string group;
  int group_index = -1, member_index = -1;
  if (in_group) {
    for (std::size_t g = 0; g < work.groups.size() && group_index < 0; ++g) {
      std::vector<std::string>& members =
          unknown ? work.groups[g].unknowns : work.groups[g].equations;
      const auto it = std::find(members.begin(), members.end(), item.name);
      if (it != members.end()) {
        group = work.groups[g].name;
        group_index = static_cast<int>(g);
        member_index = static_cast<int>(it - members.begin());
        members.erase(it);
      }
    }
  }
  (work.*list).erase((work.*list).begin() + index);
  EditResult added = add(work, item, group);
  if (!added.ok()) return EditResult::Refused(m, added.error);
  Model out = std::move(added.model);
  MoveLastTo(&(out.*list), index);
  if (group_index >= 0) {
    Group& g = out.groups[static_cast<std::size_t>(group_index)];
    MoveLastTo(unknown ? &g.unknowns : &g.equations, member_index);
  }
  return EditResult::Done(std::move(out),
                          "edit " + std::string(ToString(element.kind)) + " " + item.name);
}

// A parameter's new value changes every expression that names it, whose numbers the reader
// computed: the edited model is written and read again so they follow (and an expression that
// no longer evaluates, or a parameter that names a later one, refuses the edit).
EditResult ReplaceParameter(const Model& m, const ElementRef& element, const Parameter& item) {
  if (IndexOf(m.parameters, element.name) < 0) {
    return EditResult::Refused(m,
                               "cannot edit parameter '" + element.name + "': the model has none");
  }
  Model work = m;
  if (item.name != element.name) {
    EditResult renamed = RenameElement(m, element, item.name);
    if (!renamed.ok()) return EditResult::Refused(m, renamed.error);
    work = std::move(renamed.model);
  }
  Parameter& p = work.parameters[static_cast<std::size_t>(IndexOf(work.parameters, item.name))];
  p.value = item.value;
  // Only errors the edit brings count: the model may carry others while it is being built.
  std::set<std::string> before;
  for (const Diagnostic& d : ReadModelText(WriteModelText(m)).diagnostics) {
    if (d.severity == Diagnostic::Severity::kError) before.insert(d.element + ": " + d.message);
  }
  const ReadResult read = ReadModelText(WriteModelText(work), "<edited model>");
  for (const Diagnostic& d : read.diagnostics) {
    if (d.severity != Diagnostic::Severity::kError) continue;
    if (before.count(d.element + ": " + d.message) != 0) continue;
    return EditResult::Refused(m, "cannot edit parameter '" + element.name + "': " +
                                      (d.element.empty() ? "" : d.element + ": ") + d.message);
  }
  return EditResult::Done(read.model, "edit parameter " + item.name);
}

// A group's name, members (or a scenario group's size and sparsity) change; its place in the
// list and its connections stay. The members follow the Add action's rules against the other
// groups.
EditResult ReplaceGroup(const Model& m, const ElementRef& element, const Group& item) {
  if (IndexOf(m.groups, element.name) < 0) {
    return EditResult::Refused(m, "cannot edit group '" + element.name + "': the model has none");
  }
  Model work = m;
  if (item.name != element.name) {
    EditResult renamed = RenameElement(m, element, item.name);
    if (!renamed.ok()) return EditResult::Refused(m, renamed.error);
    work = std::move(renamed.model);
  }
  const int index = IndexOf(work.groups, item.name);
  work.groups.erase(work.groups.begin() + index);  // not RemoveElement: connections stay
  EditResult added = AddGroup(work, item);
  if (!added.ok()) return EditResult::Refused(m, added.error);
  Model out = std::move(added.model);
  MoveLastTo(&out.groups, index);
  return EditResult::Done(std::move(out), "edit group " + item.name);
}

// A connection's ends change; its place in the list stays. The new one follows the Add
// action's rules (both ends groups, no duplicate, no cycle) against the other connections.
EditResult ReplaceConnection(const Model& m, const ElementRef& element, const Connection& item) {
  const auto it = std::find_if(m.connections.begin(), m.connections.end(), [&](const auto& c) {
    return ConnectionName(c.from, c.to) == element.name;
  });
  if (it == m.connections.end()) {
    return EditResult::Refused(m,
                               "cannot edit connection '" + element.name + "': the model has none");
  }
  const int index = static_cast<int>(it - m.connections.begin());
  Model work = m;
  work.connections.erase(work.connections.begin() + index);
  EditResult added = AddConnection(work, item.from, item.to);
  if (!added.ok()) return EditResult::Refused(m, added.error);
  Model out = std::move(added.model);
  MoveLastTo(&out.connections, index);
  return EditResult::Done(std::move(out), "edit connection " + element.name + " to " +
                                              ConnectionName(item.from, item.to));
}

// The one line `section` holds in `text` (the writer writes an item per line).
std::string ItemLine(const std::string& text, const std::string& section) {
  const std::string head = "\n" + section + ":\n  - ";
  const std::size_t at = text.find(head);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + head.size();
  const std::size_t end = text.find('\n', begin);
  return text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

}  // namespace

EditResult ReplaceElement(const Model& m, const ElementRef& element, const Model& replacement) {
  const std::string what = std::string(ToString(element.kind));
  auto one = [&](std::size_t n) { return n == 1; };
  const std::string not_one = what + ": write exactly one item to replace " + element.name;
  switch (element.kind) {
    case ElementKind::kPoint:
      if (!one(replacement.points.size())) return EditResult::Refused(m, not_one);
      return Replace<Point>(
          m, element, replacement.points[0], &Model::points, true, true,
          [](const Model& w, const Point& p, const std::string& g) { return AddPoint(w, p, g); });
    case ElementKind::kVector:
      if (!one(replacement.vectors.size())) return EditResult::Refused(m, not_one);
      return Replace<Vector>(
          m, element, replacement.vectors[0], &Model::vectors, true, true,
          [](const Model& w, const Vector& v, const std::string& g) { return AddVector(w, v, g); });
    case ElementKind::kConstraint:
      if (!one(replacement.constraints.size())) return EditResult::Refused(m, not_one);
      return Replace<Constraint>(m, element, replacement.constraints[0], &Model::constraints, true,
                                 false,
                                 [](const Model& w, const Constraint& c, const std::string& g) {
                                   return AddConstraint(w, c, g);
                                 });
    case ElementKind::kDriver:
      if (!one(replacement.drivers.size())) return EditResult::Refused(m, not_one);
      return Replace<Driver>(
          m, element, replacement.drivers[0], &Model::drivers, true, false,
          [](const Model& w, const Driver& d, const std::string& g) { return AddDriver(w, d, g); });
    case ElementKind::kOutput:
      if (!one(replacement.outputs.size())) return EditResult::Refused(m, not_one);
      return Replace<Output>(
          m, element, replacement.outputs[0], &Model::outputs, false, false,
          [](const Model& w, const Output& o, const std::string&) { return AddOutput(w, o); });
    case ElementKind::kParameter:
      if (!one(replacement.parameters.size())) return EditResult::Refused(m, not_one);
      return ReplaceParameter(m, element, replacement.parameters[0]);
    case ElementKind::kGroup:
      if (!one(replacement.groups.size())) return EditResult::Refused(m, not_one);
      return ReplaceGroup(m, element, replacement.groups[0]);
    case ElementKind::kConnection:
      if (!one(replacement.connections.size())) return EditResult::Refused(m, not_one);
      return ReplaceConnection(m, element, replacement.connections[0]);
  }
  return EditResult::Refused(m, "cannot edit a " + what + " in place");
}

std::string ElementItemText(const Model& m, const ElementRef& element) {
  // A model holding only that element, written by the model writer: its one item line.
  Model only;
  only.dimension = m.dimension;
  const char* section = nullptr;
  auto copy = [&](const auto& items, auto& into, const char* name) {
    const int i = IndexOf(items, element.name);
    if (i < 0) return;
    into.push_back(items[static_cast<std::size_t>(i)]);
    section = name;
  };
  switch (element.kind) {
    case ElementKind::kParameter:
      copy(m.parameters, only.parameters, "parameters");
      break;
    case ElementKind::kPoint:
      copy(m.points, only.points, "points");
      break;
    case ElementKind::kVector:
      copy(m.vectors, only.vectors, "vectors");
      break;
    case ElementKind::kConstraint:
      copy(m.constraints, only.constraints, "constraints");
      break;
    case ElementKind::kDriver:
      copy(m.drivers, only.drivers, "drivers");
      break;
    case ElementKind::kGroup:
      copy(m.groups, only.groups, "groups");
      break;
    case ElementKind::kOutput:
      copy(m.outputs, only.outputs, "outputs");
      break;
    case ElementKind::kConnection:
      for (const Connection& c : m.connections) {
        if (ConnectionName(c.from, c.to) == element.name) {
          only.connections.push_back(c);
          section = "connections";
          break;
        }
      }
      break;
  }
  if (section == nullptr) return "";
  return ItemLine(WriteModelText(only), section);
}

}  // namespace gesim::model::edit
