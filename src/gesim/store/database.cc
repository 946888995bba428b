#include "gesim/store/database.h"

#include <atomic>
#include <ctime>
#include <filesystem>
#include <set>
#include <utility>

#include "gesim/core/sha256.h"
#include "gesim/store/database_test_hook.h"
#include "gesim/store/sqlite_connection.h"

namespace gesim::store {

namespace {

// PRAGMA application_id: "GSIM" in the file header, so a gesim database is recognised as one even
// before its tables are read (and `file results.db` can tell).
constexpr int kApplicationId = 0x4753494d;

// Schema version 1 (docs/database.md describes every column). Runs are keyed for resuming by a
// partial unique index: a simple run (empty sweep) is never a duplicate of another.
constexpr const char* kSchema = R"sql(
CREATE TABLE schema_version (
  version INTEGER NOT NULL,
  created TEXT NOT NULL
);
CREATE TABLE machines (
  id INTEGER PRIMARY KEY,
  fingerprint TEXT NOT NULL UNIQUE,
  cpu_model TEXT NOT NULL,
  logical_cores INTEGER NOT NULL,
  gpus TEXT NOT NULL,
  libraries TEXT NOT NULL,
  hostname TEXT NOT NULL,
  first_seen TEXT NOT NULL
);
CREATE TABLE models (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  hash TEXT NOT NULL UNIQUE,
  text TEXT NOT NULL,
  synthetic INTEGER NOT NULL CHECK (synthetic IN (0, 1))
);
CREATE TABLE scenarios (
  id INTEGER PRIMARY KEY,
  parameters TEXT NOT NULL UNIQUE
);
CREATE TABLE configurations (
  id INTEGER PRIMARY KEY,
  key TEXT NOT NULL UNIQUE,
  explicit_threads INTEGER NOT NULL,
  implicit_threads INTEGER NOT NULL,
  backend TEXT NOT NULL,
  gpus INTEGER NOT NULL,
  gpu_interface TEXT NOT NULL
);
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  machine_id INTEGER NOT NULL REFERENCES machines (id),
  model_id INTEGER NOT NULL REFERENCES models (id),
  scenario_id INTEGER REFERENCES scenarios (id),
  configuration_id INTEGER NOT NULL REFERENCES configurations (id),
  mode TEXT NOT NULL,
  sweep TEXT NOT NULL,
  repetition INTEGER NOT NULL,
  explicit_threads_used INTEGER NOT NULL,
  implicit_threads_used INTEGER NOT NULL,
  steps INTEGER NOT NULL,
  wall_seconds REAL,
  ok INTEGER NOT NULL CHECK (ok IN (0, 1)),
  failure TEXT NOT NULL,
  predicted_seconds REAL,
  created TEXT NOT NULL
);
CREATE UNIQUE INDEX runs_resume_key
  ON runs (machine_id, model_id, mode, configuration_id, sweep, repetition) WHERE sweep <> '';
CREATE INDEX runs_by_model ON runs (model_id, machine_id);
CREATE TABLE group_timings (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  group_name TEXT NOT NULL,
  size INTEGER NOT NULL,
  sparsity INTEGER NOT NULL,
  backend TEXT NOT NULL,
  routine TEXT NOT NULL,
  seconds REAL NOT NULL,
  calls INTEGER NOT NULL
);
CREATE INDEX group_timings_by_run ON group_timings (run_id);
CREATE TABLE training_jobs (
  id INTEGER PRIMARY KEY,
  machine_id INTEGER NOT NULL REFERENCES machines (id),
  job TEXT NOT NULL,
  created TEXT NOT NULL,
  UNIQUE (machine_id, job)
);
CREATE TABLE training_samples (
  id INTEGER PRIMARY KEY,
  job_id INTEGER NOT NULL REFERENCES training_jobs (id) ON DELETE CASCADE,
  routine TEXT NOT NULL,
  size INTEGER NOT NULL,
  sparsity INTEGER NOT NULL,
  pattern TEXT NOT NULL,
  backend TEXT NOT NULL,
  implicit_threads INTEGER NOT NULL,
  concurrent INTEGER NOT NULL,
  seconds REAL NOT NULL,
  calls INTEGER NOT NULL
);
CREATE INDEX training_samples_by_job ON training_samples (job_id);
CREATE INDEX training_samples_by_routine ON training_samples (routine, backend);
)sql";

