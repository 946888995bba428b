#include "gesim/exec/executor.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/devices.h"
#include "gesim/exec/schedule.h"
#include "gesim/linalg/auto_solver.h"
#include "gesim/linalg/backend_registry.h"

namespace gesim::exec {

namespace {

// Wider than a cache line and its adjacent-line prefetch: what one thread writes during the
// step loop never shares a line with what another writes.
constexpr std::size_t kLine = 128;

// One group's timings, written only by the thread that solves the group.
struct alignas(kLine) GroupSlot {
  RoutineTimes times;  // of the timed solves only
  double wall = 0.0;   // of the timed solves only
  long solves = 0;     // SolveGroup calls (counted while routines are timed)
  long timed = 0;      // of them timed
};

// One explicit thread's own results.
struct alignas(kLine) ThreadSlot {
  std::exception_ptr error;  // an exception a SolveGroup threw (the run then stops)
  int nested = 1;            // threads a nested region of I threads got on this thread
};

bool RunsOnGpu(const linalg::BackendInfo& info) {
  return std::find(info.devices.begin(), info.devices.end(), "gpu") != info.devices.end();
}

// Restores the calling thread's max-active-levels when the run ends, thrown or not.
class NestedLevels {
 public:
  explicit NestedLevels(int levels) : saved_(omp_get_max_active_levels()) {
    if (saved_ < levels) omp_set_max_active_levels(levels);
  }
  ~NestedLevels() { omp_set_max_active_levels(saved_); }
  NestedLevels(const NestedLevels&) = delete;
  NestedLevels& operator=(const NestedLevels&) = delete;

 private:
  int saved_;
};

// Hands the run's cancel flag to the workload, and takes it back when the run ends.
class CancelScope {
 public:
  CancelScope(Workload& workload, const std::atomic<bool>* cancel) : workload_(workload) {
    workload_.set_cancel(cancel);
  }
  ~CancelScope() { workload_.set_cancel(nullptr); }
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

