#include "gesim/tuning/step_overhead.h"

#include <algorithm>
#include <memory>
#include <vector>

#include "gesim/exec/executor.h"

namespace gesim::tuning {

namespace {

// The model's workload with the groups' work left out: BeginStep/EndStep as in a run, every
// SolveGroup an immediate success.
class OverheadWorkload final : public exec::Workload {
 public:
  explicit OverheadWorkload(std::unique_ptr<exec::Workload> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  const std::vector<exec::GroupNode>& groups() const override { return inner_->groups(); }
  int step_count() const override { return inner_->step_count(); }
  void Prepare(const std::vector<std::string>& backends, int implicit_threads,
               const std::vector<int>& devices) override {
    inner_->Prepare(backends, implicit_threads, devices);
  }
  bool Initialise() override { return inner_->Initialise(); }
  void BeginStep() override { inner_->BeginStep(); }
  bool SolveGroup(int, RoutineTimes* times) override {
    // What a timed group pays for its timers: one clock pair per routine.
    if (times != nullptr) RoutineTimer timer(times, Routine::kSolve);
    return true;
  }
  bool EndStep() override {
    inner_->EndStep();  // a "failure" of unsolved groups (a branch check) is not an overhead
    return true;
  }
  std::string FailureMessage() const override { return inner_->FailureMessage(); }
  std::vector<double> State() const override { return {}; }

 private:
  std::unique_ptr<exec::Workload> inner_;
};

}  // namespace

double MeasureStepOverhead(const RunnableModel& model, const exec::Configuration& configuration,
                           int steps, int repeats) {
  std::vector<double> per_step;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    OverheadWorkload workload(model.MakeWorkload());
    exec::ExecutionOptions options;
    options.configuration = configuration;
    options.configuration.implicit_threads = 1;
    options.steps = steps;
    const exec::ExecutionResult result = exec::Execute(workload, options);
    if (result.steps > 0) per_step.push_back(result.wall_seconds / result.steps);
  }
  if (per_step.empty()) return 0.0;
  std::sort(per_step.begin(), per_step.end());
  return per_step[per_step.size() / 2];
}

}  // namespace gesim::tuning
