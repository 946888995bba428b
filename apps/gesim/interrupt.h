// Ctrl-C during a long run or sweep: the first SIGINT (or SIGTERM, or SIGHUP) asks the running
// command to stop cleanly (the executor checks the flag between steps, the sweeps between runs, so
// every finished run is in the database and the same command resumes the sweep); a second one ends
// the process at once.
#ifndef GESIM_APPS_GESIM_INTERRUPT_H_
#define GESIM_APPS_GESIM_INTERRUPT_H_

#include <atomic>

namespace gesim::cli {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& InterruptFlag();

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_INTERRUPT_H_
