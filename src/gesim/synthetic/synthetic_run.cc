// A run of a synthetic system (SyntheticRun in synthetic_system.h).
#include <atomic>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "gesim/synthetic/counter_hash.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::synthetic {

namespace {

// Whether a routine list needs the n x n buffers of multiply and add.
bool NeedsDense(const std::vector<Routine>& routines) {
  for (Routine r : routines) {
    if (r == Routine::kMultiply || r == Routine::kAdd) return true;
  }
  return false;
}

// A failure of one group; each group writes only its own (RunGroup runs concurrently).
struct Failure {
  long step = -1;  // -1: none
  std::string message;
};

}  // namespace

struct SyntheticRun::Impl {
  std::vector<SyntheticGroup> groups;
  std::vector<Routine> routines;
  std::vector<GroupKernel> kernels;
  std::vector<Failure> failures;
  int internal_iterations = 1;
  double t_incr = 0.0;
  long step = 0;
  const std::atomic<bool>* cancel = nullptr;
};

SyntheticRun::SyntheticRun(const SyntheticSystem& system, const SolverFactory& solvers,
                           int implicit_threads, const std::atomic<bool>* cancel)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.cancel = cancel;
  r.groups = system.groups();
  r.routines = system.routines();
  r.internal_iterations = system.scenario().n_int_iter;
  r.t_incr = system.settings().t_incr.value;
  const bool dense = NeedsDense(r.routines);
  const Pattern pattern = system.scenario().pattern;
  r.kernels.reserve(r.groups.size());
  for (size_t g = 0; g < r.groups.size(); ++g) {
    const SyntheticGroup& group = r.groups[g];
    // The group's seed: its index in topological order under the scenario's seed.
    const uint64_t seed = Mix(system.scenario().seed, g);
    ThrowIfCancelled(cancel);
    linalg::SparsityPattern p = MakePattern(group.size, group.sparsity, pattern, seed, cancel);
    r.kernels.emplace_back(group.size, group.sparsity, pattern, seed, solvers(group, p),
                           implicit_threads, dense, cancel);
  }
  r.failures.resize(r.groups.size());
}

SyntheticRun::~SyntheticRun() = default;

void SyntheticRun::Initialise() {
  Impl& r = *impl_;
  r.step = 0;
  // One untimed pass of every group's routines: the first call of a library routine pays for
  // its buffers and tables (BLIS's packing memory, a first full factorisation) once, before
  // the loop, not inside the first timed step. A failure here shows again, reported, in step 1.
  for (GroupKernel& k : r.kernels) {
    // A warm-up pass of a large group takes long (an LU of n = 20000): stop between groups.
    if (r.cancel != nullptr && r.cancel->load(std::memory_order_relaxed)) break;
    try {
      k.Assemble(0);
      k.RunRoutines(r.routines, nullptr);
    } catch (const std::exception&) {
    }
    k.Reset();
  }
  for (Failure& f : r.failures) f = Failure{};
}

void SyntheticRun::BeginStep() { ++impl_->step; }

bool SyntheticRun::RunGroup(int group, RoutineTimes* times) {
  Impl& r = *impl_;
  GroupKernel& kernel = r.kernels[static_cast<size_t>(group)];
  const long first = r.step * r.internal_iterations;
  try {
    for (int it = 0; it < r.internal_iterations; ++it) {
      {
        RoutineTimer timer(times, Routine::kAssembly);
        kernel.Assemble(first + it);
      }
      kernel.RunRoutines(r.routines, times);
    }
  } catch (const std::exception& e) {
    Failure& f = r.failures[static_cast<size_t>(group)];
    char when[64];
    std::snprintf(when, sizeof when, "%.6g", static_cast<double>(r.step) * r.t_incr);
    f.step = r.step;
    f.message = "group '" + r.groups[static_cast<size_t>(group)].name + "' at t = " + when +
                " (step " + std::to_string(r.step) + "): " + e.what();
    return false;
  }
  return true;
}

std::string SyntheticRun::FailureMessage() const {
  const Failure* first = nullptr;
  for (const Failure& f : impl_->failures) {
    if (f.step >= 0 && (first == nullptr || f.step < first->step)) first = &f;
  }
  return first ? first->message : std::string();
}

int SyntheticRun::step() const { return static_cast<int>(impl_->step); }

std::vector<double> SyntheticRun::State() const {
  std::vector<double> state;
  state.reserve(impl_->kernels.size());
  for (const GroupKernel& k : impl_->kernels) state.push_back(k.Checksum());
  return state;
}

std::span<const double> SyntheticRun::Solution(int group) const {
  return impl_->kernels.at(static_cast<size_t>(group)).solution();
}

}  // namespace gesim::synthetic
