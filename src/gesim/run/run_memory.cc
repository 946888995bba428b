#include "gesim/run/run_memory.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "gesim/core/error.h"
#include "gesim/core/number_text.h"
#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_csv_writer.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/output/trajectory_sampling.h"
#include "gesim/synthetic/pattern.h"

namespace gesim::run {

namespace {

constexpr double kDouble = 8.0, kIndex = 4.0;

// A pattern in CSC: row indices and column starts.
double PatternBytes(double n, double nonzeros) { return kIndex * (nonzeros + n + 1.0); }

// A dense LU: the n x n factors and the pivots.
double FactorBytes(double n) { return kDouble * n * n + kIndex * n; }

double SyntheticGroupBytes(int size, int sparsity, bool dense_routines) {
  const double n = size;
  const double nonzeros = static_cast<double>(synthetic::TargetNonzeros(size, sparsity));
  double bytes = 2.0 * PatternBytes(n, nonzeros)  // the kernel's and the solver's
                 + 2.0 * kDouble * nonzeros       // A and B
                 + 2.0 * kDouble * n;             // b and x
  if (dense_routines) bytes += kIndex * nonzeros + 3.0 * kDouble * n * n;  // offsets, A, B, C
  return bytes;
}

double MechanismGroupBytes(int size, int sparsity) {
  const double n = size;
  const double nonzeros = std::max(n, std::round(n * n * (100.0 - sparsity) / 100.0));
  // The Jacobian in its pattern, and a handful of vectors (q, q', q'', residual, steps).
  return PatternBytes(n, nonzeros) + kDouble * nonzeros + 8.0 * kDouble * n;
}

// The number in a "/proc/meminfo" line "MemTotal:  16314892 kB", in bytes; 0 when absent.
double MemTotal() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MemTotal:", 0) != 0) continue;
    std::istringstream fields(line.substr(9));
    double kb = 0.0;
    std::string unit;
    if (fields >> kb >> unit && unit == "kB") return kb * 1024.0;
  }
  return 0.0;
}

// A control group v2 limit ("max": none), in bytes; 0 when none.
double CgroupLimit() {
  std::ifstream in("/sys/fs/cgroup/memory.max");
  std::string text;
  if (!(in >> text) || text == "max") return 0.0;
  const double v = ParseNumber(text).value_or(0.0);
  return v > 0.0 ? v : 0.0;
}

std::string Plural(int count, const char* word) {
  return std::to_string(count) + " " + word + (count == 1 ? "" : "s");
}

}  // namespace

MemoryEstimate EstimateMemory(const tuning::RunnableModel& model,
                              const exec::Configuration& configuration, bool rows_in_memory) {
  MemoryEstimate e;
  e.steps = model.step_count();
  bool dense = false;  // dense multiply or add: BLAS packing buffers per thread
  if (const synthetic::SyntheticSystem* system = model.synthetic_system()) {
    for (Routine r : system->routines())
      dense = dense || r == Routine::kMultiply || r == Routine::kAdd;
    for (const synthetic::SyntheticGroup& g : system->groups()) {
      e.matrices += SyntheticGroupBytes(g.size, g.sparsity, dense);
      e.factorisations += FactorBytes(g.size);
    }
  } else {
    for (const exec::GroupNode& g : model.groups()) {
      e.matrices += MechanismGroupBytes(g.size, g.sparsity);
      e.factorisations += FactorBytes(g.size);
    }
    const output::TrajectoryRecorder probe(*model.system(), 0);
    const model::Settings& settings = model.system()->settings();
    const double row = kDouble * probe.columns();
    if (rows_in_memory) {
      e.trajectory =
          row * output::TrajectorySampling(e.steps, settings.trajectory_every).KeptRows();
    } else {
      // The row being assembled, and the file writer's buffer (two rows at least).
      e.trajectory = row + std::max(static_cast<double>(output::kCsvWriterBufferBytes),
                                    2.0 * probe.columns() * (output::kMaxCsvNumberChars + 1));
    }
  }
  const long threads = static_cast<long>(std::max(1, configuration.explicit_threads)) *
                       std::max(1, configuration.implicit_threads);
  e.threads = static_cast<int>(std::min<long>(threads, 1L << 30));
  e.thread_stacks =
      static_cast<double>(threads) * (kBytesPerThread + (dense ? kPackingBytesPerThread : 0.0));
  return e;
}

double MachineMemoryBytes() {
  double bytes = MemTotal();
  if (bytes <= 0.0) {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) bytes = static_cast<double>(pages) * static_cast<double>(page);
  }
  const double limit = CgroupLimit();
  if (limit > 0.0 && (bytes <= 0.0 || limit < bytes)) bytes = limit;
  return bytes;
}

std::string FormatBytes(double bytes) {
  static const char* const kUnits[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int unit = 0;
  while (bytes >= 999.5 && unit < 5) {
    bytes /= 1000.0;
    ++unit;
  }
  char text[32];
  if (unit == 0) {
    std::snprintf(text, sizeof text, "%.0f B", bytes);
  } else {
    std::snprintf(text, sizeof text, "%.3g %s", bytes, kUnits[unit]);
  }
  return text;
}

std::string Describe(const MemoryEstimate& e) {
  return "about " + FormatBytes(e.total()) + " (matrices " + FormatBytes(e.matrices) +
         ", factorisations " + FormatBytes(e.factorisations) + ", trajectory " +
         FormatBytes(e.trajectory) + ", " + Plural(e.threads, "thread") + " " +
         FormatBytes(e.thread_stacks) + ")";
}

std::string MemoryRefusal(const tuning::RunnableModel& model, const MemoryEstimate& e,
                          double available) {
  if (available <= 0.0 || e.total() <= available) return "";
  std::string what;
  if (e.thread_stacks >= e.matrices + e.factorisations + e.trajectory) {
    what = "use fewer threads (E x I)";
  } else if (e.trajectory >= e.matrices + e.factorisations) {
    what =
        "record fewer steps (a larger tIncr or a smaller tEnd) or only the outputs "
        "(trajectory: outputs)";
  } else if (model.synthetic()) {
    what =
        "lower dimT, dimSG or numSG (a group of size n holds about 4 n^2 doubles with "
        "multiply or add among its routines, n^2 without)";
  } else {
    what = "split the largest groups into smaller ones";
  }
  return "the run would need " + Describe(e) + " of memory, more than the " +
         FormatBytes(available) + " this machine has; " + what +
         ", or allow large runs explicitly to try anyway";
}

void CheckMemoryFits(const tuning::RunnableModel& model, const MemoryEstimate& estimate,
                     bool allow_large) {
  if (allow_large) return;
  const std::string why = MemoryRefusal(model, estimate, MachineMemoryBytes());
  if (!why.empty()) throw MemoryRefusalError(model.file() + ": " + why);
}

}  // namespace gesim::run