std::atomic<testing::BeforeCommitHook> before_commit_hook{nullptr};

void BeforeCommit(const char* transaction) {
  if (auto hook = before_commit_hook.load()) hook(transaction);
}

// UTC, ISO 8601, to the second: sorts as text.
std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// Messages that a plain SQLite error would word less helpfully, checked before opening.
void CheckLocation(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(path, error)) {
    throw InputError(path + " is a folder: give the database a file name (e.g. " + path +
                     "/results.db)");
  }
  const fs::path folder = fs::absolute(path, error).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, error)) {
    throw InputError(path + ": the folder " + folder.string() +
                     " does not exist; create it or choose another database file");
  }
}

enum class FileKind { kEmpty, kGesim, kOther };

// What the file holds, read without writing (a foreign database must be left as it is).
FileKind Classify(SqliteConnection& db) {
  // The first read of the file: SQLITE_NOTADB here means it is not a database at all.
  Query tables(db, "SELECT name FROM sqlite_master WHERE type = 'table'");
  std::set<std::string> names;
  while (tables.Step()) names.insert(tables.Text(0));
  if (names.empty()) return FileKind::kEmpty;
  Query application(db, "PRAGMA application_id");
  application.Step();
  if (application.Int(0) != kApplicationId || !names.contains("schema_version")) {
    return FileKind::kOther;
  }
  return FileKind::kGesim;
}

void CheckVersion(SqliteConnection& db) {
  Query version(db, "SELECT max(version) FROM schema_version");
  const int found = version.Step() && !version.IsNull(0) ? version.Int(0) : 0;
  if (found > kSchemaVersion) {
    throw InputError(db.path() + " has database schema version " + std::to_string(found) +
                     ", written by a newer gesim; this build knows versions up to " +
                     std::to_string(kSchemaVersion) +
                     ": upgrade gesim or choose another database file");
  }
  if (found < 1) {
    throw InputError(db.path() + " has no valid schema version (found " + std::to_string(found) +
                     "): it is damaged; move it away or choose another database file");
  }
  // found < kSchemaVersion: the migrations from older versions go here once there are some.
}

void CreateSchema(SqliteConnection& db) {
  Transaction transaction(db);
  // Another process may have created it since Classify: the write lock makes this check final.
  if (Classify(db) == FileKind::kEmpty) {
    db.Execute(kSchema, "creating the schema");
    db.Execute(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(),
               "marking the file as a gesim database");
    Query(db, "INSERT INTO schema_version (version, created) VALUES (?1, ?2)")
        .Bind(1, kSchemaVersion)
        .Bind(2, NowUtc())
        .Run();
  }
  transaction.Commit();
}

MachineFingerprint ReadMachine(const Query& row, int first) {
  MachineFingerprint machine;
  machine.cpu_model = row.Text(first);
  machine.logical_cores = row.Int(first + 1);
  machine.gpus = row.Text(first + 2);
  machine.libraries = row.Text(first + 3);
  machine.hostname = row.Text(first + 4);
  return machine;
}

}  // namespace

namespace testing {
void SetBeforeCommitHook(BeforeCommitHook hook) { before_commit_hook.store(hook); }
}  // namespace testing

std::string MachineFingerprint::Key() const {
  // One field a line, so that no two different descriptions give the same text to hash.
  return Sha256Hex("cpu=" + cpu_model + "\ncores=" + std::to_string(logical_cores) +
                   "\ngpus=" + gpus + "\nlibraries=" + libraries + "\n");
}

struct Database::Impl {
  SqliteConnection db;
  int64_t machine_id = 0;
  bool for_reading = false;  // OpenForReading: every write is refused before SQLite sees it

  Impl(const std::string& path, std::chrono::milliseconds busy_timeout,
       OpenMode mode = OpenMode::kReadWrite)
      : db(path, busy_timeout, mode), for_reading(mode == OpenMode::kReadOnly) {}

  // A write through a database opened for reading is the caller's bug, not the file's fault.
  void RequireWritable(const char* what) const {
    if (for_reading) {
      throw Error(db.path() + ": " + what + " on a database opened for reading (a bug)");
    }
  }

  // This machine's row, or 0 when it has none (nothing in the file is this machine's).
  int64_t FindMachine(const MachineFingerprint& machine) {
    Query found(db, "SELECT id FROM machines WHERE fingerprint = ?1");
    found.Bind(1, machine.Key());
    return found.Step() ? found.Int64(0) : 0;
  }

