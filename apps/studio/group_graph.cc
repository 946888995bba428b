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

GroupGraph GroupGraphOf(const model::Model& m) {
  GroupGraph g;
  if (m.is_synthetic()) {
    const auto& s = *m.scenario;
    if (m.groups.empty()) {
      GroupNode t;
      t.name = "T";
      t.size = s.dim_t;
      t.sparsity = s.sparsity;
      t.routines = s.routines;
      t.implicit = true;
      g.nodes.push_back(t);
      for (int k = 1; k <= s.num_sg; ++k) {
        GroupNode sg = t;
        sg.name = "SG" + std::to_string(k);
        sg.size = s.dim_sg;
        g.nodes.push_back(sg);
        g.edges.emplace_back(0, k);
      }
      return g;
    }
  }
  if (m.groups.empty() && !m.is_synthetic()) {
    // What a run solves: the automatic decomposition, drawn but not written (its groups are no
    // elements until Decompose writes them). A model that does not decompose yet (being built,
    // or structurally singular, which the check reports) is drawn as one group of everything.
    try {
      const kinematics::Decomposition d = kinematics::Decompose(m);
      for (const auto& group : d.groups) {
        GroupNode node;
        node.name = group.name;
        node.unknowns = group.unknowns;
        node.equations = group.equations;
        node.implicit = true;
        FillMechanismCounts(m, node);
        g.nodes.push_back(node);
      }
      for (const auto& c : d.connections) g.edges.emplace_back(g.Find(c.from), g.Find(c.to));
      return g;
    } catch (const std::exception&) {
      g.nodes.clear();
      g.edges.clear();
    }
    GroupNode global;
    global.name = "global";
    global.implicit = true;
    for (const auto& p : m.points) {
      if (!p.fixed) global.unknowns.push_back(p.name);
    }
    for (const auto& v : m.vectors) {
      if (!v.fixed) global.unknowns.push_back(v.name);
    }
    for (const auto& c : m.constraints) global.equations.push_back(c.name);
    for (const auto& d : m.drivers) global.equations.push_back(d.name);
    FillMechanismCounts(m, global);
    g.nodes.push_back(global);
    return g;
  }
  for (const auto& group : m.groups) {
    GroupNode node;
    node.name = group.name;
    node.unknowns = group.unknowns;
    node.equations = group.equations;
    if (m.is_synthetic()) {
      node.size = group.size;
      node.sparsity = group.sparsity < 0 ? m.scenario->sparsity : group.sparsity;
      node.routines = m.scenario->routines;
    } else {
      FillMechanismCounts(m, node);
    }
    g.nodes.push_back(node);
  }
  for (const auto& c : m.connections) {
    const int from = g.Find(c.from);
    const int to = g.Find(c.to);
    if (from >= 0 && to >= 0) g.edges.emplace_back(from, to);
  }
  if (m.is_synthetic()) {
    // Size 0 means dimT for a group without predecessors and dimSG for the others.
    for (size_t i = 0; i < g.nodes.size(); ++i) {
      if (g.nodes[i].size != 0) continue;
      const bool terminal = std::none_of(g.edges.begin(), g.edges.end(), [i](const auto& e) {
        return e.second == static_cast<int>(i);
      });
      g.nodes[i].size = terminal ? m.scenario->dim_t : m.scenario->dim_sg;
    }
  }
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
