// The mechanism workload as the simple mode (simple_run.h) drives it: exec::MechanismWorkload with
// the model's onFailure policy and the hooks the outputs need. With onFailure stop a failed
// group stops the run (as the executor does); with continue every failure is kept for the
// step's status and the run goes on from the last iterate. `after_initialise` runs once the
// assembly at t = 0 is done (the trajectory's first row); step_status() is the status of the
// step just finished (the first failed group of it, in DAG order), for the statistics.
#ifndef GESIM_RUN_RECORDED_MECHANISM_H_
#define GESIM_RUN_RECORDED_MECHANISM_H_

#include <functional>
#include <string>
#include <vector>

#include "gesim/exec/mechanism_workload.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"

namespace gesim::run {

class RecordedMechanism final : public exec::Workload {
 public:
  RecordedMechanism(const kinematics::System& system, bool stop_on_failure);

  std::string name() const override { return inner_.name(); }
  const std::vector<exec::GroupNode>& groups() const override { return inner_.groups(); }
  int step_count() const override { return inner_.step_count(); }
  void Prepare(const std::vector<std::string>& backends, int implicit_threads,
               const std::vector<int>& devices) override {
    inner_.Prepare(backends, implicit_threads, devices);
  }
  bool Initialise() override;
  void BeginStep() override { inner_.BeginStep(); }
  bool SolveGroup(int group, RoutineTimes* times) override;
  bool EndStep() override;
  int routine_sample_interval() const override { return inner_.routine_sample_interval(); }
  std::string FailureMessage() const override;
  std::vector<double> State() const override { return inner_.State(); }
  std::vector<std::string> ChosenBackends() const override { return inner_.ChosenBackends(); }

  // Called after a successful or failed assembly at t = 0 (the status says which).
  std::function<void(const kinematics::StepStatus&)> after_initialise;

  const kinematics::Simulation& simulation() const { return inner_.simulation(); }
  const std::vector<std::string>& solver_names() const { return inner_.solver_names(); }
  // The last finished step's status (ok, or the failure that was continued past).
  const kinematics::StepStatus& step_status() const { return step_status_; }
  // The failure that stopped the run (ok when none did).
  kinematics::StepStatus stop_status() const;

 private:
  exec::MechanismWorkload inner_;
  bool stop_;
  kinematics::StepStatus step_status_;
  kinematics::StepStatus stopped_;
};

}  // namespace gesim::run

#endif  // GESIM_RUN_RECORDED_MECHANISM_H_
