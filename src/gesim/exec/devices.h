// The devices a configuration runs on: how many GPUs this machine offers, and whether a
// configuration's threads and GPUs fit the machine (DESIGN.md section 4). The checks are pure
// functions of the machine's numbers so that every refusal is testable on any machine.
#ifndef GESIM_EXEC_DEVICES_H_
#define GESIM_EXEC_DEVICES_H_

#include <string>

#include "gesim/exec/configuration.h"

namespace gesim::exec {

// GPUs this machine offers: linalg::cuda::DeviceCount() (the CUDA runtime's count, which honours
// CUDA_VISIBLE_DEVICES), 0 in a build without CUDA. The first call opens the CUDA runtime, so
// callers ask only when a configuration wants GPUs.
int GpuCount();

// Throws ArgumentError, saying what to change, when `configuration` cannot run on a machine with
// `logical_cores` cores and `machine_gpus` GPUs: E or I below 1, E * I above
// model::kMaxThreads (always), E * I above the cores (unless `allow_oversubscription`), a
// negative GPU count, more GPUs than the machine has, or more GPUs
// than explicit threads (each GPU is driven by one explicit thread).
void CheckMachineFits(const Configuration& configuration, int logical_cores, int machine_gpus,
                      bool allow_oversubscription);

}  // namespace gesim::exec

#endif  // GESIM_EXEC_DEVICES_H_
