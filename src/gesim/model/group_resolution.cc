#include "gesim/model/group_resolution.h"

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <set>
#include <utility>

#include "gesim/core/error.h"
#include "gesim/model/structure_report.h"

namespace gesim::model {

namespace {

class Resolver {
 public:
  // `written`: the list is the model's own (EffectiveGroups), not one given in place of it.
  Resolver(const Model& model, GroupList list, GroupOrder order, bool written)
      : model_(model), order_(order), implicit_(list.implicit), written_(written) {
    r_.definitions = std::move(list.groups);
    r_.connections = std::move(list.connections);
  }

  GroupResolution Run() {
    if (written_ && implicit_ && !model_.connections.empty()) ConnectionsWithoutGroups();
    IndexGroups();
    Connect();
    FindCycles();
    Order();
    return std::move(r_);
  }

 private:
  GroupProblem& Problem(GroupProblem::Kind kind, Diagnostic diagnostic) {
    GroupProblem p;
    p.kind = kind;
    p.diagnostic = std::move(diagnostic);
    r_.problems.push_back(std::move(p));
    return r_.problems.back();
  }

  // Written connections next to the default DAG or the global group, which take none.
  void ConnectionsWithoutGroups() {
    Problem(GroupProblem::Kind::kConnectionsWithoutGroups,
            MakeDiagnostic(model_.connections.front().where, "",
                           "connections are given but there are no groups",
                           model_.is_synthetic()
                               ? "define the groups they connect, or remove the connections "
                                 "(without groups the scenario's DAG is T followed by SG1..SGn, "
                                 "numSG of them)"
                               : "define the groups they connect, or remove the connections"))
        .connection = 0;
  }

  // Names of the groups (the first definition of each) for the connections.
  void IndexGroups() {
    const std::vector<Group>& groups = r_.definitions;
    for (size_t gi = 0; gi < groups.size(); ++gi) {
      const Group& g = groups[gi];
      if (g.name.empty()) {
        Problem(GroupProblem::Kind::kNoName, MakeDiagnostic(g.where, "", "a group has no name",
                                                            "give it a name: {name: g1, ...}"))
            .group = static_cast<int>(gi);
      } else if (auto [it, inserted] = index_.emplace(g.name, static_cast<int>(gi)); !inserted) {
        GroupProblem& p =
            Problem(GroupProblem::Kind::kDuplicateName,
                    MakeDiagnostic(g.where, g.name,
                                   "duplicate group name (first defined at line " +
                                       std::to_string(groups[it->second].where.line) + ")",
                                   "rename one of the groups"));
        p.group = static_cast<int>(gi);
        p.first = it->second;
      }
    }
  }

  void Connect() {
    std::set<std::pair<std::string, std::string>> seen;
    out_.assign(r_.definitions.size(), {});
    for (size_t ci = 0; ci < r_.connections.size(); ++ci) {
      const Connection& c = r_.connections[ci];
      bool ok = true;
      for (const auto& [role, name] : {std::pair{"from", &c.from}, std::pair{"to", &c.to}}) {
        if (index_.count(*name) == 0) {
          GroupProblem& p = Problem(GroupProblem::Kind::kUnknownGroup,
                                    MakeDiagnostic(c.where, *name,
                                                   std::string("the connection's '") + role +
                                                       "' names an unknown group '" + *name + "'",
                                                   "name one of the groups, or fix the spelling"));
          p.connection = static_cast<int>(ci);
          p.name = *name;
          ok = false;
        }
      }
      if (!ok) continue;
      if (!seen.emplace(c.from, c.to).second) {
        Problem(GroupProblem::Kind::kRepeatedConnection,
                MakeDiagnostic(c.where, c.to,
                               "the connection from '" + c.from + "' to '" + c.to + "' is repeated",
                               "remove the repeated connection", Diagnostic::Severity::kWarning))
            .connection = static_cast<int>(ci);
        continue;
      }
      const int from = index_.at(c.from), to = index_.at(c.to);
      r_.edges.push_back({from, to, static_cast<int>(ci)});
      out_[from].push_back({to, static_cast<int>(ci)});
    }
    in_.assign(r_.definitions.size(), {});
    for (size_t u = 0; u < out_.size(); ++u) {
      for (const auto& [v, ci] : out_[u]) in_[v].push_back({static_cast<int>(u), ci});
    }
  }

