// The devices a configuration runs on: how many GPUs this machine offers, and whether a
// configuration's threads and GPUs fit the machine (DESIGN.md section 4). The checks are pure
// functions of the machine's numbers so that every refusal is testable on any machine.
#ifndef GESIM_EXEC_DEVICES_H_
#define GESIM_EXEC_DEVICES_H_

#include <string>

#include "gesim/exec/configuration.h"

namespace gesim::exec {

// GPUs the CUDA runtime would see: the NVIDIA driver's GPUs (/proc/driver/nvidia/gpus), limited
// by CUDA_VISIBLE_DEVICES when it is set. 0 on a machine without the driver. Read once.
int GpuCount();

// The count CUDA_VISIBLE_DEVICES leaves of `driver_gpus`: unset (nullptr) leaves all; otherwise
// the comma-separated entries up to the first invalid one ("-1", an index >= driver_gpus, or
// text CUDA does not accept), as the CUDA runtime reads it.
int VisibleGpus(int driver_gpus, const char* cuda_visible_devices);

// Throws ArgumentError, saying what to change, when `configuration` cannot run on a machine with
// `logical_cores` cores and `machine_gpus` GPUs: E or I below 1, E * I above
// model::kMaxThreads (always), E * I above the cores (unless `allow_oversubscription`), a
// negative GPU count, more GPUs than the machine has, or more GPUs
// than explicit threads (each GPU is driven by one explicit thread).
void CheckMachineFits(const Configuration& configuration, int logical_cores, int machine_gpus,
                      bool allow_oversubscription);

}  // namespace gesim::exec

#endif  // GESIM_EXEC_DEVICES_H_
