#include "gesim/tuning/routine_training.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/model/model.h"

namespace gesim::tuning {

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Restores max-active-levels when the timing ends, thrown or not.
class NestedLevels {
 public:
  NestedLevels() : saved_(omp_get_max_active_levels()) {
    if (saved_ < 2) omp_set_max_active_levels(2);
  }
  ~NestedLevels() { omp_set_max_active_levels(saved_); }
  NestedLevels(const NestedLevels&) = delete;
  NestedLevels& operator=(const NestedLevels&) = delete;

 private:
  int saved_;
};

constexpr int kMaxRepetitions = 1000;

}  // namespace

std::vector<store::TrainingSample> TimeKernel(const KernelTiming& timing) {
  const int copies = std::max(1, timing.concurrent);
  // The team below is opened with `copies` threads, each nesting `implicit_threads`: the
  // executor's thread limit holds here too (the OpenMP runtime crashes far above it).
  if (static_cast<long>(copies) * std::max(1, timing.implicit_threads) > model::kMaxThreads) {
    throw ArgumentError("timing " + timing.backend + " with " + std::to_string(copies) +
                        " concurrent copies x " + std::to_string(timing.implicit_threads) +
                        " implicit threads: more than the " + std::to_string(model::kMaxThreads) +
                        " threads a configuration may use in all");
  }
  const linalg::BackendRegistry& registry = linalg::BackendRegistry::Instance();
  registry.Get(timing.backend);  // an unknown backend fails before any thread starts
  bool dense = false;
  for (Routine r : timing.routines) dense = dense || r == Routine::kMultiply || r == Routine::kAdd;
  // The routines timed, in order: new values first, as every internal iteration of a run.
  std::vector<Routine> timed = {Routine::kAssembly};
  for (Routine r : timing.routines) {
    if (std::find(timed.begin(), timed.end(), r) == timed.end()) timed.push_back(r);
  }

  // per copy -> per routine -> per-call seconds of each repetition
  std::vector<std::array<std::vector<double>, kRoutineCount>> seconds(
      static_cast<std::size_t>(copies));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(copies));
  const int repetitions = std::max(1, timing.repetitions);
  int team = 1;
  bool stop = false;  // written by thread 0 between two barriers
  // Per round: each copy's busy seconds, and (thread 0) the round's wall time from barrier to
  // barrier over the copies' mean busy time: how much longer a level of `copies` groups lasts
  // than its calls, for the slowest copy and the wake-ups at the barrier.
  std::vector<double> busy(static_cast<std::size_t>(copies), 0.0);
  std::vector<double> stretch;
  stretch.reserve(kMaxRepetitions);
  const NestedLevels nested;
#pragma omp parallel num_threads(copies)
  {
    const int t = omp_get_thread_num();
#pragma omp single
    team = omp_get_num_threads();
    auto& mine = seconds[static_cast<std::size_t>(t)];
    std::unique_ptr<synthetic::GroupKernel> kernel;
    try {
      // Built on its own thread: its matrices live where that thread touches them first.
      kernel = std::make_unique<synthetic::GroupKernel>(
          timing.size, timing.sparsity, timing.pattern, 1000003u * static_cast<unsigned>(t + 1),
          registry.Create(timing.backend), timing.implicit_threads, dense);
    } catch (...) {
      errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
    // A warm-up round (first numerical factorisation, caches), which also sizes the rounds.
    double warm = 0.0;
#pragma omp barrier
    if (kernel) {
      try {
        RoutineTimes times;
        {
          RoutineTimer timer(&times, Routine::kAssembly);
          kernel->Assemble(0);
        }
        kernel->RunRoutines(timing.routines, &times);
        warm = times.total();
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
      }
    }
#pragma omp barrier
    for (auto& v : mine) v.reserve(kMaxRepetitions);
    // Rounds until both the repetitions and the minimum time are reached (thread 0 decides
    // between rounds, so barrier waits on a busy machine count towards the time too).
    const auto rounds_start = SteadyClock::now();
    for (int rep = 1;; ++rep) {
      // Thread 0 writes stop only after this barrier, which every thread reaches after reading
      // it below: a slow thread never sees the next round's decision early.
#pragma omp barrier
      const auto round_start = SteadyClock::now();
      // Every copy starts each round together: they compete as the groups of a level do.
      if (kernel && !errors[static_cast<std::size_t>(t)]) {
        try {
          RoutineTimes times;
          {
            RoutineTimer timer(&times, Routine::kAssembly);
            kernel->Assemble(rep);
          }
          kernel->RunRoutines(timing.routines, &times);
          busy[static_cast<std::size_t>(t)] = times.total();
          for (Routine r : timed) {
            const auto k = static_cast<std::size_t>(r);
            if (times.calls[k] > 0) {
              mine[k].push_back(times.seconds[k] / static_cast<double>(times.calls[k]));
            }
          }
        } catch (...) {
          errors[static_cast<std::size_t>(t)] = std::current_exception();
        }
      }
      if (t == 0) {
        const double elapsed = SecondsSince(rounds_start);
        stop = rep >= kMaxRepetitions ||
               (rep >= repetitions && (elapsed >= timing.min_seconds || warm <= 0.0));
      }
#pragma omp barrier
      // The others write busy again only after the next round's first barrier.
      if (t == 0 && team > 1) {
        const double wall = SecondsSince(round_start);
        double mean = 0.0;
        for (int k = 0; k < team; ++k) mean += busy[static_cast<std::size_t>(k)] / team;
        if (mean > 0.0) stretch.push_back(wall / mean);
      }
      if (stop) break;
    }
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }

  // Concurrent calls are charged the level's wall time, not only their own: the copies' median
  // per-call times scaled by the median stretch of the rounds (never below 1).
  const double level_factor = stretch.empty() ? 1.0 : std::max(1.0, Median(stretch));
  std::vector<store::TrainingSample> samples;
  for (Routine r : timed) {
    const auto k = static_cast<std::size_t>(r);
    std::vector<double> all;
    for (const auto& copy : seconds) all.insert(all.end(), copy[k].begin(), copy[k].end());
    if (all.empty()) continue;
    store::TrainingSample s;
    s.routine = ToString(r);
    s.size = timing.size;
    s.sparsity = timing.sparsity;
    s.pattern = synthetic::ToString(timing.pattern);
    s.backend = timing.backend;
    s.implicit_threads = timing.implicit_threads;
    s.concurrent = team;  // what OpenMP gave, not what was asked
    s.seconds = Median(all) * level_factor;
    s.calls = static_cast<int>(all.size());
    samples.push_back(std::move(s));
  }
  return samples;
}

}  // namespace gesim::tuning