  // Kahn's algorithm leaves exactly the groups on or after a cycle; walking back through
  // predecessors that are left finds each cycle once.
  void FindCycles() {
    const size_t n = r_.definitions.size();
    std::vector<int> indegree(n, 0);
    for (size_t v = 0; v < n; ++v) indegree[v] = static_cast<int>(in_[v].size());
    std::vector<int> queue;
    for (size_t u = 0; u < n; ++u) {
      if (indegree[u] == 0) queue.push_back(static_cast<int>(u));
    }
    std::vector<bool> removed(n, false);
    for (size_t i = 0; i < queue.size(); ++i) {
      removed[queue[i]] = true;
      for (const auto& [v, ci] : out_[queue[i]]) {
        if (--indegree[v] == 0) queue.push_back(v);
      }
    }
    std::vector<int> state(n, 0);  // 0 unseen, 1 on the current walk, 2 explained
    for (size_t start = 0; start < n; ++start) {
      if (removed[start] || state[start] != 0) continue;
      std::vector<int> walk;
      std::vector<int> via;  // walk[k] is reached from walk[k+1] by connection via[k]
      int u = static_cast<int>(start);
      while (state[u] == 0) {
        state[u] = 1;
        walk.push_back(u);
        for (const auto& [p, ci] : in_[u]) {
          if (!removed[p]) {
            via.push_back(ci);
            u = p;
            break;
          }
        }
      }
      if (state[u] == 1) {
        // A new cycle: the walk from u's position on, in reverse, is the forward cycle.
        const size_t k = static_cast<size_t>(std::find(walk.begin(), walk.end(), u) - walk.begin());
        std::vector<int> cycle(walk.rbegin(), walk.rend() - static_cast<long>(k));
        // Start at the group written first, so that the message does not depend on the walk.
        std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
        std::string names;
        for (int g : cycle) names += r_.definitions[g].name + " -> ";
        names += r_.definitions[cycle.front()].name;
        int closing = 0;
        for (size_t i = k; i < via.size(); ++i) closing = std::max(closing, via[i]);
        GroupProblem& p = Problem(
            GroupProblem::Kind::kCycle,
            MakeDiagnostic(r_.connections[closing].where, r_.definitions[cycle.front()].name,
                           "the connections form a cycle: " + names,
                           "the groups must form a DAG: remove one of these connections, "
                           "or merge the groups into one"));
        p.group = cycle.front();
        p.connection = closing;
        p.cycle = std::move(cycle);
      }
      for (int w : walk) state[w] = 2;
    }
  }

  // The topological order (GroupOrder), then the groups Kahn's algorithm could not order.
  std::vector<int> TopologicalOrder() const {
    const int n = static_cast<int>(r_.definitions.size());
    std::vector<std::vector<int>> succs(n);
    std::vector<int> indegree(n, 0);
    for (const GroupEdge& e : r_.edges) {
      succs[e.from].push_back(e.to);
      ++indegree[e.to];
    }
    for (auto& s : succs) std::sort(s.begin(), s.end());
    std::vector<int> order;
    order.reserve(n);
    if (order_ == GroupOrder::kLevels) {
      for (int g = 0; g < n; ++g) {
        if (indegree[g] == 0) order.push_back(g);
      }
      for (size_t head = 0; head < order.size(); ++head) {
        for (int s : succs[order[head]]) {
          if (--indegree[s] == 0) order.push_back(s);
        }
      }
    } else {
      std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
      for (int g = 0; g < n; ++g) {
        if (indegree[g] == 0) ready.push(g);
      }
      while (!ready.empty()) {
        const int g = ready.top();
        ready.pop();
        order.push_back(g);
        for (int s : succs[g]) {
          if (--indegree[s] == 0) ready.push(s);
        }
      }
    }
    std::vector<bool> placed(n, false);
    for (int g : order) placed[g] = true;
    for (int g = 0; g < n; ++g) {
      if (!placed[g]) order.push_back(g);
    }
    return order;
  }

  void Order() {
    const int n = static_cast<int>(r_.definitions.size());
    std::vector<std::vector<int>> preds(n);
    for (const GroupEdge& e : r_.edges) preds[e.to].push_back(e.from);
    std::vector<int> order = TopologicalOrder();
    // Levels along the order; a predecessor not placed yet (on a cycle) does not count.
    std::vector<int> level(n, 0), position(n, -1);
    for (int i = 0; i < n; ++i) {
      const int g = order[i];
      for (int p : preds[g]) {
        if (position[p] >= 0) level[g] = std::max(level[g], level[p] + 1);
      }
      position[g] = i;
    }
    if (order_ == GroupOrder::kLevels) {
      std::stable_sort(order.begin(), order.end(),
                       [&](int x, int y) { return level[x] < level[y]; });
      for (int i = 0; i < n; ++i) position[order[i]] = i;
    }
    r_.source = order;
    r_.position = position;
    r_.groups.reserve(n);
    for (int g : order) {
      const Group& def = r_.definitions[g];
      ResolvedGroup out;
      out.name = def.name;
      out.terminal = preds[g].empty();
      out.level = level[g];
      for (int p : preds[g]) out.predecessors.push_back(position[p]);
      std::sort(out.predecessors.begin(), out.predecessors.end());
      out.line = def.where.line;
      out.implicit = implicit_;
      if (model_.is_synthetic()) {
        const Scenario& s = *model_.scenario;
        out.size = def.size != 0 ? def.size : (out.terminal ? s.dim_t : s.dim_sg);
        out.sparsity = def.sparsity != -1 ? def.sparsity : s.sparsity;
      }
      r_.groups.push_back(std::move(out));
    }
  }

