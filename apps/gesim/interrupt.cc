#include "interrupt.h"

#include <csignal>

namespace gesim::cli {

namespace {

std::atomic<bool> interrupted{false};

extern "C" void OnInterrupt(int signal) {
  if (interrupted.exchange(true)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

const std::atomic<bool>& InterruptFlag() {
  static const bool installed = [] {
    std::signal(SIGINT, OnInterrupt);
    std::signal(SIGTERM, OnInterrupt);
    // A closed terminal or ssh session: stop as cleanly as for Ctrl-C, not with exit 129.
    std::signal(SIGHUP, OnInterrupt);
    return true;
  }();
  (void)installed;
  return interrupted;
}

}  // namespace gesim::cli
