#include "gesim/exec/devices.h"

#include <dirent.h>

#include <cctype>
#include <cstdlib>
#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/model/model.h"

namespace gesim::exec {

namespace {

// Entries of /proc/driver/nvidia/gpus: one folder (named by PCI address) per GPU.
int DriverGpus() {
  DIR* dir = opendir("/proc/driver/nvidia/gpus");
  if (dir == nullptr) return 0;
  int count = 0;
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] != '.') ++count;
  }
  closedir(dir);
  return count;
}

}  // namespace

int VisibleGpus(int driver_gpus, const char* cuda_visible_devices) {
  if (cuda_visible_devices == nullptr) return driver_gpus;
  const std::string text = cuda_visible_devices;
  int count = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string entry =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    // An index; UUIDs ("GPU-...", "MIG-...") name one device each.
    bool index = !entry.empty();
    for (char c : entry) index = index && std::isdigit(static_cast<unsigned char>(c)) != 0;
    if (index) {
      if (std::atol(entry.c_str()) >= driver_gpus) break;
    } else if (entry.rfind("GPU-", 0) != 0 && entry.rfind("MIG-", 0) != 0) {
      break;  // "-1", "", "NoDevFiles": no further device is visible
    }
    ++count;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return count < driver_gpus ? count : driver_gpus;
}

int GpuCount() {
  static const int count = VisibleGpus(DriverGpus(), std::getenv("CUDA_VISIBLE_DEVICES"));
  return count;
}

void CheckMachineFits(const Configuration& c, int logical_cores, int machine_gpus,
                      bool allow_oversubscription) {
  const std::string key = "configuration '" + c.Key() + "': ";
  if (c.explicit_threads < 1 || c.implicit_threads < 1) {
    throw ArgumentError(key + "explicit and implicit threads must both be at least 1");
  }
  const long threads = static_cast<long>(c.explicit_threads) * c.implicit_threads;
  // Before the cores: oversubscription allowed or not, the OpenMP runtime must never be asked
  // for more threads than it can create (libgomp crashes or aborts without a word).
  if (threads > model::kMaxThreads) {
    throw ArgumentError(key + "E x I = " + std::to_string(threads) + " threads exceed the " +
                        std::to_string(model::kMaxThreads) +
                        " threads a configuration may use in all, even with oversubscription "
                        "allowed; lower E or I");
  }
  if (!allow_oversubscription && logical_cores > 0 && threads > logical_cores) {
    throw ArgumentError(key + "E x I = " + std::to_string(threads) + " threads exceed the " +
                        std::to_string(logical_cores) +
                        " logical cores of this machine; lower E or I, or allow oversubscription "
                        "explicitly to measure it anyway");
  }
  if (c.gpus < 0) throw ArgumentError(key + "the GPU count cannot be negative");
  if (c.gpus > machine_gpus) {
    throw ArgumentError(key + std::to_string(c.gpus) + " GPU" + (c.gpus == 1 ? "" : "s") +
                        " asked for, but this machine has " +
                        (machine_gpus == 0 ? std::string("none (no NVIDIA driver found)")
                                           : std::to_string(machine_gpus)) +
                        "; use gpus=" + std::to_string(machine_gpus) +
                        " ('gesim backends' lists the "
                        "devices)");
  }
  if (c.gpus > c.explicit_threads) {
    throw ArgumentError(key + "each GPU is driven by one explicit thread, so gpus = " +
                        std::to_string(c.gpus) + " needs E >= " + std::to_string(c.gpus));
  }
}

}  // namespace gesim::exec
