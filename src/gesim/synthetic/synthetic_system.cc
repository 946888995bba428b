// A synthetic model compiled (SyntheticSystem in synthetic_system.h): the scenario checked, the
// DAG built (the default one or the written one) and put in topological order.
#include "gesim/synthetic/synthetic_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gesim/core/error.h"
#include "gesim/model/group_resolution.h"

namespace gesim::synthetic {

namespace {

constexpr int kMaxSize = 20000;
constexpr int kMaxSparsity = 99;
constexpr int kMaxGroups = 100000;
constexpr int kMaxInternalIterations = 1000000;

class Compiler {
 public:
  Compiler(const model::Model& model, const std::string& file)
      : model_(model), scenario_(*model.scenario), file_(file) {}

  void CheckScenario() const {
    const model::Scenario& s = scenario_;
    if (s.num_sg < 0 || s.num_sg > kMaxGroups) {
      Fail(KeyLine("numSG"), "scenario",
           "numSG " + std::to_string(s.num_sg) + " is outside 0.." + std::to_string(kMaxGroups),
           "give the number of structural groups");
    }
    CheckSize(KeyLine("dimT"), "scenario", "dimT", s.dim_t, "");
    CheckSize(KeyLine("dimSG"), "scenario", "dimSG", s.dim_sg, "");
    CheckSparsity(KeyLine("sparsity"), "scenario", s.sparsity);
    if (s.n_int_iter < 1 || s.n_int_iter > kMaxInternalIterations) {
      Fail(KeyLine("nIntIter"), "scenario",
           "nIntIter " + std::to_string(s.n_int_iter) + " is outside 1.." +
               std::to_string(kMaxInternalIterations),
           "give the internal iterations per group and time step (1 as the paper's default)");
    }
    if (s.routines.empty()) {
      Fail(KeyLine("routines"), "scenario", "the routine list is empty",
           "list at least one of solve, multiply, add");
    }
    for (size_t i = 0; i < s.routines.size(); ++i) {
      const std::string& r = s.routines[i];
      if (r != "solve" && r != "multiply" && r != "add") {
        const std::string key = "routines[" + std::to_string(i) + "]";
        Fail(KeyLine(key, KeyLine("routines")), "scenario", "unknown routine '" + r + "'",
             "the routines are solve (factorise + solve), multiply (C = A B) and add "
             "(C = C + A + B)");
      }
    }
    const model::Settings& t = model_.settings;
    const int line = t.where.line;
    if (!std::isfinite(t.t_end.value) || t.t_end.value <= 0.0) {
      Fail(t.t_end.where.line ? t.t_end.where.line : line, "settings",
           "tEnd must be a positive number", "give the simulated time, e.g. tEnd: 0.1");
    }
    if (!std::isfinite(t.t_incr.value) || t.t_incr.value <= 0.0 || t.t_incr.value > t.t_end.value) {
      Fail(t.t_incr.where.line ? t.t_incr.where.line : line, "settings",
           "tIncr must be positive and at most tEnd", "give the time step, e.g. tIncr: 0.001");
    }
    const double steps = std::round(t.t_end.value / t.t_incr.value);
    if (steps > std::numeric_limits<int>::max()) {
      Fail(t.t_incr.where.line ? t.t_incr.where.line : line, "settings",
           "tEnd / tIncr is above 2^31 time steps", "give a larger tIncr or a shorter tEnd");
    }
  }

  // The DAG from the one resolution (the default one, or the written one in the file's order
  // wherever it allows), with this module's messages for what is wrong with it.
  std::vector<SyntheticGroup> Groups() const {
    const model::GroupResolution r = model::ResolveGroups(model_, model::GroupOrder::kWritten);
    if (model_.groups.empty()) {
      if (!model_.connections.empty()) {
        Fail(model_.connections.front().where.line, "connections",
             "connections are given but there are no groups",
             "write the groups they connect, or remove the connections for the default DAG "
             "(T, then SG1..SGn after it)");
      }
      return r.groups;
    }
    CheckWrittenGroups(r);
    CheckConnections(r);
    for (const model::GroupProblem& p : r.problems) {
      if (p.kind == model::GroupProblem::Kind::kCycle) ReportCycle(p.cycle);
    }
    return r.groups;
  }

 private:
  int KeyLine(const std::string& key, int fallback = -1) const {
    const auto it = scenario_.key_where.find(key);
    if (it != scenario_.key_where.end() && it->second.line > 0) return it->second.line;
    return fallback >= 0 ? fallback : scenario_.where.line;
  }

  // A ModelError whose element is `element` (a group's name, or "scenario", "settings",
  // "connections"), its message "model 'M': group 'SG3': WHAT; TODO".
  [[noreturn]] void Fail(int line, const std::string& element, const std::string& what,
                         const std::string& todo) const {
    const bool section = element == "scenario" || element == "settings" || element == "connections";
    const std::string label = element.empty() ? "group"
                              : section       ? element
                                              : "group '" + element + "'";
    throw ModelError(file_, line, element,
                     "model '" + model_.name + "': " + label + ": " + what + "; " + todo);
  }

  void CheckSize(int line, const std::string& element, const std::string& key, int size,
                 const std::string& zero) const {
    const int low = zero.empty() ? 1 : 0;
    if (size < low || size > kMaxSize) {
      Fail(line, element,
           key + " " + std::to_string(size) + " is outside " + std::to_string(low) + ".." +
               std::to_string(kMaxSize),
           "give the matrix dimension" + (zero.empty() ? std::string() : " (0: " + zero + ")"));
    }
  }

