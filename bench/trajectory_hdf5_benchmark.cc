// Trajectory writers' speed (docs/performance.md, "Trajectory output"): the HDF5 writer,
// uncompressed and with deflate level 1, beside CSV, on rows as wide as the pose-driven Stewart
// platform's (t and q, v, a of 102 coordinates: 307 columns). The rate is the numbers' bytes
// (rows x columns x 8) per second of writing, the same for every format, so the MB/s compare
// directly; file_MB is what lands on the disk. Each iteration writes a whole file to a temporary
// folder and commits it (sync and rename included).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "gesim/core/atomic_file.h"
#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_hdf5.h"

namespace {

namespace fs = std::filesystem;

constexpr int kColumns = 307;

// Rows that look like a trajectory: smooth in time, full-precision values.
const std::vector<double>& Rows(int rows) {
  static std::vector<double> values;
  if (values.size() != static_cast<std::size_t>(rows) * kColumns) {
    values.resize(static_cast<std::size_t>(rows) * kColumns);
    for (int r = 0; r < rows; ++r) {
      const double t = r * 1e-3;
      values[static_cast<std::size_t>(r) * kColumns] = t;
      for (int c = 1; c < kColumns; ++c) {
        values[static_cast<std::size_t>(r) * kColumns + c] = std::sin(t * (1.0 + 0.01 * c)) + c;
      }
    }
  }
  return values;
}

std::vector<std::string> Names() {
  std::vector<std::string> names = {"t"};
  for (int c = 1; c < kColumns; ++c) {
    names.push_back(std::string(c <= 102   ? "q:"
                                : c <= 204 ? "v:"
                                           : "a:") +
                    "c" + std::to_string((c - 1) % 102));
  }
  return names;
}

std::string Folder() {
  const fs::path dir =
      fs::temp_directory_path() / ("gesim_trajectory_bench." + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir.string();
}

void BM_Hdf5Writer(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int level = static_cast<int>(state.range(1));
  const std::vector<double>& values = Rows(rows);
  gesim::output::TrajectoryHeader header;
  header.names = Names();
  const std::string path = Folder() + "/trajectory.h5";
  for (auto _ : state) {
    gesim::output::Hdf5TrajectoryWriter writer(path, level);
    writer.Begin(header);
    for (int r = 0; r < rows; ++r) {
      writer.Append(std::span<const double>(values).subspan(static_cast<std::size_t>(r) * kColumns,
                                                            kColumns));
    }
    writer.Commit("{}");
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(values.size()) * 8);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  fs::remove_all(Folder());
}
BENCHMARK(BM_Hdf5Writer)
    ->ArgNames({"rows", "deflate"})
    ->Args({10000, 0})
    ->Args({10000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// CSV as gesim writes it today (%.17g-equivalent text through std::to_chars, one atomic file).
void BM_CsvWriter(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const std::vector<double>& values = Rows(rows);
  const std::vector<std::string> names = Names();
  const std::string path = Folder() + "/trajectory.csv";
  for (auto _ : state) {
    gesim::WriteFileAtomically(path, gesim::output::FormatCsv(names, values));
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(values.size()) * 8);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  fs::remove_all(Folder());
}
BENCHMARK(BM_CsvWriter)
    ->ArgNames({"rows"})
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
