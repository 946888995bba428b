// Per-routine timings of one group: what the executor gathers during a run and the training mode
// stores as samples. Plain arrays, no allocation: safe inside the time-step loop.
#ifndef GESIM_CORE_ROUTINE_TIMES_H_
#define GESIM_CORE_ROUTINE_TIMES_H_

#include <array>
#include <chrono>

namespace gesim {

// The basic routines of a group (source paper §5): a mechanism group assembles Phi and J,
// factorises J and solves; a synthetic group factorises and solves, multiplies and adds.
enum class Routine { kAssembly, kFactorisation, kSolve, kMultiply, kAdd };
inline constexpr int kRoutineCount = 5;

// "assembly", "factorisation", "solve", "multiply", "add" (the database's spelling).
const char* ToString(Routine routine);

struct RoutineTimes {
  std::array<double, kRoutineCount> seconds{};
  std::array<long, kRoutineCount> calls{};

  void Add(Routine r, double s) {
    seconds[static_cast<int>(r)] += s;
    ++calls[static_cast<int>(r)];
  }
  double total() const {
    double t = 0.0;
    for (double s : seconds) t += s;
    return t;
  }
  void Clear() { *this = RoutineTimes{}; }
};

// Times one routine into `times` when it is not null (RAII; steady_clock, no allocation).
class RoutineTimer {
 public:
  using Clock = std::chrono::steady_clock;
  RoutineTimer(RoutineTimes* times, Routine routine)
      : times_(times), routine_(routine), start_(times ? Clock::now() : Clock::time_point{}) {}
  ~RoutineTimer() {
    if (times_) times_->Add(routine_, std::chrono::duration<double>(Clock::now() - start_).count());
  }
  RoutineTimer(const RoutineTimer&) = delete;
  RoutineTimer& operator=(const RoutineTimer&) = delete;

 private:
  RoutineTimes* times_;
  Routine routine_;
  Clock::time_point start_;
};

}  // namespace gesim

#endif  // GESIM_CORE_ROUTINE_TIMES_H_
