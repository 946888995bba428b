// Wall-clock intervals in seconds on the steady clock, the one every timing in gesim uses (it
// never jumps when the system time is set). No allocation: safe inside the time-step loop.
#ifndef GESIM_CORE_CLOCK_H_
#define GESIM_CORE_CLOCK_H_

#include <chrono>

namespace gesim {

using SteadyClock = std::chrono::steady_clock;

// Seconds from `from` to `to`.
inline double Seconds(SteadyClock::time_point from, SteadyClock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// Seconds from `from` to now.
inline double SecondsSince(SteadyClock::time_point from) {
  return Seconds(from, SteadyClock::now());
}

}  // namespace gesim

#endif  // GESIM_CORE_CLOCK_H_