 private:
  Workload& workload_;
};

// The backend of every group after the GPU interface is applied, which groups run on a GPU, and
// whether any library call takes implicit threads.
struct GroupBackends {
  std::vector<std::string> names;
  std::vector<bool> on_gpu;
  bool thread_control = false;
};

// Resolves the configuration's backend text for `groups`; throws ArgumentError for a GPU backend
// under gpus = 0 or a backend that cannot run on this machine.
GroupBackends ResolveBackends(const std::vector<GroupNode>& groups, const Configuration& config) {
  const BackendChoice choice = BackendChoice::Parse({config.backend});
  choice.Validate(groups);
  GroupBackends out;
  out.names = choice.Assign(groups);
  out.on_gpu.assign(groups.size(), false);
  const linalg::BackendRegistry& registry = linalg::BackendRegistry::Instance();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::string& backend = out.names[g];
    // The host-solve interface of a GPU backend is its "-host" twin (gpu-dense-host).
    if (config.gpus > 0 && config.gpu_interface == GpuInterface::kHostSolve &&
        RunsOnGpu(registry.Get(backend)) && registry.Find(backend + "-host") != nullptr) {
      backend += "-host";
    }
    const linalg::BackendInfo& info = registry.Get(backend);
    out.on_gpu[g] = RunsOnGpu(info);
    out.thread_control = out.thread_control || info.thread_control;
    if (out.on_gpu[g] && config.gpus == 0) {
      throw ArgumentError("configuration '" + config.Key() + "': group '" + groups[g].name +
                          "' uses " + info.name +
                          ", which runs on a GPU; set gpus >= 1 or give the group a CPU backend");
    }
    if (const std::string why = info.WhyUnavailable(); !why.empty()) {
      throw ArgumentError("configuration '" + config.Key() + "': group '" + groups[g].name +
                          "': " + info.name + " cannot run here: " + why);
    }
  }
  return out;
}

// Prepares and initialises the workload, polling the cancel flag between the stages (a large
// scenario's matrices take minutes to generate). False when the run ends here: cancelled, or
// Initialise failed (then `result` says so); `result.initialise_seconds` is set.
bool SetUp(Workload& workload, const ExecutionOptions& options, const GroupBackends& backends,
           const Schedule& schedule, ExecutionResult& result) {
  const auto cancelled_now = [&] { return options.cancel != nullptr && options.cancel->load(); };
  if (cancelled_now()) {
    result.cancelled = true;
    return false;
  }
  workload.Prepare(backends.names, options.configuration.implicit_threads, schedule.devices());
  if (cancelled_now()) {
    result.cancelled = true;
    return false;
  }
  const SteadyClock::time_point init_start = SteadyClock::now();
  const bool initialised = workload.Initialise();
  result.initialise_seconds = SecondsSince(init_start);
  if (cancelled_now()) {
    result.cancelled = true;
    return false;
  }
  if (!initialised) {
    result.ok = false;
    result.failure = workload.FailureMessage();
    return false;
  }
  return true;
}

// What the step loop leaves: everything it wrote exists before it starts (nothing allocates
// inside it).
struct LoopState {
  LoopState(std::size_t groups, int explicit_threads)
      : group_slots(groups), thread_slots(static_cast<std::size_t>(explicit_threads)) {}
  std::vector<GroupSlot> group_slots;
  std::vector<ThreadSlot> thread_slots;
  int team_size = 1;
  bool failed = false, cancelled = false;
  int completed = 0;
  std::exception_ptr master_error;
  SteadyClock::time_point loop_start, loop_end;
};

// The time-step loop: one OpenMP team of E threads for the whole run; per step the master's
// BeginStep, the DAG level by level (a barrier after each), then the master's EndStep, progress
// and cancel check.
void RunSteps(Workload& workload, const ExecutionOptions& options, const Schedule& schedule,
              bool thread_control, int steps, int sample_interval, LoopState& state) {
  const int explicit_threads = options.configuration.explicit_threads;
  const int implicit_threads = options.configuration.implicit_threads;
  const int levels = schedule.levels();
  const bool timed = options.time_routines;
  // Level of the failure that stops the run (INT_MAX: none). Written by the threads of one level
  // only, read by all after that level's barrier.
  std::atomic<int> failed_level{INT_MAX};
  int stop = 0;  // written by the master between barriers

  // Nested parallelism: the library calls inside the team open their own regions.
  const NestedLevels nested(2);
#pragma omp parallel num_threads(explicit_threads)
  {
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    ThreadSlot& mine = state.thread_slots[static_cast<std::size_t>(t)];
    // What a library call with I threads would get here (before the loop: it may allocate).
    if (thread_control && implicit_threads > 1) {
      int got = 1;
#pragma omp parallel num_threads(implicit_threads)
      {
        if (omp_get_thread_num() == 0) got = omp_get_num_threads();
      }
      mine.nested = got;
    }
    if (t == 0) {
      state.team_size = team;
      state.loop_start = SteadyClock::now();
      try {
        if (steps > 0) {
          workload.BeginStep();
        } else {
          stop = 1;
        }
      } catch (...) {
        state.master_error = std::current_exception();
        stop = 1;
      }
      state.loop_end = state.loop_start;
    }
#pragma omp barrier
    SteadyClock::time_point last_progress = state.loop_start;
    // A team of one needs no barriers (each costs a call into the OpenMP runtime per level).
    const bool barriers = team > 1;
    // Steps N/2 + 1, N/2 + 1 + N, ... are timed, the same on every thread (each counts for
    // itself, all in step); not the first, whose cold caches would speak for N steps.
    int until_timed = sample_interval / 2;
    for (int step = 1; stop == 0; ++step) {
      const bool timed_step = timed && until_timed == 0;
      if (timed) until_timed = until_timed == 0 ? sample_interval - 1 : until_timed - 1;
      for (int level = 0; level < levels; ++level) {
        // A team smaller than asked for takes the missing threads' groups too.
        for (int slot = t; slot < explicit_threads; slot += team) {
          for (const int g : schedule.GroupsOf(level, slot)) {
            bool ok = false;
            try {
              if (timed) {
                GroupSlot& gs = state.group_slots[static_cast<std::size_t>(g)];
                ++gs.solves;
                if (timed_step) {
                  ++gs.timed;
                  const SteadyClock::time_point start = SteadyClock::now();
                  ok = workload.SolveGroup(g, &gs.times);
                  gs.wall += SecondsSince(start);
                } else {
                  ok = workload.SolveGroup(g, nullptr);
                }
              } else {
                ok = workload.SolveGroup(g, nullptr);
              }
            } catch (...) {
              if (!mine.error) mine.error = std::current_exception();
            }
            if (!ok) failed_level.store(level, std::memory_order_relaxed);
          }
        }
        if (barriers) {
#pragma omp barrier
        }
        if (failed_level.load(std::memory_order_relaxed) <= level) break;
      }
      if (t == 0) {
        try {
          if (failed_level.load(std::memory_order_relaxed) != INT_MAX) {
            state.failed = true;
            stop = 1;
          } else if (!workload.EndStep()) {
            state.failed = true;
            stop = 1;
          } else {
            state.completed = step;
            if (options.after_step) options.after_step(step);
            if (options.progress) {
              const SteadyClock::time_point now = SteadyClock::now();
              if (step == steps || Seconds(last_progress, now) >= options.progress_interval) {
                options.progress(step, steps);
                last_progress = now;
              }
            }
            if (step >= steps) {
              stop = 1;
            } else if (options.cancel != nullptr && options.cancel->load()) {
              state.cancelled = true;
              stop = 1;
            } else {
              workload.BeginStep();
            }
          }
        } catch (...) {
          state.master_error = std::current_exception();
          stop = 1;
        }
        if (stop != 0) state.loop_end = SteadyClock::now();
      }
      if (barriers) {
#pragma omp barrier
      }
    }
  }
}

// A group's routine totals over all its solves, from those of its timed solves.
RoutineTimes ScaledTimes(const GroupSlot& slot) {
  RoutineTimes out = slot.times;
  if (slot.timed == 0 || slot.timed == slot.solves) return out;
  const double scale = static_cast<double>(slot.solves) / static_cast<double>(slot.timed);
  for (int r = 0; r < kRoutineCount; ++r) {
    const auto i = static_cast<std::size_t>(r);
    out.seconds[i] *= scale;
    out.calls[i] = std::lround(static_cast<double>(out.calls[i]) * scale);
  }
  return out;
}

// Rethrows what a thread threw, then copies the loop's outcome into `result`.
void CollectResult(Workload& workload, const LoopState& state, bool thread_control,
                   int implicit_threads, ExecutionResult& result) {
  for (const ThreadSlot& s : state.thread_slots) {
    if (s.error) std::rethrow_exception(s.error);
  }
  if (state.master_error) std::rethrow_exception(state.master_error);

  result.explicit_threads_used = state.team_size;
  result.implicit_threads_used = 1;
  if (thread_control) {
    int nested_threads = implicit_threads;
    for (int t = 0; t < state.team_size; ++t) {
      nested_threads =
          std::min(nested_threads, state.thread_slots[static_cast<std::size_t>(t)].nested);
    }
    result.implicit_threads_used = nested_threads;
  }
  result.steps = state.completed;
  result.cancelled = state.cancelled;
  result.wall_seconds = Seconds(state.loop_start, state.loop_end);
  if (state.failed) {
    result.ok = false;
    result.failure = workload.FailureMessage();
  }
  for (std::size_t g = 0; g < state.group_slots.size(); ++g) {
    result.group_times[g] = ScaledTimes(state.group_slots[g]);
    const GroupSlot& slot = state.group_slots[g];
    result.group_wall_seconds[g] = slot.timed > 0 ? slot.wall * static_cast<double>(slot.solves) /
                                                        static_cast<double>(slot.timed)
                                                  : 0.0;
  }
}

}  // namespace