  const Model& model_;
  const GroupOrder order_;
  const bool implicit_;
  const bool written_;
  GroupResolution r_;
  std::map<std::string, int> index_;                   // name -> first definition
  std::vector<std::vector<std::pair<int, int>>> out_;  // group -> (successor, connection)
  std::vector<std::vector<std::pair<int, int>>> in_;   // group -> (predecessor, connection)
};

}  // namespace

bool GroupResolution::ok() const { return first_error() == nullptr; }

const GroupProblem* GroupResolution::first_error() const {
  for (const GroupProblem& p : problems) {
    if (p.diagnostic.severity == Diagnostic::Severity::kError) return &p;
  }
  return nullptr;
}

Diagnostics GroupResolution::diagnostics() const {
  Diagnostics out;
  out.reserve(problems.size());
  for (const GroupProblem& p : problems) out.push_back(p.diagnostic);
  return out;
}

GroupList EffectiveGroups(const Model& model) {
  GroupList list;
  if (!model.groups.empty()) {
    list.groups = model.groups;
    list.connections = model.connections;
    return list;
  }
  list.implicit = true;
  if (model.is_synthetic()) {
    // The source paper's DAG: the terminal group, then numSG structural groups after it.
    const Scenario& s = *model.scenario;
    Group t;
    t.name = "T";
    t.where = s.where;
    list.groups.reserve(static_cast<size_t>(std::max(0, s.num_sg)) + 1);
    list.groups.push_back(t);
    for (int k = 1; k <= s.num_sg; ++k) {
      Group sg = t;
      sg.name = "SG" + std::to_string(k);
      list.groups.push_back(std::move(sg));
      list.connections.push_back({"T", list.groups.back().name, {}});
    }
    return list;
  }
  // One group of the whole mechanism: what its equations form before they are decomposed.
  Group global;
  global.name = "global";
  for (const auto* points : {&model.points, &model.vectors}) {
    for (const Point& p : *points) {
      if (!p.fixed) global.unknowns.push_back(p.name);
    }
  }
  for (const Constraint& c : model.constraints) global.equations.push_back(c.name);
  for (const Driver& d : model.drivers) global.equations.push_back(d.name);
  list.groups.push_back(std::move(global));
  return list;
}

GroupResolution ResolveGroups(const Model& model, GroupOrder order) {
  return Resolver(model, EffectiveGroups(model), order, /*written=*/true).Run();
}

GroupResolution ResolveGroupList(const Model& model, const GroupList& list, GroupOrder order) {
  return Resolver(model, list, order, /*written=*/false).Run();
}

namespace {

[[noreturn]] void Refuse(const ResolvedGroup& g, const std::string& message) {
  throw ModelError("", g.line, g.name, "group '" + g.name + "': " + message);
}

}  // namespace

void CheckDag(const std::vector<ResolvedGroup>& groups) {
  const int n = static_cast<int>(groups.size());
  for (int i = 0; i < n; ++i) {
    const ResolvedGroup& g = groups[i];
    if (g.name.empty()) Refuse(g, "a group needs a name");
    for (int j = 0; j < i; ++j) {
      if (groups[j].name == g.name) Refuse(g, "the name is used by two groups");
    }
    int deepest = -1;
    for (std::size_t k = 0; k < g.predecessors.size(); ++k) {
      const int p = g.predecessors[k];
      if (p < 0 || p >= n) {
        Refuse(g, "depends on group index " + std::to_string(p) +
                      ", which does not exist (a "
                      "connection to a missing group)");
      }
      if (p >= i) {
        Refuse(g, "depends on '" + groups[p].name +
                      "', which is not solved before it (the connections form a cycle, or the "
                      "groups are not in topological order)");
      }
      for (std::size_t m = 0; m < k; ++m) {
        if (g.predecessors[m] == p) Refuse(g, "lists '" + groups[p].name + "' twice");
      }
      deepest = std::max(deepest, groups[p].level);
    }
    if (g.terminal != g.predecessors.empty()) {
      Refuse(g, g.terminal ? "is marked terminal but has predecessors"
                           : "has no predecessors but is not marked terminal");
    }
    if (g.level != deepest + 1) {
      Refuse(g, "is on level " + std::to_string(g.level) + ", but its predecessors put it on " +
                    std::to_string(deepest + 1));
    }
  }
}

}  // namespace gesim::model
