// The streaming CSV trajectory writer's speed in MB/s of text (docs/performance.md, "Trajectory
// output"): rows of 613 doubles, the width of the Stewart platform's trajectory (t and q, v, a of
// its 102 coordinates and 2 outputs), of varied magnitudes, appended as the run loop does, then
// the file committed (synced and renamed). Also the formatting alone, without the file.
// Reproduce: build/ci/bench/trajectory_writer_benchmark --benchmark_min_time=0.5
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_csv_writer.h"

namespace {

constexpr int kColumns = 613;

std::vector<double> Rows(int rows) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> values(static_cast<std::size_t>(rows) * kColumns);
  for (int r = 0; r < rows; ++r) {
    values[static_cast<std::size_t>(r) * kColumns] = r * 1e-3;
    for (int c = 1; c < kColumns; ++c) {
      // Positions of order 1, velocities of order 10, accelerations of order 100.
      values[static_cast<std::size_t>(r) * kColumns + c] = uniform(rng) * std::pow(10.0, c % 3);
    }
  }
  return values;
}

void CsvWriterMegabytesPerSecond(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const std::vector<double> values = Rows(rows);
  gesim::output::TrajectoryHeader header;
  header.names.push_back("t");
  for (int c = 1; c < kColumns; ++c) header.names.push_back("q:c" + std::to_string(c));
  header.units.assign(header.names.size(), "");
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_trajectory_writer_benchmark." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "trajectory.csv").string();
  std::int64_t bytes = 0;
  for (auto _ : state) {
    gesim::output::CsvTrajectoryWriter writer(path);
    writer.Begin(header);
    for (int r = 0; r < rows; ++r) {
      writer.Append(std::span<const double>(values.data() + static_cast<std::size_t>(r) * kColumns,
                                            kColumns));
    }
    writer.Commit("");
    bytes += static_cast<std::int64_t>(std::filesystem::file_size(path));
  }
  state.SetBytesProcessed(bytes);
  std::filesystem::remove_all(dir);
}
BENCHMARK(CsvWriterMegabytesPerSecond)->Arg(20000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The number formatting alone (AppendCsvNumber into memory): the writer's ceiling.
void CsvFormattingMegabytesPerSecond(benchmark::State& state) {
  const std::vector<double> values = Rows(2000);
  std::vector<char> out(values.size() * (gesim::output::kMaxCsvNumberChars + 1));
  std::int64_t bytes = 0;
  for (auto _ : state) {
    char* p = out.data();
    for (double v : values) {
      p = gesim::output::AppendCsvNumber(p, v);
      *p++ = ',';
    }
    benchmark::DoNotOptimize(p);
    bytes += p - out.data();
  }
  state.SetBytesProcessed(bytes);
}
BENCHMARK(CsvFormattingMegabytesPerSecond)->Unit(benchmark::kMillisecond);

}  // namespace