ExecutionResult Execute(Workload& workload, const ExecutionOptions& options) {
  const Configuration& config = options.configuration;
  // The GPU count only when GPUs are asked for: counting opens the CUDA runtime.
  CheckMachineFits(config, ThisMachine().logical_cores, config.gpus > 0 ? GpuCount() : 0,
                   options.allow_oversubscription);
  const std::vector<GroupNode>& groups = workload.groups();
  CheckDag(groups);
  const GroupBackends backends = ResolveBackends(groups, config);
  const Schedule schedule =
      MakeSchedule(groups, backends.on_gpu, config.explicit_threads, config.gpus);

  ExecutionResult result;
  result.configuration = config;
  result.backends = backends.names;
  result.devices = schedule.devices();
  result.group_times.assign(groups.size(), RoutineTimes{});
  result.group_wall_seconds.assign(groups.size(), 0.0);

  // The workload holds the cancel flag for this run only (a later Prepare outside Execute must
  // not poll a flag that may be gone).
  const CancelScope cancel_scope(workload, options.cancel);
  result.chosen_backends = result.backends;
  if (!SetUp(workload, options, backends, schedule, result)) return result;
  if (const std::vector<std::string> chosen = workload.ChosenBackends();
      chosen.size() == groups.size()) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (result.backends[g] == linalg::kAutoBackend) result.chosen_backends[g] = chosen[g];
    }
  }

  const int steps = options.steps < 0 ? workload.step_count() : options.steps;
  // At least kMinTimedSteps timed steps when the run has that many: a short run's estimate
  // must not rest on one or two steps.
  constexpr int kMinTimedSteps = 8;
  const int asked = options.routine_sample_interval > 0 ? options.routine_sample_interval
                                                        : workload.routine_sample_interval();
  result.routine_sample_interval = std::max(1, std::min(asked, steps / kMinTimedSteps));
  LoopState state(groups.size(), config.explicit_threads);
  RunSteps(workload, options, schedule, backends.thread_control, steps,
           result.routine_sample_interval, state);
  CollectResult(workload, state, backends.thread_control, config.implicit_threads, result);
  return result;
}

}  // namespace gesim::exec
