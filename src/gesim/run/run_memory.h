// What a run will hold in memory, estimated from the compiled model before anything is
// allocated, for both model kinds: `gesim check` reports it, and `gesim run` refuses a run that
// cannot fit the machine (docs/reliability.md, "Memory"). A synthetic scenario of
// dimT = dimSG = 20000 and numSG = 50 wants some 800 GB; without this it grew until it ran out
// of memory or the kernel killed it.
#ifndef GESIM_RUN_RUN_MEMORY_H_
#define GESIM_RUN_RUN_MEMORY_H_

#include <string>

#include "gesim/core/error.h"
#include "gesim/exec/configuration.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::run {

// Bytes, summed over the groups (doubles, so that no product of dimensions overflows).
struct MemoryEstimate {
  int steps = 0;  // external iterations: round(tEnd / tIncr)
  // Per group: its matrices and vectors. Synthetic: the pattern (twice: the kernel's and the
  // solver's analysis), A and B in the pattern, b and x, and with multiply or add the dense
  // copies of A and B and the result C (3 n^2 doubles). Mechanism: the Jacobian in its pattern
  // and the group's vectors.
  double matrices = 0.0;
  // Per group: a dense LU (n^2 doubles and the pivots), which is also the bound for a sparse
  // backend (a random pattern fills in to nearly dense).
  double factorisations = 0.0;
  // The recorded trajectory (mechanisms; 0 for a scenario): kept in memory, 8 bytes x the rows
  // kept x columns; streamed to its file, the writer's buffer whatever the number of steps.
  double trajectory = 0.0;
  int threads = 1;  // E x I
  // threads x kBytesPerThread, and with multiply or add threads x kPackingBytesPerThread.
  double thread_stacks = 0.0;
  double total() const { return matrices + factorisations + trajectory + thread_stacks; }
};

// What one thread of a run is taken to hold: the part of its stack it touches, ...
inline constexpr double kBytesPerThread = 4.0 * 1024 * 1024;
// ... and, when a synthetic group multiplies or adds dense matrices, its BLAS packing buffers
// (BLIS 0.9 packs panels of B of 256 x 4080 doubles, 8.4 MB, and keeps them in a pool: a
// scenario of five groups of 200..300 was measured to take 18 MB more with multiply and add).
inline constexpr double kPackingBytesPerThread = 16.0 * 1024 * 1024;

// The estimate of `model` run with `configuration`'s E x I threads (its backend does not change
// it: every factorisation counts as dense), its trajectory kept in memory (`rows_in_memory`: a
// run without files that hands its rows over) or streamed to its file (`gesim run`).
MemoryEstimate EstimateMemory(const tuning::RunnableModel& model,
                              const exec::Configuration& configuration, bool rows_in_memory = true);

// The memory a run may use on this machine: MemTotal of /proc/meminfo (else the physical pages
// sysconf reports), or the control group's memory.max when that is lower. 0 when unknown.
double MachineMemoryBytes();

// "1.5 GB", "320 MB", "12 kB", "0 B" (powers of 1000, three significant digits at most).
std::string FormatBytes(double bytes);

// For people: "about 9.61 GB (matrices 3.2 GB, factorisations 1.6 GB, trajectory 0 B,
// 1 thread 4.19 MB)".
std::string Describe(const MemoryEstimate& estimate);

// Empty when the run fits in `available` bytes (or `available` is 0: unknown); else why not,
// naming the quantities and what to lower.
std::string MemoryRefusal(const tuning::RunnableModel& model, const MemoryEstimate& estimate,
                          double available);

// A run that does not fit this machine's memory (MemoryRefusal's reason, after the model's
// file); the caller lifts it by allowing large runs (the CLI's --allow-large).
class MemoryRefusalError : public Error {
 public:
  using Error::Error;
};

// Throws MemoryRefusalError (naming the model's file and MemoryRefusal's reason) when the run does
// not fit MachineMemoryBytes(), unless `allow_large`. Before anything of the run is allocated.
void CheckMemoryFits(const tuning::RunnableModel& model, const MemoryEstimate& estimate,
                     bool allow_large);

}  // namespace gesim::run

#endif  // GESIM_RUN_RUN_MEMORY_H_
