// Which linear-algebra backend (linalg::BackendRegistry name) solves each group of a DAG: the
// `backend` of a Configuration and the --backend option of `gesim run` and `gesim bench model`.
// Forms of the text:
//   NAME                              every group
//   terminal=NAME,structural=NAME     per group class (terminal: groups without predecessors;
//                                     structural: every other group)
//   GROUP=NAME                        one group by its name
// Entries combine with commas; a group takes its own entry first, then its class's, then a bare
// NAME, then dense-small. The option may be repeated (entries are then joined). NAME may be
// "auto" (linalg/auto_solver.h: each group's backend chosen when the run starts), which is what
// a run's configuration defaults to when neither the caller nor the model names a backend
// (run::SimpleConfiguration, `gesim bench model`); this class's own default stays dense-small.
#ifndef GESIM_EXEC_BACKEND_CHOICE_H_
#define GESIM_EXEC_BACKEND_CHOICE_H_

#include <string>
#include <utility>
#include <vector>

#include "gesim/exec/workload.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"

namespace gesim::exec {

inline constexpr const char* kDefaultBackend = "dense-small";

class BackendChoice {
 public:
  // Every group on dense-small.
  BackendChoice() = default;

  // Parses the choice texts (one per entry list; none means the default). Throws ArgumentError
  // (reason "backend-choice", backend_choice_text.h) for bad syntax, a key given twice, or an
  // unregistered backend (the message lists the registered backends and why one is absent).
  static BackendChoice Parse(const std::vector<std::string>& texts);

  // Throws ArgumentError when an entry names a group that is not in `groups` (listing them).
  void Validate(const std::vector<GroupNode>& groups) const;

  // The backend of a group, by its name and class.
  const std::string& BackendFor(const std::string& group, bool terminal) const;
  const std::string& BackendFor(const GroupNode& group) const {
    return BackendFor(group.name, group.terminal);
  }
  // The backend of every group, in the order of `groups`.
  std::vector<std::string> Assign(const std::vector<GroupNode>& groups) const;

  // The choice as one option text, "dense-small" for the default ("terminal=sparse-klu,leg1=...").
  std::string ToString() const;

  // Kinematics helpers for commands that drive a kinematics::Simulation themselves (`gesim run`
  // in simple mode, `gesim bench model`): the same as above on the system's groups.
  void Validate(const kinematics::System& system) const;
  std::vector<std::string> Assign(const kinematics::System& system) const;
  // The factory for kinematics::Simulation: creates each group's solver from the registry.
  // Holds a copy of the choice, so it may outlive this object.
  kinematics::SolverFactory Factory() const;

 private:
  std::string all_ = kDefaultBackend;
  std::string terminal_, structural_;                          // "" when not given
  std::vector<std::pair<std::string, std::string>> by_group_;  // group name -> backend
};

// What the auto backend chose, for a run's summary line: "auto: 6 dense-small, 1 sparse-klu"
// (groups per chosen backend, in order of first appearance), over the groups whose `asked`
// backend is "auto"; "" when none is.
std::string AutoChoiceText(const std::vector<std::string>& asked,
                           const std::vector<std::string>& chosen);

}  // namespace gesim::exec

#endif  // GESIM_EXEC_BACKEND_CHOICE_H_
