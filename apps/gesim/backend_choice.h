// The --backend option of `gesim run` and `gesim bench model`: which linear-algebra backend
// (linalg::BackendRegistry name) solves each group. Forms of the option text:
//   NAME                              every group
//   terminal=NAME,structural=NAME     per group class (terminal: groups without predecessors;
//                                     structural: every other group)
//   GROUP=NAME                        one group by its name
// Entries combine with commas; a group takes its own entry first, then its class's, then a bare
// NAME, then dense-small. The option may be repeated (entries are then joined).
#ifndef GESIM_APPS_GESIM_BACKEND_CHOICE_H_
#define GESIM_APPS_GESIM_BACKEND_CHOICE_H_

#include <string>
#include <utility>
#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"

namespace gesim::cli {

inline constexpr const char* kDefaultBackend = "dense-small";

class BackendChoice {
 public:
  // Every group on dense-small.
  BackendChoice() = default;

  // Parses the option texts (one per --backend given; none means the default). Throws
  // UsageError (exit code 2) for bad syntax, a key given twice, or a backend that is not
  // registered (the message lists the registered backends and why a known one is absent).
  static BackendChoice Parse(const std::vector<std::string>& texts);

  // Throws UsageError when an entry names a group that `system` does not have (listing its
  // groups).
  void Validate(const kinematics::System& system) const;

  // The backend of one group.
  const std::string& BackendFor(const kinematics::GroupInfo& group) const;
  // The backend of every group, in System::groups() order.
  std::vector<std::string> Assign(const kinematics::System& system) const;

  // The factory for kinematics::Simulation: creates each group's solver from the registry.
  // Holds a copy of the choice, so it may outlive this object.
  kinematics::SolverFactory Factory() const;

  // The choice as one option text, "dense-small" for the default ("terminal=sparse-klu,leg1=...").
  std::string ToString() const;

 private:
  std::string all_ = kDefaultBackend;
  std::string terminal_, structural_;                          // "" when not given
  std::vector<std::pair<std::string, std::string>> by_group_;  // group name -> backend
};

// Parse, Validate and Factory in one call, for commands that only need the factory (e.g.
// `gesim bench model`): `texts` are the values of every --backend option.
kinematics::SolverFactory MakeSolverFactory(const std::vector<std::string>& texts,
                                            const kinematics::System& system);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_BACKEND_CHOICE_H_
