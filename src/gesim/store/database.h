// The results database (DESIGN.md §6): one SQLite file, created on first use, WAL mode. It keeps
// the machine, the models (by content hash), the scenarios, the configurations, every run with
// its per-group per-routine timings, and the training samples. One transaction per finished run
// or training job, keyed so that running an interrupted sweep again neither loses nor duplicates
// anything. Schema and example queries: docs/database.md.
//
// The store knows nothing of the executor: records are plain data, filled by the tuning module.
#ifndef GESIM_STORE_DATABASE_H_
#define GESIM_STORE_DATABASE_H_

#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gesim/core/error.h"

namespace gesim::store {

class SqliteConnection;
class ResultsReader;

// What makes results comparable: the same CPU, cores, GPUs and library versions. `key` is a hash
// of the other fields (two machines with the same key are the same machine for the tuner).
struct MachineFingerprint {
  std::string cpu_model;
  int logical_cores = 0;
  std::string gpus;       // "" or "NVIDIA H100 80GB HBM3 x1"
  std::string libraries;  // "dense-blis=BLIS 0.9.0; sparse-klu=KLU 1.3.9; ..."
  std::string hostname;   // informative; not part of the key
  std::string Key() const;
};

// A model as run: its name, the hash of its canonical text (model_writer output), the text.
struct ModelRecord {
  std::string name;
  std::string hash;  // hex SHA-256 of `text`
  std::string text;
  bool synthetic = false;
};

// The identity of one run inside a sweep: running the sweep again skips the keys it finds.
struct RunKey {
  std::string model_hash;
  std::string mode;           // simple | normal | training | autotuning
  std::string configuration;  // exec::Configuration::Key()
  int repetition = 0;         // 0-based
  std::string sweep;          // "" for simple runs (never skipped); else the sweep's id
};

struct GroupTimingRecord {
  std::string group;
  int size = 0;
  int sparsity = 0;
  std::string backend;
  std::string routine;   // ToString(Routine)
  double seconds = 0.0;  // summed over the run
  long calls = 0;
};

struct RunRecord {
  int64_t id = 0;  // set by InsertRun / the queries
  RunKey key;
  std::string model_name;
  std::string scenario;  // "numSG=6 dimT=12 dimSG=15 sparsity=70 nIntIter=1 pattern=random"
  int explicit_threads = 1, implicit_threads = 1;  // requested
  int explicit_threads_used = 1, implicit_threads_used = 1;
  std::string backend;  // the configuration's backend text
  int gpus = 0;
  std::string gpu_interface = "device";
  int steps = 0;
  double wall_seconds = 0.0;
  bool ok = true;
  std::string failure;
  double predicted_seconds = std::numeric_limits<double>::quiet_NaN();  // autotuning
  std::string created;     // UTC ISO 8601, set by InsertRun
  int64_t machine_id = 0;  // set by the queries; InsertRun always stores this machine's
  std::vector<GroupTimingRecord> groups;
};

// One timed basic routine: the training mode's output, the cost model's input.
struct TrainingSample {
  std::string routine;  // "factorisation", "solve", "multiply", "add", "assembly"
  int size = 0;
  int sparsity = 0;
  std::string pattern;  // random | banded | block | mechanism
  std::string backend;
  int implicit_threads = 1;
  int concurrent = 1;    // explicit threads running the same routine at the same time
  double seconds = 0.0;  // per call (median over the repetitions)
  int calls = 0;
  int64_t machine_id = 0;  // set by the queries; InsertTrainingSamples stores this machine's
};

// Unset fields select everything. The `{}` initialisers let callers name only the fields they
// set ({.sweep = id}) without -Wmissing-field-initializers.
struct RunFilter {
  std::optional<std::string> model_hash{};
  std::optional<std::string> mode{};
  std::optional<std::string> sweep{};
  bool this_machine_only = true;
};

// How long a writer waits for another process's write lock before giving up (InputError).
inline constexpr std::chrono::milliseconds kDefaultBusyTimeout{10000};

// The version of the schema this build writes (docs/database.md); the schema_version table holds
// the file's.
inline constexpr int kSchemaVersion = 1;

// One Database per thread (its SQLite connection is not shared between threads); several
// processes may use the same file at once.
class Database {
 public:
  // Opens or creates `path` (schema created or checked; WAL; foreign keys on) and records
  // `machine`. Throws InputError naming the file and what to do on a file that is not a gesim
  // database, a newer schema version, a read-only file or folder, or a lock held by another
  // process for longer than `busy_timeout` (also later, on any write).
  static Database Open(const std::string& path, const MachineFingerprint& machine,
                       std::chrono::milliseconds busy_timeout = kDefaultBusyTimeout);

  // Opens an existing gesim database for reading only (the reading commands: gesim report):
  // nothing is written or created — no machine row, no schema, no journal mode, no -wal or
  // -shm file — so a read-only file, one in a read-only folder and one on a read-only file
  // system all open (sqlite_connection.h, OpenMode::kReadOnly). machine_id() is 0 when this
  // machine has never stored anything there. The writing methods throw Error. Throws InputError
  // for a folder, a missing file, an empty database, a foreign or newer one.
  static Database OpenForReading(const std::string& path, const MachineFingerprint& machine,
                                 std::chrono::milliseconds busy_timeout = kDefaultBusyTimeout);

  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  ~Database();

  const std::string& path() const;
  int64_t machine_id() const;  // this machine's row
  // Machines other than this one that have runs or samples in the file.
  std::vector<MachineFingerprint> ForeignMachines() const;

  // Inserts the model (by hash) if new; returns its id. An empty `hash` is computed from `text`;
  // a hash that is not the text's is a bug (Error).
  int64_t StoreModel(const ModelRecord& model);

  bool HasRun(const RunKey& key) const;  // on this machine; always false for an empty sweep
  // One transaction: the run, its configuration, its group timings. A key already stored (same
  // machine, non-empty sweep) is not stored again: returns the existing id. A model not stored
  // yet gets a row with its hash and name and no text (StoreModel later fills the text in).
  int64_t InsertRun(const RunRecord& run);
  std::vector<RunRecord> Runs(const RunFilter& filter) const;  // with their group timings

  // Training samples of one job (a routine x scenario x parameter combination), keyed like a
  // run (by this machine and `job`); one transaction. A job already stored is not stored again.
  bool HasTrainingJob(const std::string& job) const;
  void InsertTrainingSamples(const std::string& job, const std::vector<TrainingSample>& samples);
  // This machine's samples, or every machine's (foreign ones included) when `all_machines`.
  std::vector<TrainingSample> TrainingSamples(bool all_machines = false) const;

 private:
  friend class ResultsReader;  // its read-only queries (results_reader.h) use the connection
  SqliteConnection& connection() const;

  struct Impl;
  explicit Database(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gesim::store

#endif  // GESIM_STORE_DATABASE_H_
