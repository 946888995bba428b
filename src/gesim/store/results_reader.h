// Read-only queries of a results database (docs/database.md) for the browsing and reporting
// tools: runs with their model, scenario, configuration and machine, configurations with their
// best/mean/worst times, one run's group timings, the training samples. Every machine's rows
// are shown. The file is opened by Database::OpenForReading, so reading never changes it (no
// machine row, no journal files) and a missing, foreign or newer file is refused with its
// messages.
#ifndef GESIM_STORE_RESULTS_READER_H_
#define GESIM_STORE_RESULTS_READER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gesim/store/database.h"

namespace gesim::store {

struct RunRow {
  int64_t id = 0;
  std::string model;
  std::string scenario;  // "" for a mechanism
  std::string configuration;
  std::string mode;
  std::string sweep;
  int repetition = 0;
  int explicit_threads_used = 1, implicit_threads_used = 1;
  int steps = 0;
  double wall_seconds = 0.0;  // NaN when not measured
  bool ok = true;
  std::string failure;
  std::string machine;  // hostname
  std::string created;
};

// A configuration with the times of its runs that match the filter (successful, measured runs
// only; runs = 0 and NaN times when none).
struct ConfigurationRow {
  int64_t id = 0;
  std::string key;
  int explicit_threads = 1, implicit_threads = 1;
  std::string backend;
  int gpus = 0;
  std::string gpu_interface;
  int runs = 0;
  double best_seconds = 0.0, mean_seconds = 0.0, worst_seconds = 0.0;
};

struct GroupTimingRow {
  std::string group;
  int size = 0;
  int sparsity = 0;
  std::string backend;
  std::string routine;
  long calls = 0;
  double seconds = 0.0;
};

struct TrainingSampleRow {
  std::string machine;  // hostname
  std::string job;
  TrainingSample sample;
};

// Unset fields select everything; scenario "" selects the mechanism runs (no scenario).
struct ResultsFilter {
  std::optional<std::string> model{};
  std::optional<std::string> scenario{};
};

class ResultsReader {
 public:
  // Database::OpenForReading(path, machine): throws its InputErrors.
  static ResultsReader Open(const std::string& path, const MachineFingerprint& machine = {});

  const std::string& path() const { return db_.path(); }

  std::vector<std::string> Models() const;     // names of the models that have runs, sorted
  std::vector<std::string> Scenarios() const;  // parameters ("" for mechanisms), sorted
  std::vector<RunRow> Runs(const ResultsFilter& filter) const;  // by id
  // Every configuration that has a run matching the filter, by key.
  std::vector<ConfigurationRow> Configurations(const ResultsFilter& filter) const;
  std::vector<GroupTimingRow> GroupTimings(int64_t run_id) const;  // by group, routine
  std::vector<TrainingSampleRow> TrainingSamples() const;          // in the order stored

 private:
  explicit ResultsReader(Database db) : db_(std::move(db)) {}
  Database db_;
};

}  // namespace gesim::store

#endif  // GESIM_STORE_RESULTS_READER_H_
