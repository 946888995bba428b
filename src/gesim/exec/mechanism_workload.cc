#include "gesim/exec/mechanism_workload.h"

#include <cmath>
#include <stdexcept>

#include "gesim/core/error.h"
#include "gesim/linalg/backend_registry.h"

namespace gesim::exec {

std::vector<GroupNode> GroupNodes(const kinematics::System& system) {
  std::vector<GroupNode> nodes;
  nodes.reserve(system.groups().size());
  for (std::size_t g = 0; g < system.groups().size(); ++g) {
    const kinematics::GroupInfo& info = system.groups()[g];
    GroupNode node = info;  // the resolved record, without the compiled members
    node.size = static_cast<int>(info.unknowns.size());
    const double entries = static_cast<double>(node.size) * node.size;
    const int nonzeros = kinematics::JacobianPattern(system, static_cast<int>(g)).nonzeros();
    node.sparsity =
        entries > 0 ? static_cast<int>(std::lround(100.0 * (entries - nonzeros) / entries)) : 0;
    nodes.push_back(std::move(node));
  }
  return nodes;
}

MechanismWorkload::MechanismWorkload(const kinematics::System& system)
    : system_(system), groups_(GroupNodes(system)), status_(groups_.size()) {}

MechanismWorkload::~MechanismWorkload() = default;

std::string MechanismWorkload::name() const { return system_.name(); }

int MechanismWorkload::step_count() const {
  // As Simulation::step_count(), before any Simulation exists.
  const model::Settings& s = system_.settings();
  const double dt = s.t_incr.value;
  return dt > 0.0 ? static_cast<int>(std::lround(s.t_end.value / dt)) : 0;
}

void MechanismWorkload::Prepare(const std::vector<std::string>& backends, int implicit_threads,
                                const std::vector<int>& devices) {
  if (backends.size() != groups_.size()) {
    throw InputError("model '" + system_.name() + "': " + std::to_string(backends.size()) +
                     " backends given for " + std::to_string(groups_.size()) + " groups");
  }
  const linalg::BackendRegistry& registry = linalg::BackendRegistry::Instance();
  for (const std::string& b : backends) registry.Get(b);  // UnknownBackendError before building
  simulation_.reset();
  solver_names_.assign(groups_.size(), "");
  const auto& infos = system_.groups();
  simulation_ = std::make_unique<kinematics::Simulation>(
      system_, [&](const kinematics::GroupInfo& group, const linalg::SparsityPattern&) {
        // The factory is called once per group, in System::groups() order.
        const std::size_t g = static_cast<std::size_t>(&group - infos.data());
        std::unique_ptr<linalg::LinearSolver> solver =
            registry.Create(backends.at(g), g < devices.size() ? devices[g] : -1);
        solver->SetThreads(implicit_threads);
        solver_names_.at(g) = solver->name();
        return solver;
      });
  failed_ = false;
  failure_ = kinematics::StepStatus{};
}

const kinematics::Simulation& MechanismWorkload::simulation() const {
  if (!simulation_) throw std::logic_error("MechanismWorkload: simulation() before Prepare()");
  return *simulation_;
}

bool MechanismWorkload::Initialise() {
  if (!simulation_) throw std::logic_error("MechanismWorkload: Initialise() before Prepare()");
  for (GroupStatus& s : status_) s.status = kinematics::StepStatus{};
  failed_ = false;
  failure_ = simulation_->Initialise();
  failed_ = !failure_.ok();
  solver_names_ = ChosenBackends();  // the auto backend has chosen by now (or will next time)
  return !failed_;
}

std::vector<std::string> MechanismWorkload::ChosenBackends() const {
  std::vector<std::string> names;
  if (!simulation_) return names;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    names.push_back(simulation_->solver(static_cast<int>(g)).name());
  }
  return names;
}

void MechanismWorkload::BeginStep() { simulation_->BeginStep(); }

bool MechanismWorkload::SolveGroup(int group, RoutineTimes* times) {
  kinematics::StepStatus& status = status_[static_cast<std::size_t>(group)].status;
  status = simulation_->SolveGroup(group, times);
  return status.ok() || status.failure == kinematics::StepStatus::Failure::kBranchFlip;
}

bool MechanismWorkload::EndStep() {
  // Only a branch flip can be left in a finished step (any other failure stopped the run).
  for (const GroupStatus& s : status_) {
    if (!s.status.ok()) {
      failed_ = true;
      failure_ = s.status;
      return false;
    }
  }
  return true;
}

kinematics::StepStatus MechanismWorkload::failure() const {
  if (failed_) return failure_;
  // A failed SolveGroup: the lowest-index group that failed in the step that stopped the run
  // (concurrent failures of one level are reported in DAG order, whichever thread came first).
  for (const GroupStatus& s : status_) {
    if (!s.status.ok() && s.status.failure != kinematics::StepStatus::Failure::kBranchFlip) {
      return s.status;
    }
  }
  for (const GroupStatus& s : status_) {
    if (!s.status.ok()) return s.status;
  }
  return kinematics::StepStatus{};
}

std::string MechanismWorkload::FailureMessage() const {
  const kinematics::StepStatus status = failure();
  return status.ok() ? "" : status.Describe(system_);
}

std::vector<double> MechanismWorkload::State() const {
  const kinematics::Simulation& sim = simulation();
  std::vector<double> state;
  state.reserve(3 * sim.positions().size());
  state.insert(state.end(), sim.positions().begin(), sim.positions().end());
  state.insert(state.end(), sim.velocities().begin(), sim.velocities().end());
  state.insert(state.end(), sim.accelerations().begin(), sim.accelerations().end());
  return state;
}

}  // namespace gesim::exec
