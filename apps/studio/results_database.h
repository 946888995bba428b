// Read-only queries of a gesim results database (docs/database.md) for the results browser:
// runs with their model, scenario, configuration and machine, configurations with their
// best/mean times, one run's group timings, and the training samples. The file is opened with
// PRAGMA query_only, so browsing never changes it (not even the machine row that
// store::Database::Open records); every machine's rows are shown.
#ifndef GESIM_APPS_STUDIO_RESULTS_DATABASE_H_
#define GESIM_APPS_STUDIO_RESULTS_DATABASE_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gesim/store/database.h"

namespace gesim::store {
class SqliteConnection;
}

namespace gesim::studio {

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
  store::TrainingSample sample;
};

// Unset fields select everything; scenario "" selects the mechanism runs (no scenario).
struct ResultsFilter {
  std::optional<std::string> model{};
  std::optional<std::string> scenario{};
};

class ResultsDatabase {
 public:
  // Opens an existing gesim database for reading. Throws InputError naming the file and what to
  // do when it is missing, a folder, not a SQLite file, another program's database or written
  // by a newer gesim.
  static ResultsDatabase Open(const std::string& path);

  ResultsDatabase(ResultsDatabase&&) noexcept;
  ResultsDatabase& operator=(ResultsDatabase&&) noexcept;
  ~ResultsDatabase();

  const std::string& path() const;

  std::vector<std::string> Models() const;     // names of the models that have runs, sorted
  std::vector<std::string> Scenarios() const;  // parameters ("" for mechanisms), sorted
  std::vector<RunRow> Runs(const ResultsFilter& filter) const;  // by id
  // Every configuration that has a run matching the filter, by key.
  std::vector<ConfigurationRow> Configurations(const ResultsFilter& filter) const;
  std::vector<GroupTimingRow> GroupTimings(int64_t run_id) const;  // by group, routine
  std::vector<TrainingSampleRow> TrainingSamples() const;

 private:
  explicit ResultsDatabase(std::unique_ptr<store::SqliteConnection> db);
  std::unique_ptr<store::SqliteConnection> db_;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_RESULTS_DATABASE_H_
