// The groups of a model as the studio shows them (work area and graph view): one node per
// group with what it owns, and the connections between them. It also covers the models whose
// file writes no groups: a mechanism without groups is its automatic decomposition (one global
// group while it does not decompose), and a scenario without groups is the paper's default DAG
// (T, then SG1..SGn, each after T).
#ifndef GESIM_APPS_STUDIO_GROUP_GRAPH_H_
#define GESIM_APPS_STUDIO_GROUP_GRAPH_H_

#include <string>
#include <utility>
#include <vector>

#include "gesim/model/group_resolution.h"
#include "gesim/model/model.h"

namespace gesim::studio {

// A drawn group: the resolved record (model::ResolveGroups; its `predecessors` index nodes here,
// as edges do) and what the work area shows of it.
struct GroupNode : model::ResolvedGroup {
  std::vector<std::string> unknowns;   // mechanism: points and vectors it owns
  std::vector<std::string> equations;  // mechanism: constraints and drivers it owns
  int coordinates = 0;                 // mechanism: scalar unknowns (dimension per point/vector)
  int equation_count = 0;              // mechanism: scalar equations
  std::vector<std::string> routines;   // scenario: the basic routines it runs
};

struct GroupGraph {
  std::vector<GroupNode> nodes;             // in file order (size and sparsity resolved)
  std::vector<std::pair<int, int>> edges;   // indices into nodes, each pair once; connections
                                            // naming no group are left out
  int Find(const std::string& name) const;  // -1 when absent
};

GroupGraph GroupGraphOf(const model::Model& model);

// The group a diagnostic's element belongs to: the element itself when it is a group, the group
// owning it when it is a point, vector, constraint or driver; "" otherwise.
std::string GroupOfElement(const model::Model& model, const std::string& element);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_GROUP_GRAPH_H_
