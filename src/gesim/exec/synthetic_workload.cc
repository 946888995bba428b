#include "gesim/exec/synthetic_workload.h"

#include <stdexcept>
#include <utility>

#include "gesim/core/error.h"
#include "gesim/linalg/backend_registry.h"

namespace gesim::exec {

std::vector<GroupNode> GroupNodes(const synthetic::SyntheticSystem& system) {
  return system.groups();  // a synthetic group is the executor's record as it is
}

SyntheticWorkload::SyntheticWorkload(synthetic::SyntheticSystem system)
    : system_(std::move(system)), groups_(GroupNodes(system_)) {}

SyntheticWorkload::~SyntheticWorkload() = default;

std::string SyntheticWorkload::name() const { return system_.name(); }

int SyntheticWorkload::step_count() const { return system_.step_count(); }

void SyntheticWorkload::Prepare(const std::vector<std::string>& backends, int implicit_threads,
                                const std::vector<int>& devices) {
  if (backends.size() != groups_.size()) {
    throw InputError("model '" + system_.name() + "': " + std::to_string(backends.size()) +
                     " backends given for " + std::to_string(groups_.size()) + " groups");
  }
  const linalg::BackendRegistry& registry = linalg::BackendRegistry::Instance();
  for (std::size_t g = 0; g < backends.size(); ++g) {
    const linalg::BackendInfo& info = registry.Get(backends[g]);  // UnknownBackendError
    const std::string why = info.WhyUnavailable();
    if (!why.empty()) {
      throw InputError("model '" + system_.name() + "', group '" + groups_[g].name + "': backend " +
                       info.name + " cannot run here: " + why);
    }
  }
  run_.reset();
  solver_names_.assign(groups_.size(), "");
  solvers_.assign(groups_.size(), nullptr);
  const auto& infos = system_.groups();
  try {
    run_ = std::make_unique<synthetic::SyntheticRun>(
        system_,
        [&](const synthetic::SyntheticGroup& group, const linalg::SparsityPattern&) {
          // Names are unique; the run may hand the factory its own copy of the group.
          std::size_t g = 0;
          while (g < infos.size() && infos[g].name != group.name) ++g;
          std::unique_ptr<linalg::LinearSolver> solver =
              registry.Create(backends.at(g), g < devices.size() ? devices[g] : -1);
          solver->SetThreads(implicit_threads);
          solver_names_.at(g) = solver->name();
          solvers_.at(g) = solver.get();
          return solver;
        },
        implicit_threads, cancel());
  } catch (const synthetic::SetupCancelled&) {
    // Execute sees the flag and ends the run as cancelled; what was generated is freed here.
    run_.reset();
  }
}

bool SyntheticWorkload::Initialise() {
  if (!run_ && cancel() != nullptr && cancel()->load()) return true;  // Execute ends the run
  if (!run_) throw std::logic_error("SyntheticWorkload: Initialise() before Prepare()");
  run_->Initialise();
  return true;
}

std::vector<std::string> SyntheticWorkload::ChosenBackends() const {
  std::vector<std::string> names;
  if (!run_) return names;
  for (const linalg::LinearSolver* s : solvers_) {
    if (s == nullptr) return {};
    names.push_back(s->name());
  }
  return names;
}

void SyntheticWorkload::BeginStep() { run_->BeginStep(); }

bool SyntheticWorkload::SolveGroup(int group, RoutineTimes* times) {
  return run_->RunGroup(group, times);
}

std::string SyntheticWorkload::FailureMessage() const {
  return run_ ? run_->FailureMessage() : std::string();
}

std::vector<double> SyntheticWorkload::State() const {
  return run_ ? run_->State() : std::vector<double>{};
}

std::span<const double> SyntheticWorkload::Solution(int group) const {
  return run_ ? run_->Solution(group) : std::span<const double>{};
}

}  // namespace gesim::exec
