// The configuration space a model's Scripts describe (DESIGN.md §4, §5): every explicit x
// implicit thread pair with E * I <= maxThreads (or the pairs the script lists), every GPU count
// to try, every backend choice to try (by default every registered CPU backend, each for every
// group). The normal mode runs each point; the training mode times the routines each point
// needs; the autotuner predicts each point and runs the best.
#ifndef GESIM_TUNING_CONFIGURATION_SPACE_H_
#define GESIM_TUNING_CONFIGURATION_SPACE_H_

#include <string>
#include <utility>
#include <vector>

#include "gesim/exec/configuration.h"
#include "gesim/model/model.h"

namespace gesim::tuning {

// What the machine and the build offer, as plain data (MachineSpaceContext reads them).
struct SpaceContext {
  int logical_cores = 1;
  int gpus_present = 0;
  // Registered backends, in registration order.
  std::vector<std::string> cpu_backends;             // devices include "cpu"
  std::vector<std::string> gpu_backends;             // devices include "gpu"
  std::vector<std::string> thread_control_backends;  // SetThreads changes a call's threads
};

// This machine and this build: ThisMachine() cores, the backend registry.
SpaceContext MachineSpaceContext();

struct ConfigurationSpace {
  std::vector<exec::Configuration> configurations;  // in enumeration order, no duplicates
  int max_threads = 1;                              // E * I never exceeds it
  std::vector<std::pair<int, int>> thread_pairs;    // (E, I) after filtering
  std::vector<std::string> notes;  // what was left out and why ("E=4 I=1: above maxThreads 2")
};

// maxThreads 0 means the logical cores. Listed pairs above maxThreads, GPU counts above the GPUs
// present and E below the GPU count are left out with a note. A uniform backend that cannot
// change its threads (no thread control) is tried with I = 1 only: I > 1 would run the same
// calls on idle cores. GPU counts > 0 pair with the listed backends, or by default with every
// GPU backend. Throws ArgumentError when nothing is left (naming why).
ConfigurationSpace EnumerateConfigurations(const model::Scripts& scripts,
                                           const SpaceContext& context);

// Every (E, I) with E * I <= max_threads, E ascending then I ascending.
std::vector<std::pair<int, int>> AllThreadPairs(int max_threads);

// The backend names a --backend text mentions ("terminal=a,structural=b,c" -> a, b, c), each
// once, in order of appearance.
std::vector<std::string> BackendNames(const std::string& backend_text);

}  // namespace gesim::tuning

#endif  // GESIM_TUNING_CONFIGURATION_SPACE_H_