  // The ids of the model, configuration and scenario rows, inserted when missing. Inside the
  // caller's transaction.
  int64_t ModelId(const std::string& hash, const std::string& name) {
    {
      Query found(db, "SELECT id FROM models WHERE hash = ?1");
      found.Bind(1, hash);
      if (found.Step()) return found.Int64(0);
    }
    Query(db, "INSERT INTO models (name, hash, text, synthetic) VALUES (?1, ?2, '', 0)")
        .Bind(1, name)
        .Bind(2, hash)
        .Run();
    return db.last_insert_id();
  }

  int64_t ConfigurationId(const RunRecord& run) {
    {
      Query found(db, "SELECT id FROM configurations WHERE key = ?1");
      found.Bind(1, run.key.configuration);
      if (found.Step()) return found.Int64(0);
    }
    Query(db,
          "INSERT INTO configurations (key, explicit_threads, implicit_threads, backend, gpus, "
          "gpu_interface) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
        .Bind(1, run.key.configuration)
        .Bind(2, run.explicit_threads)
        .Bind(3, run.implicit_threads)
        .Bind(4, run.backend)
        .Bind(5, run.gpus)
        .Bind(6, run.gpu_interface)
        .Run();
    return db.last_insert_id();
  }

  int64_t ScenarioId(const std::string& parameters) {
    {
      Query found(db, "SELECT id FROM scenarios WHERE parameters = ?1");
      found.Bind(1, parameters);
      if (found.Step()) return found.Int64(0);
    }
    Query(db, "INSERT INTO scenarios (parameters) VALUES (?1)").Bind(1, parameters).Run();
    return db.last_insert_id();
  }

  void RecordMachine(const MachineFingerprint& machine) {
    // Reading first: opening a known machine's database takes no write lock.
    machine_id = FindMachine(machine);
    if (machine_id != 0) return;
    Transaction transaction(db);
    machine_id = FindMachine(machine);
    if (machine_id == 0) {
      Query(db,
            "INSERT INTO machines (fingerprint, cpu_model, logical_cores, gpus, libraries, "
            "hostname, first_seen) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
          .Bind(1, machine.Key())
          .Bind(2, machine.cpu_model)
          .Bind(3, machine.logical_cores)
          .Bind(4, machine.gpus)
          .Bind(5, machine.libraries)
          .Bind(6, machine.hostname)
          .Bind(7, NowUtc())
          .Run();
      machine_id = db.last_insert_id();
    }
    transaction.Commit();
  }
};

Database Database::Open(const std::string& path, const MachineFingerprint& machine,
                        std::chrono::milliseconds busy_timeout) {
  CheckLocation(path);
  auto impl = std::make_unique<Impl>(path, busy_timeout);
  SqliteConnection& db = impl->db;
  if (db.read_only()) {
    throw InputError(path +
                     " is read-only: gesim records every run in it; make it writable or "
                     "choose another database file");
  }
  const FileKind kind = Classify(db);
  if (kind == FileKind::kOther) {
    throw InputError(path +
                     " is a SQLite database but not a gesim results database: move it "
                     "away or choose another database file");
  }
  if (kind == FileKind::kGesim) CheckVersion(db);
  {
    // WAL: readers never block the writer and a commit is one append; NORMAL synchronisation is
    // safe in WAL mode (a power cut may lose the last commits, never corrupt the file).
    // journal_mode is stored in the file; a file system without shared memory keeps its
    // rollback journal, which is just as atomic.
    Query journal(db, "PRAGMA journal_mode = WAL");
    journal.Step();
  }
  db.Execute("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON",
             "setting the connection options");
  if (kind == FileKind::kEmpty) CreateSchema(db);
  CheckVersion(db);
  impl->RecordMachine(machine);
  return Database(std::move(impl));
}

Database Database::OpenForReading(const std::string& path, const MachineFingerprint& machine,
                                  std::chrono::milliseconds busy_timeout) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(path, error)) {
    throw InputError(path + " is a folder, not a database: give the database file in it (e.g. " +
                     path + "/gesim.db)");
  }
  // Reading must not create an empty database where there was none.
  if (!fs::exists(path, error)) {
    throw InputError(path + ": no such database (the modes of 'gesim run' create it)");
  }
  if (!fs::is_regular_file(path, error)) {
    throw InputError(path + " is not a regular file: give the database file");
  }
  auto impl = std::make_unique<Impl>(path, busy_timeout, OpenMode::kReadOnly);
  SqliteConnection& db = impl->db;
  const FileKind kind = Classify(db);
  if (kind == FileKind::kEmpty) {
    throw InputError(path + " is an empty database: no gesim run has stored anything in it yet");
  }
  if (kind == FileKind::kOther) {
    throw InputError(path +
                     " is a SQLite database but not a gesim results database: choose the "
                     "database that a normal, training or autotuning run wrote");
  }
  CheckVersion(db);
  impl->machine_id = impl->FindMachine(machine);
  return Database(std::move(impl));
}

