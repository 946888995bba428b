#include "results_database.h"

#include <filesystem>
#include <set>
#include <utility>

#include "gesim/core/error.h"
#include "gesim/store/database.h"
#include "gesim/store/sqlite_connection.h"

namespace gesim::studio {

namespace {

// "GSIM", as store::Database writes it into the file header (docs/database.md).
constexpr int kApplicationId = 0x4753494d;

constexpr const char* kFilter =
    " WHERE (?1 = 0 OR mo.name = ?2) AND (?3 = 0 OR coalesce(s.parameters, '') = ?4)";

void BindFilter(store::Query& query, const ResultsFilter& filter) {
  query.Bind(1, filter.model ? 1 : 0).Bind(2, filter.model.value_or(""));
  query.Bind(3, filter.scenario ? 1 : 0).Bind(4, filter.scenario.value_or(""));
}

// The checks of store::Database::Open, read-only: a file that is not gesim's is left alone.
void CheckGesimFile(store::SqliteConnection& db) {
  const std::string& path = db.path();
  std::set<std::string> tables;
  {
    // The first read of the file: SQLITE_NOTADB here means it is not a database at all.
    store::Query query(db, "SELECT name FROM sqlite_master WHERE type = 'table'");
    while (query.Step()) tables.insert(query.Text(0));
  }
  int application = 0;
  {
    store::Query query(db, "PRAGMA application_id");
    if (query.Step()) application = query.Int(0);
  }
  if (application != kApplicationId || !tables.contains("schema_version") ||
      !tables.contains("runs")) {
    throw InputError(path +
                     " is not a gesim results database (no gesim schema in it): open the "
                     "database that gesim run or gesim tune wrote (--database FILE)");
  }
  store::Query version(db, "SELECT max(version) FROM schema_version");
  const int found = version.Step() && !version.IsNull(0) ? version.Int(0) : 0;
  if (found > store::kSchemaVersion) {
    throw InputError(path + " has database schema version " + std::to_string(found) +
                     ", written by a newer gesim; this build reads versions up to " +
                     std::to_string(store::kSchemaVersion) + ": upgrade gesim-studio");
  }
  if (found < 1) {
    throw InputError(path + " has no valid schema version: it is damaged; restore it from a copy");
  }
}

}  // namespace

ResultsDatabase ResultsDatabase::Open(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  // SqliteConnection would create a missing file: a browser must not.
  if (fs::is_directory(path, error)) {
    throw InputError(path + " is a folder: choose the database file in it (e.g. " + path +
                     "/results.db)");
  }
  if (!fs::is_regular_file(path, error)) {
    throw InputError(path + ": no such file; choose an existing gesim results database");
  }
  auto db = std::make_unique<store::SqliteConnection>(path, store::kDefaultBusyTimeout);
  db->Execute("PRAGMA query_only = 1", "opening the database for reading");
  CheckGesimFile(*db);
  return ResultsDatabase(std::move(db));
}

ResultsDatabase::ResultsDatabase(std::unique_ptr<store::SqliteConnection> db)
    : db_(std::move(db)) {}
ResultsDatabase::ResultsDatabase(ResultsDatabase&&) noexcept = default;
ResultsDatabase& ResultsDatabase::operator=(ResultsDatabase&&) noexcept = default;
ResultsDatabase::~ResultsDatabase() = default;

const std::string& ResultsDatabase::path() const { return db_->path(); }

std::vector<std::string> ResultsDatabase::Models() const {
  std::vector<std::string> names;
  store::Query query(*db_,
                     "SELECT DISTINCT mo.name FROM runs r JOIN models mo ON mo.id = r.model_id "
                     "ORDER BY 1");
  while (query.Step()) names.push_back(query.Text(0));
  return names;
}

std::vector<std::string> ResultsDatabase::Scenarios() const {
  std::vector<std::string> scenarios;
  store::Query query(*db_,
                     "SELECT DISTINCT coalesce(s.parameters, '') FROM runs r "
                     "LEFT JOIN scenarios s ON s.id = r.scenario_id ORDER BY 1");
  while (query.Step()) scenarios.push_back(query.Text(0));
  return scenarios;
}

std::vector<RunRow> ResultsDatabase::Runs(const ResultsFilter& filter) const {
  static const std::string sql =
      std::string(
          "SELECT r.id, mo.name, coalesce(s.parameters, ''), c.key, r.mode, r.sweep, "
          "r.repetition, r.explicit_threads_used, r.implicit_threads_used, r.steps, "
          "r.wall_seconds, r.ok, r.failure, m.hostname, r.created FROM runs r "
          "JOIN models mo ON mo.id = r.model_id "
          "JOIN configurations c ON c.id = r.configuration_id "
          "JOIN machines m ON m.id = r.machine_id "
          "LEFT JOIN scenarios s ON s.id = r.scenario_id") +
      kFilter + " ORDER BY r.id";
  store::Query query(*db_, sql.c_str());
  BindFilter(query, filter);
  std::vector<RunRow> runs;
  while (query.Step()) {
    RunRow r;
    r.id = query.Int64(0);
    r.model = query.Text(1);
    r.scenario = query.Text(2);
    r.configuration = query.Text(3);
    r.mode = query.Text(4);
    r.sweep = query.Text(5);
    r.repetition = query.Int(6);
    r.explicit_threads_used = query.Int(7);
    r.implicit_threads_used = query.Int(8);
    r.steps = query.Int(9);
    r.wall_seconds = query.Double(10);
    r.ok = query.Int(11) != 0;
    r.failure = query.Text(12);
    r.machine = query.Text(13);
    r.created = query.Text(14);
    runs.push_back(std::move(r));
  }
  return runs;
}

std::vector<ConfigurationRow> ResultsDatabase::Configurations(const ResultsFilter& filter) const {
  static const std::string sql =
      std::string(
          "SELECT c.id, c.key, c.explicit_threads, c.implicit_threads, c.backend, c.gpus, "
          "c.gpu_interface, "
          "count(CASE WHEN r.ok AND r.wall_seconds IS NOT NULL THEN 1 END), "
          "min(CASE WHEN r.ok THEN r.wall_seconds END), "
          "avg(CASE WHEN r.ok THEN r.wall_seconds END), "
          "max(CASE WHEN r.ok THEN r.wall_seconds END) FROM runs r "
          "JOIN models mo ON mo.id = r.model_id "
          "JOIN configurations c ON c.id = r.configuration_id "
          "LEFT JOIN scenarios s ON s.id = r.scenario_id") +
      kFilter + " GROUP BY c.id ORDER BY c.key";
  store::Query query(*db_, sql.c_str());
  BindFilter(query, filter);
  std::vector<ConfigurationRow> rows;
  while (query.Step()) {
    ConfigurationRow c;
    c.id = query.Int64(0);
    c.key = query.Text(1);
    c.explicit_threads = query.Int(2);
    c.implicit_threads = query.Int(3);
    c.backend = query.Text(4);
    c.gpus = query.Int(5);
    c.gpu_interface = query.Text(6);
    c.runs = query.Int(7);
    c.best_seconds = query.Double(8);
    c.mean_seconds = query.Double(9);
    c.worst_seconds = query.Double(10);
    rows.push_back(std::move(c));
  }
  return rows;
}

std::vector<GroupTimingRow> ResultsDatabase::GroupTimings(int64_t run_id) const {
  store::Query query(*db_,
                     "SELECT group_name, size, sparsity, backend, routine, calls, seconds "
                     "FROM group_timings WHERE run_id = ?1 ORDER BY group_name, routine");
  query.Bind(1, run_id);
  std::vector<GroupTimingRow> rows;
  while (query.Step()) {
    GroupTimingRow g;
    g.group = query.Text(0);
    g.size = query.Int(1);
    g.sparsity = query.Int(2);
    g.backend = query.Text(3);
    g.routine = query.Text(4);
    g.calls = static_cast<long>(query.Int64(5));
    g.seconds = query.Double(6);
    rows.push_back(std::move(g));
  }
  return rows;
}

std::vector<TrainingSampleRow> ResultsDatabase::TrainingSamples() const {
  store::Query query(*db_,
                     "SELECT m.hostname, j.job, s.routine, s.size, s.sparsity, s.pattern, "
                     "s.backend, s.implicit_threads, s.concurrent, s.calls, s.seconds "
                     "FROM training_samples s JOIN training_jobs j ON j.id = s.job_id "
                     "JOIN machines m ON m.id = j.machine_id ORDER BY s.id");
  std::vector<TrainingSampleRow> rows;
  while (query.Step()) {
    TrainingSampleRow t;
    t.machine = query.Text(0);
    t.job = query.Text(1);
    store::TrainingSample& s = t.sample;
    s.routine = query.Text(2);
    s.size = query.Int(3);
    s.sparsity = query.Int(4);
    s.pattern = query.Text(5);
    s.backend = query.Text(6);
    s.implicit_threads = query.Int(7);
    s.concurrent = query.Int(8);
    s.calls = query.Int(9);
    s.seconds = query.Double(10);
    rows.push_back(std::move(t));
  }
  return rows;
}

}  // namespace gesim::studio