  void CheckSparsity(int line, const std::string& element, int sparsity) const {
    if (sparsity < 0 || sparsity > kMaxSparsity) {
      Fail(
          line, element,
          "sparsity " + std::to_string(sparsity) + " is outside 0.." + std::to_string(kMaxSparsity),
          "give the percentage of zeros of the matrix (0: dense)");
    }
  }

  // Names, members, sizes and sparsities, group by group in file order.
  void CheckWrittenGroups(const model::GroupResolution& r) const {
    const std::vector<model::Group>& written = model_.groups;
    if (written.size() > static_cast<size_t>(kMaxGroups)) {
      Fail(written[kMaxGroups].where.line, written[kMaxGroups].name,
           "more than " + std::to_string(kMaxGroups) + " groups", "merge groups");
    }
    std::vector<const model::GroupProblem*> name_problem(written.size(), nullptr);
    for (const model::GroupProblem& p : r.problems) {
      if (p.kind == model::GroupProblem::Kind::kNoName ||
          p.kind == model::GroupProblem::Kind::kDuplicateName) {
        name_problem[p.group] = &p;
      }
    }
    for (size_t g = 0; g < written.size(); ++g) {
      const model::Group& group = written[g];
      const int line = group.where.line;
      if (const model::GroupProblem* p = name_problem[g]) {
        if (p->kind == model::GroupProblem::Kind::kNoName) {
          Fail(line, "", "a group has no name", "give it a name");
        }
        Fail(line, group.name, p->diagnostic.message, p->diagnostic.hint);
      }
      const std::string& element = group.name;
      if (!group.unknowns.empty() || !group.equations.empty()) {
        Fail(line, element, "a group of a synthetic model owns no unknowns or equations",
             "remove them, or remove the scenario to make it a mechanism model");
      }
      CheckSize(line, element, "size", group.size, "dimT for a terminal group, else dimSG");
      if (group.sparsity != -1) CheckSparsity(line, element, group.sparsity);
    }
  }

  // The first connection that names no group or connects a group to itself.
  void CheckConnections(const model::GroupResolution& r) const {
    const model::GroupProblem* unknown = nullptr;
    for (const model::GroupProblem& p : r.problems) {
      if (p.kind == model::GroupProblem::Kind::kUnknownGroup) {
        unknown = &p;
        break;
      }
    }
    const model::GroupEdge* loop = nullptr;
    for (const model::GroupEdge& e : r.edges) {
      if (e.from == e.to) {
        loop = &e;
        break;
      }
    }
    if (unknown != nullptr && (loop == nullptr || unknown->connection < loop->connection)) {
      const model::Connection& c = model_.connections[unknown->connection];
      std::string names;
      for (const model::Group& g : model_.groups) names += (names.empty() ? "" : ", ") + g.name;
      Fail(c.where.line, unknown->name == c.from ? c.to : c.from,
           "the connection " + c.from + " -> " + c.to + " names '" + unknown->name +
               "', which is not a group of the model",
           "name one of the groups (" + names + "), or fix the spelling");
    }
    if (loop != nullptr) {
      const model::Connection& c = model_.connections[loop->connection];
      Fail(c.where.line, c.from, "a connection from the group to itself is a cycle",
           "remove the connection " + c.from + " -> " + c.to);
    }
  }

  // `cycle`: file indices along the connections, from the group written first.
  [[noreturn]] void ReportCycle(const std::vector<int>& cycle) const {
    std::string path;
    for (int c : cycle) path += model_.groups[c].name + " -> ";
    path += model_.groups[cycle.front()].name;
    const model::Group& at = model_.groups[cycle.front()];
    Fail(at.where.line, at.name, "the groups form a cycle " + path,
         "the groups must form a DAG: remove one of these connections");
  }

  const model::Model& model_;
  const model::Scenario& scenario_;
  const std::string& file_;
};

}  // namespace

SyntheticSystem SyntheticSystem::Compile(const model::Model& model, const std::string& file) {
  if (!model.scenario) {
    throw ModelError(file, 0, model.name,
                     "model '" + model.name +
                         "' has no scenario section: it is a mechanism model, not a synthetic "
                         "workload; add a scenario (see docs/synthetic.md)");
  }
  Compiler compiler(model, file);
  compiler.CheckScenario();
  SyntheticSystem system;
  system.name_ = model.name;
  system.scenario_ = *model.scenario;
  system.settings_ = model.settings;
  system.groups_ = compiler.Groups();
  return system;
}

const std::string& SyntheticSystem::name() const { return name_; }
const model::Scenario& SyntheticSystem::scenario() const { return scenario_; }
const model::Settings& SyntheticSystem::settings() const { return settings_; }
const std::vector<SyntheticGroup>& SyntheticSystem::groups() const { return groups_; }

std::vector<Routine> SyntheticSystem::routines() const {
  std::vector<Routine> out;
  for (const std::string& r : scenario_.routines) {
    if (r == "solve") {
      out.push_back(Routine::kFactorisation);
      out.push_back(Routine::kSolve);
    } else if (r == "multiply") {
      out.push_back(Routine::kMultiply);
    } else if (r == "add") {
      out.push_back(Routine::kAdd);
    }
  }
  return out;
}

int SyntheticSystem::step_count() const {
  return static_cast<int>(std::lround(settings_.t_end.value / settings_.t_incr.value));
}

}  // namespace gesim::synthetic
