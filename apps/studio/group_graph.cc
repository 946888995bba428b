#include "group_graph.h"

#include <algorithm>
#include <exception>

#include "gesim/kinematics/decomposition.h"

namespace gesim::studio {
namespace {

int UnknownCoordinates(const model::Model& m, const std::string& name) {
  if (const auto* p = m.FindPoint(name)) return p->fixed ? 0 : static_cast<int>(p->at.size());
  if (const auto* v = m.FindVector(name)) return v->fixed ? 0 : static_cast<int>(v->at.size());
  return 0;
}

int Equations(const model::Model& m, const std::string& name) {
  if (const auto* c = m.FindConstraint(name)) return model::EquationCount(*c, m.dimension);
  if (const auto* d = m.FindDriver(name)) return model::EquationCount(*d, m.dimension);
  return 0;
}

void FillMechanismCounts(const model::Model& m, GroupNode& node) {
  for (const auto& u : node.unknowns) node.coordinates += UnknownCoordinates(m, u);
  for (const auto& e : node.equations) node.equation_count += Equations(m, e);
}

}  // namespace

int GroupGraph::Find(const std::string& name) const {
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// The groups a run would solve: the written ones, a scenario's default DAG, or a mechanism's
// automatic decomposition, drawn but not written (its groups are no elements until Decompose
// writes them). A mechanism that does not decompose yet (being built, or structurally singular,
// which the check reports) is drawn as its one global group.
model::GroupResolution ResolveDrawnGroups(const model::Model& m) {
  if (m.is_synthetic() || !m.groups.empty()) return model::ResolveGroups(m);
  try {
    const kinematics::Decomposition d = kinematics::Decompose(m);
    return model::ResolveGroupList(m, {d.groups, d.connections, /*implicit=*/true});
  } catch (const std::exception&) {
    return model::ResolveGroups(m);
  }
}

}  // namespace

GroupGraph GroupGraphOf(const model::Model& m) {
  const model::GroupResolution r = ResolveDrawnGroups(m);
  GroupGraph g;
  g.nodes.reserve(r.definitions.size());
  for (size_t i = 0; i < r.definitions.size(); ++i) {
    const model::Group& def = r.definitions[i];
    GroupNode node;
    static_cast<model::ResolvedGroup&>(node) = r.groups[r.position[i]];
    for (int& p : node.predecessors) p = r.source[p];  // resolved order -> file order
    std::sort(node.predecessors.begin(), node.predecessors.end());
    node.unknowns = def.unknowns;
    node.equations = def.equations;
    if (m.is_synthetic()) {
      node.routines = m.scenario->routines;
    } else {
      FillMechanismCounts(m, node);
    }
    g.nodes.push_back(std::move(node));
  }
  for (const model::GroupEdge& e : r.edges) g.edges.emplace_back(e.from, e.to);
  return g;
}

std::string GroupOfElement(const model::Model& m, const std::string& element) {
  if (element.empty()) return "";
  const GroupGraph g = GroupGraphOf(m);
  for (const auto& node : g.nodes) {
    if (node.name == element) return node.name;
  }
  for (const auto& node : g.nodes) {
    if (std::find(node.unknowns.begin(), node.unknowns.end(), element) != node.unknowns.end() ||
        std::find(node.equations.begin(), node.equations.end(), element) != node.equations.end()) {
      return node.name;
    }
  }
  return "";
}

}  // namespace gesim::studio
