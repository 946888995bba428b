// A point of the configuration space (DESIGN.md §4): explicit threads E over independent groups,
// implicit threads I inside each library call, the backend of each group (or group class), the
// GPUs and their interface. What `gesim run` runs, what the normal mode sweeps, what the database
// stores beside every timing.
#ifndef GESIM_EXEC_CONFIGURATION_H_
#define GESIM_EXEC_CONFIGURATION_H_

#include <string>

namespace gesim::exec {

enum class GpuInterface {
  kDevice,     // data kept on the GPU: factorise and solve there
  kHostSolve,  // factorise on the GPU, solve on the CPU
};
const char* ToString(GpuInterface interface);  // "device", "host-solve"
// Inverse of ToString; false when `text` names no interface.
bool ParseGpuInterface(const std::string& text, GpuInterface* interface);

struct Configuration {
  int explicit_threads = 1;
  int implicit_threads = 1;
  // The backend of every group in the --backend syntax of backend_choice.h ("dense-small",
  // "terminal=dense-blis,structural=dense-small", "leg3=sparse-klu,dense-small").
  std::string backend = "dense-small";
  int gpus = 0;  // G: explicit threads 0..G-1 each drive one GPU, the others work on the CPU
  GpuInterface gpu_interface = GpuInterface::kDevice;

  // Canonical text, one per distinct configuration (database key, report column):
  // "E=2 I=1 backend=dense-small gpus=0" (then " interface=host-solve" only when gpus > 0 and
  // not the default). The backend text is written without blanks.
  std::string Key() const;
  // For people (logs, progress lines): "E=2 I=1 dense-small", then " gpus=G" and the interface
  // when not the default, as Key() but shorter.
  std::string Label() const;
  // Inverse of Key(); throws ArgumentError on bad text.
  static Configuration FromKey(const std::string& key);

  bool operator==(const Configuration&) const = default;
};

}  // namespace gesim::exec

#endif  // GESIM_EXEC_CONFIGURATION_H_
