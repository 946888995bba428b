#include "gesim/exec/executor.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <exception>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/devices.h"
#include "gesim/exec/schedule.h"
#include "gesim/linalg/backend_registry.h"

namespace gesim::exec {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// Wider than a cache line and its adjacent-line prefetch: what one thread writes during the
// step loop never shares a line with what another writes.
constexpr std::size_t kLine = 128;

// One group's timings, written only by the thread that solves the group.
struct alignas(kLine) GroupSlot {
  RoutineTimes times;
  double wall = 0.0;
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

}  // namespace

ExecutionResult Execute(Workload& workload, const ExecutionOptions& options) {
  const Configuration& config = options.configuration;
  CheckMachineFits(config, ThisMachine().logical_cores, GpuCount(), options.allow_oversubscription);
  const std::vector<GroupNode>& groups = workload.groups();
  CheckDag(groups);

  // Backends per group, and which of them run on a GPU.
  const BackendChoice choice = BackendChoice::Parse({config.backend});
  choice.Validate(groups);
  std::vector<std::string> backends = choice.Assign(groups);
  const linalg::BackendRegistry& registry = linalg::BackendRegistry::Instance();
  std::vector<bool> on_gpu(groups.size(), false);
  bool thread_control = false;  // does any library call take implicit threads?
  for (std::size_t g = 0; g < groups.size(); ++g) {
    // The host-solve interface of a GPU backend is its "-host" twin (gpu-dense-host).
    if (config.gpus > 0 && config.gpu_interface == GpuInterface::kHostSolve &&
        RunsOnGpu(registry.Get(backends[g])) && registry.Find(backends[g] + "-host") != nullptr) {
      backends[g] += "-host";
    }
    const linalg::BackendInfo& info = registry.Get(backends[g]);
    on_gpu[g] = RunsOnGpu(info);
    thread_control = thread_control || info.thread_control;
    if (on_gpu[g] && config.gpus == 0) {
      throw ArgumentError("configuration '" + config.Key() + "': group '" + groups[g].name +
                          "' uses " + info.name +
                          ", which runs on a GPU; set gpus >= 1 or give the group a CPU backend");
    }
    if (const std::string why = info.WhyUnavailable(); !why.empty()) {
      throw ArgumentError("configuration '" + config.Key() + "': group '" + groups[g].name +
                          "': " + info.name + " cannot run here: " + why);
    }
  }
  const Schedule schedule = MakeSchedule(groups, on_gpu, config.explicit_threads, config.gpus);

  ExecutionResult result;
  result.configuration = config;
  result.backends = backends;
  result.devices = schedule.devices();
  result.group_times.assign(groups.size(), RoutineTimes{});
  result.group_wall_seconds.assign(groups.size(), 0.0);

  // A cancel during the set-up (a large scenario's matrices take minutes to generate) ends the
  // run as one during the steps does: cancelled, no step done.
  const auto cancelled_now = [&] { return options.cancel != nullptr && options.cancel->load(); };
  if (cancelled_now()) {
    result.cancelled = true;
    return result;
  }
  // The workload holds the flag for this run only (a later Prepare outside Execute must not
  // poll a flag that may be gone).
  const CancelScope cancel_scope(workload, options.cancel);
  workload.Prepare(backends, config.implicit_threads, schedule.devices());
  if (cancelled_now()) {
    result.cancelled = true;
    return result;
  }
  const Clock::time_point init_start = Clock::now();
  const bool initialised = workload.Initialise();
  result.initialise_seconds = Seconds(init_start, Clock::now());
  if (cancelled_now()) {
    result.cancelled = true;
    return result;
  }
  if (!initialised) {
    result.ok = false;
    result.failure = workload.FailureMessage();
    return result;
  }

  const int steps = options.steps < 0 ? workload.step_count() : options.steps;
  const int explicit_threads = config.explicit_threads;
  const int implicit_threads = config.implicit_threads;
  const int levels = schedule.levels();
  const bool timed = options.time_routines;

  // Everything the step loop writes exists before it starts.
  std::vector<GroupSlot> group_slots(groups.size());
  std::vector<ThreadSlot> thread_slots(static_cast<std::size_t>(explicit_threads));
  // Level of the failure that stops the run (INT_MAX: none). Written by the threads of one level
  // only, read by all after that level's barrier.
  std::atomic<int> failed_level{INT_MAX};
  int stop = 0;  // written by the master between barriers
  int team_size = 1;
  bool failed = false, cancelled = false;
  int completed = 0;
  std::exception_ptr master_error;
  Clock::time_point loop_start, loop_end;

  // Nested parallelism: the library calls inside the team open their own regions.
  const NestedLevels nested(2);
#pragma omp parallel num_threads(explicit_threads)
  {
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    ThreadSlot& mine = thread_slots[static_cast<std::size_t>(t)];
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
      team_size = team;
      loop_start = Clock::now();
      try {
        if (steps > 0) {
          workload.BeginStep();
        } else {
          stop = 1;
        }
      } catch (...) {
        master_error = std::current_exception();
        stop = 1;
      }
      loop_end = loop_start;
    }
#pragma omp barrier
    Clock::time_point last_progress = loop_start;
    for (int step = 1; stop == 0; ++step) {
      for (int level = 0; level < levels; ++level) {
        // A team smaller than asked for takes the missing threads' groups too.
        for (int slot = t; slot < explicit_threads; slot += team) {
          for (const int g : schedule.GroupsOf(level, slot)) {
            bool ok = false;
            try {
              if (timed) {
                GroupSlot& gs = group_slots[static_cast<std::size_t>(g)];
                const Clock::time_point start = Clock::now();
                ok = workload.SolveGroup(g, &gs.times);
                gs.wall += Seconds(start, Clock::now());
              } else {
                ok = workload.SolveGroup(g, nullptr);
              }
            } catch (...) {
              if (!mine.error) mine.error = std::current_exception();
            }
            if (!ok) failed_level.store(level, std::memory_order_relaxed);
          }
        }
#pragma omp barrier
        if (failed_level.load(std::memory_order_relaxed) <= level) break;
      }
      if (t == 0) {
        try {
          if (failed_level.load(std::memory_order_relaxed) != INT_MAX) {
            failed = true;
            stop = 1;
          } else if (!workload.EndStep()) {
            failed = true;
            stop = 1;
          } else {
            completed = step;
            if (options.after_step) options.after_step(step);
            if (options.progress) {
              const Clock::time_point now = Clock::now();
              if (step == steps || Seconds(last_progress, now) >= options.progress_interval) {
                options.progress(step, steps);
                last_progress = now;
              }
            }
            if (step >= steps) {
              stop = 1;
            } else if (options.cancel != nullptr && options.cancel->load()) {
              cancelled = true;
              stop = 1;
            } else {
              workload.BeginStep();
            }
          }
        } catch (...) {
          master_error = std::current_exception();
          stop = 1;
        }
        if (stop != 0) loop_end = Clock::now();
      }
#pragma omp barrier
    }
  }

  for (const ThreadSlot& s : thread_slots) {
    if (s.error) std::rethrow_exception(s.error);
  }
  if (master_error) std::rethrow_exception(master_error);

  result.explicit_threads_used = team_size;
  result.implicit_threads_used = 1;
  if (thread_control) {
    int nested_threads = implicit_threads;
    for (int t = 0; t < team_size; ++t) {
      nested_threads = std::min(nested_threads, thread_slots[static_cast<std::size_t>(t)].nested);
    }
    result.implicit_threads_used = nested_threads;
  }
  result.steps = completed;
  result.cancelled = cancelled;
  result.wall_seconds = Seconds(loop_start, loop_end);
  if (failed) {
    result.ok = false;
    result.failure = workload.FailureMessage();
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    result.group_times[g] = group_slots[g].times;
    result.group_wall_seconds[g] = group_slots[g].wall;
  }
  return result;
}

}  // namespace gesim::exec
