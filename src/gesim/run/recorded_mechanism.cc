#include "gesim/run/recorded_mechanism.h"

namespace gesim::run {

RecordedMechanism::RecordedMechanism(const kinematics::System& system, bool stop_on_failure)
    : inner_(system), stop_(stop_on_failure) {}

bool RecordedMechanism::Initialise() {
  const bool ok = inner_.Initialise();
  step_status_ = inner_.failure();
  if (!ok) stopped_ = step_status_;
  if (after_initialise) after_initialise(step_status_);
  // A failed assembly stops the run only under onFailure: stop; else the steps start from the
  // last iterate, as Simulation's callers may.
  return ok || !stop_;
}

bool RecordedMechanism::SolveGroup(int group, RoutineTimes* times) {
  const bool ok = inner_.SolveGroup(group, times);
  return ok || !stop_;
}

bool RecordedMechanism::EndStep() {
  // inner_.EndStep() is not called: it would latch the first branch flip for good, and
  // failure() then would not describe later steps. failure() reads this step's group statuses.
  step_status_ = inner_.failure();
  if (!step_status_.ok() && stop_) {
    stopped_ = step_status_;
    return false;
  }
  return true;
}

kinematics::StepStatus RecordedMechanism::stop_status() const {
  if (!stopped_.ok()) return stopped_;
  // A group failure stops the step before EndStep: it is in the inner workload.
  return inner_.failure();
}

std::string RecordedMechanism::FailureMessage() const { return inner_.FailureMessage(); }

}  // namespace gesim::run