Database::Database(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Database::Database(Database&&) noexcept = default;
Database& Database::operator=(Database&&) noexcept = default;
Database::~Database() = default;

const std::string& Database::path() const { return impl_->db.path(); }

int64_t Database::machine_id() const { return impl_->machine_id; }

SqliteConnection& Database::connection() const { return impl_->db; }

std::vector<MachineFingerprint> Database::ForeignMachines() const {
  Query query(impl_->db,
              "SELECT cpu_model, logical_cores, gpus, libraries, hostname FROM machines m "
              "WHERE m.id <> ?1 AND (EXISTS (SELECT 1 FROM runs WHERE machine_id = m.id) OR "
              "EXISTS (SELECT 1 FROM training_jobs WHERE machine_id = m.id)) ORDER BY m.id");
  query.Bind(1, impl_->machine_id);
  std::vector<MachineFingerprint> machines;
  while (query.Step()) machines.push_back(ReadMachine(query, 0));
  return machines;
}

int64_t Database::StoreModel(const ModelRecord& model) {
  impl_->RequireWritable("storing a model");
  const std::string hash = model.hash.empty() ? Sha256Hex(model.text) : model.hash;
  if (!model.text.empty() && hash != Sha256Hex(model.text)) {
    throw Error("model " + model.name + ": hash " + hash +
                " is not the SHA-256 of its text (a bug in the caller)");
  }
  SqliteConnection& db = impl_->db;
  Transaction transaction(db);
  int64_t id = 0;
  bool has_text = false;
  {
    Query found(db, "SELECT id, text <> '' FROM models WHERE hash = ?1");
    found.Bind(1, hash);
    if (found.Step()) {
      id = found.Int64(0);
      has_text = found.Int(1) != 0;
    }
  }
  if (id == 0) {
    Query(db, "INSERT INTO models (name, hash, text, synthetic) VALUES (?1, ?2, ?3, ?4)")
        .Bind(1, model.name)
        .Bind(2, hash)
        .Bind(3, model.text)
        .Bind(4, model.synthetic ? 1 : 0)
        .Run();
    id = db.last_insert_id();
  } else if (!has_text && !model.text.empty()) {
    // The row InsertRun made for a model it had not seen: complete it.
    Query(db, "UPDATE models SET name = ?1, text = ?2, synthetic = ?3 WHERE id = ?4")
        .Bind(1, model.name)
        .Bind(2, model.text)
        .Bind(3, model.synthetic ? 1 : 0)
        .Bind(4, id)
        .Run();
  }
  transaction.Commit();
  return id;
}

bool Database::HasRun(const RunKey& key) const {
  if (key.sweep.empty()) return false;
  Query query(impl_->db,
              "SELECT 1 FROM runs r JOIN models m ON m.id = r.model_id "
              "JOIN configurations c ON c.id = r.configuration_id "
              "WHERE r.machine_id = ?1 AND m.hash = ?2 AND r.mode = ?3 AND c.key = ?4 "
              "AND r.sweep = ?5 AND r.repetition = ?6");
  query.Bind(1, impl_->machine_id)
      .Bind(2, key.model_hash)
      .Bind(3, key.mode)
      .Bind(4, key.configuration)
      .Bind(5, key.sweep)
      .Bind(6, key.repetition);
  return query.Step();
}

int64_t Database::InsertRun(const RunRecord& run) {
  impl_->RequireWritable("storing a run");
  if (run.key.model_hash.empty()) {
    throw Error("InsertRun: the run of model " + run.model_name + " has no model hash (a bug)");
  }
  Impl& impl = *impl_;
  SqliteConnection& db = impl.db;
  // The write lock is held from here: HasRun's answer cannot change under this check.
  Transaction transaction(db);
  const int64_t model_id = impl.ModelId(run.key.model_hash, run.model_name);
  const int64_t configuration_id = impl.ConfigurationId(run);
  if (!run.key.sweep.empty()) {
    Query existing(db,
                   "SELECT id FROM runs WHERE machine_id = ?1 AND model_id = ?2 AND mode = ?3 "
                   "AND configuration_id = ?4 AND sweep = ?5 AND repetition = ?6");
    existing.Bind(1, impl.machine_id)
        .Bind(2, model_id)
        .Bind(3, run.key.mode)
        .Bind(4, configuration_id)
        .Bind(5, run.key.sweep)
        .Bind(6, run.key.repetition);
    if (existing.Step()) return existing.Int64(0);  // nothing written: the rollback is empty
  }
  Query insert(db,
               "INSERT INTO runs (machine_id, model_id, scenario_id, configuration_id, mode, "
               "sweep, repetition, explicit_threads_used, implicit_threads_used, steps, "
               "wall_seconds, ok, failure, predicted_seconds, created) "
               "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)");
  insert.Bind(1, impl.machine_id).Bind(2, model_id);
  if (run.scenario.empty()) {
    insert.BindNull(3);
  } else {
    insert.Bind(3, impl.ScenarioId(run.scenario));
  }
  insert.Bind(4, configuration_id)
      .Bind(5, run.key.mode)
      .Bind(6, run.key.sweep)
      .Bind(7, run.key.repetition)
      .Bind(8, run.explicit_threads_used)
      .Bind(9, run.implicit_threads_used)
      .Bind(10, run.steps)
      .Bind(11, run.wall_seconds)
      .Bind(12, run.ok ? 1 : 0)
      .Bind(13, run.failure)
      .Bind(14, run.predicted_seconds)
      .Bind(15, NowUtc());
  insert.Run();
  const int64_t run_id = db.last_insert_id();
  for (const GroupTimingRecord& group : run.groups) {
    Query(db,
          "INSERT INTO group_timings (run_id, group_name, size, sparsity, backend, routine, "
          "seconds, calls) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)")
        .Bind(1, run_id)
        .Bind(2, group.group)
        .Bind(3, group.size)
        .Bind(4, group.sparsity)
        .Bind(5, group.backend)
        .Bind(6, group.routine)
        .Bind(7, group.seconds)
        .Bind(8, int64_t{group.calls})
        .Run();
  }
  BeforeCommit("run");
  transaction.Commit();
  return run_id;
}

std::vector<RunRecord> Database::Runs(const RunFilter& filter) const {
  SqliteConnection& db = impl_->db;
  std::vector<RunRecord> runs;
  {
    Query query(db,
                "SELECT r.id, m.hash, r.mode, c.key, r.repetition, r.sweep, m.name, "
                "COALESCE(s.parameters, ''), c.explicit_threads, c.implicit_threads, "
                "r.explicit_threads_used, r.implicit_threads_used, c.backend, c.gpus, "
                "c.gpu_interface, r.steps, r.wall_seconds, r.ok, r.failure, "
                "r.predicted_seconds, r.created, r.machine_id "
                "FROM runs r JOIN models m ON m.id = r.model_id "
                "JOIN configurations c ON c.id = r.configuration_id "
                "LEFT JOIN scenarios s ON s.id = r.scenario_id "
                "WHERE (?1 IS NULL OR m.hash = ?1) AND (?2 IS NULL OR r.mode = ?2) "
                "AND (?3 IS NULL OR r.sweep = ?3) AND (?4 IS NULL OR r.machine_id = ?4) "
                "ORDER BY r.id");
    if (filter.model_hash) query.Bind(1, *filter.model_hash);
    if (filter.mode) query.Bind(2, *filter.mode);
    if (filter.sweep) query.Bind(3, *filter.sweep);
    if (filter.this_machine_only) query.Bind(4, impl_->machine_id);
    while (query.Step()) {
      RunRecord& run = runs.emplace_back();
      run.id = query.Int64(0);
      run.key.model_hash = query.Text(1);
      run.key.mode = query.Text(2);
      run.key.configuration = query.Text(3);
      run.key.repetition = query.Int(4);
      run.key.sweep = query.Text(5);
      run.model_name = query.Text(6);
      run.scenario = query.Text(7);
      run.explicit_threads = query.Int(8);
      run.implicit_threads = query.Int(9);
      run.explicit_threads_used = query.Int(10);
      run.implicit_threads_used = query.Int(11);
      run.backend = query.Text(12);
      run.gpus = query.Int(13);
      run.gpu_interface = query.Text(14);
      run.steps = query.Int(15);
      run.wall_seconds = query.Double(16);
      run.ok = query.Int(17) != 0;
      run.failure = query.Text(18);
      run.predicted_seconds = query.Double(19);
      run.created = query.Text(20);
      run.machine_id = query.Int64(21);
    }
  }
  for (RunRecord& run : runs) {
    Query groups(db,
                 "SELECT group_name, size, sparsity, backend, routine, seconds, calls "
                 "FROM group_timings WHERE run_id = ?1 ORDER BY id");
    groups.Bind(1, run.id);
    while (groups.Step()) {
      GroupTimingRecord& group = run.groups.emplace_back();
      group.group = groups.Text(0);
      group.size = groups.Int(1);
      group.sparsity = groups.Int(2);
      group.backend = groups.Text(3);
      group.routine = groups.Text(4);
      group.seconds = groups.Double(5);
      group.calls = static_cast<long>(groups.Int64(6));
    }
  }
  return runs;
}

bool Database::HasTrainingJob(const std::string& job) const {
  Query query(impl_->db, "SELECT 1 FROM training_jobs WHERE machine_id = ?1 AND job = ?2");
  query.Bind(1, impl_->machine_id).Bind(2, job);
  return query.Step();
}

void Database::InsertTrainingSamples(const std::string& job,
                                     const std::vector<TrainingSample>& samples) {
  impl_->RequireWritable("storing training samples");
  SqliteConnection& db = impl_->db;
  Transaction transaction(db);
  {
    Query existing(db, "SELECT 1 FROM training_jobs WHERE machine_id = ?1 AND job = ?2");
    existing.Bind(1, impl_->machine_id).Bind(2, job);
    if (existing.Step()) return;  // stored by an earlier, interrupted run of the training
  }
  Query(db, "INSERT INTO training_jobs (machine_id, job, created) VALUES (?1, ?2, ?3)")
      .Bind(1, impl_->machine_id)
      .Bind(2, job)
      .Bind(3, NowUtc())
      .Run();
  const int64_t job_id = db.last_insert_id();
  for (const TrainingSample& sample : samples) {
    Query(db,
          "INSERT INTO training_samples (job_id, routine, size, sparsity, pattern, backend, "
          "implicit_threads, concurrent, seconds, calls) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)")
        .Bind(1, job_id)
        .Bind(2, sample.routine)
        .Bind(3, sample.size)
        .Bind(4, sample.sparsity)
        .Bind(5, sample.pattern)
        .Bind(6, sample.backend)
        .Bind(7, sample.implicit_threads)
        .Bind(8, sample.concurrent)
        .Bind(9, sample.seconds)
        .Bind(10, sample.calls)
        .Run();
  }
  BeforeCommit("training");
  transaction.Commit();
}

std::vector<TrainingSample> Database::TrainingSamples(bool all_machines) const {
  Query query(impl_->db,
              "SELECT s.routine, s.size, s.sparsity, s.pattern, s.backend, s.implicit_threads, "
              "s.concurrent, s.seconds, s.calls, j.machine_id "
              "FROM training_samples s JOIN training_jobs j ON j.id = s.job_id "
              "WHERE ?1 IS NULL OR j.machine_id = ?1 ORDER BY s.id");
  if (!all_machines) query.Bind(1, impl_->machine_id);
  std::vector<TrainingSample> samples;
  while (query.Step()) {
    TrainingSample& sample = samples.emplace_back();
    sample.routine = query.Text(0);
    sample.size = query.Int(1);
    sample.sparsity = query.Int(2);
    sample.pattern = query.Text(3);
    sample.backend = query.Text(4);
    sample.implicit_threads = query.Int(5);
    sample.concurrent = query.Int(6);
    sample.seconds = query.Double(7);
    sample.calls = query.Int(8);
    sample.machine_id = query.Int64(9);
  }
  return samples;
}

}  // namespace gesim::store
