// The structural check of a mechanism's groups: each unknown and equation in exactly one group,
// no group with fewer equations than unknown coordinates (nor the model, without groups), and
// every equation reading only unknowns of its group or of the groups solved before it.
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gesim/core/text.h"
#include "gesim/model/edit.h"
#include "gesim/model/group_resolution.h"
#include "gesim/model/model_check_internal.h"

namespace gesim::model::internal {

using edit::References;

namespace {

// "1 equation", "2 equations"; `plural` for irregular nouns.
std::string Count(int n, const std::string& noun, const std::string& plural = "") {
  return std::to_string(n) + " " + (n == 1 ? noun : plural.empty() ? noun + "s" : plural);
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

}  // namespace

int Checker::UnknownCount() const {
  int n = 0;
  for (const auto* list : {&m_.points, &m_.vectors}) {
    for (const Point& p : *list) n += p.fixed ? 0 : 1;
  }
  return n;
}

void Checker::CheckGlobal() {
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

void Checker::NotSquare(const Location& where, const std::string& element,
                        const std::string& subject, const Census& c, bool list) {
  const int equations = c.equations();
  const std::string coordinates = Count(c.coordinates, "unknown coordinate") + " (" +
                                  Count(c.unknowns, "unknown") + " x " +
                                  std::to_string(m_.dimension) + ")";
  const std::string breakdown = list
                                    ? " (" + Join(c.counts) + ")"
                                    : " (" + Count(c.constraint_equations, "constraint equation") +
                                          ", " + Count(c.driver_equations, "driver equation") + ")";
  Add(where, element,
      subject + ": " + coordinates + " but " + Count(equations, "equation") + breakdown,
      "add " + Count(c.coordinates - equations, "driver or constraint equation") +
          (list ? ", or move unknowns to another group" : ", or fix more points"));
}

void Checker::ReportDagProblems() {
  const GroupResolution r = ResolveGroups(m_);
  for (const GroupProblem& p : r.problems) Add(p.diagnostic);
  edges_ = r.edges;
}

void Checker::CheckGroups() {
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

bool Checker::IsAncestor(size_t a, size_t g) {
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
void Checker::CheckUses(const E& eq, const char* what) {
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

void Checker::CheckAncestors() {
  for (const Constraint& c : m_.constraints) CheckUses(c, "constraint");
  for (const Driver& d : m_.drivers) CheckUses(d, "driver");
}

}  // namespace gesim::model::internal
