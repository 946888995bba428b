#include "gesim/exec/devices.h"

#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/model/model.h"
#ifdef GESIM_HAVE_CUDA
#include "gesim/linalg/cuda_device.h"
#endif

namespace gesim::exec {

int GpuCount() {
#ifdef GESIM_HAVE_CUDA
  return linalg::cuda::DeviceCount();
#else
  return 0;  // no gpu backend is built, so no GPU can be driven
#endif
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
                            "; use gpus=" + std::to_string(machine_gpus),
                        "too-many-gpus");
  }
  if (c.gpus > c.explicit_threads) {
    throw ArgumentError(key + "each GPU is driven by one explicit thread, so gpus = " +
                        std::to_string(c.gpus) + " needs E >= " + std::to_string(c.gpus));
  }
}

}  // namespace gesim::exec
