#include "gesim/store/results_reader.h"

#include <utility>

#include "gesim/store/sqlite_connection.h"

namespace gesim::store {

namespace {

constexpr const char* kFilter =
    " WHERE (?1 = 0 OR mo.name = ?2) AND (?3 = 0 OR coalesce(s.parameters, '') = ?4)";

void BindFilter(Query& query, const ResultsFilter& filter) {
  query.Bind(1, filter.model ? 1 : 0).Bind(2, filter.model.value_or(""));
  query.Bind(3, filter.scenario ? 1 : 0).Bind(4, filter.scenario.value_or(""));
}

// Every row `query` returns, each made by `read` from the query standing on it.
template <typename Row, typename Read>
std::vector<Row> AllRows(Query& query, Read read) {
  std::vector<Row> rows;
  while (query.Step()) rows.push_back(read(query));
  return rows;
}

}  // namespace

ResultsReader ResultsReader::Open(const std::string& path, const MachineFingerprint& machine) {
  return ResultsReader(Database::OpenForReading(path, machine));
}

std::vector<std::string> ResultsReader::Models() const {
  Query query(db_.connection(),
              "SELECT DISTINCT mo.name FROM runs r JOIN models mo ON mo.id = r.model_id "
              "ORDER BY 1");
  return AllRows<std::string>(query, [](const Query& q) { return q.Text(0); });
}

std::vector<std::string> ResultsReader::Scenarios() const {
  Query query(db_.connection(),
              "SELECT DISTINCT coalesce(s.parameters, '') FROM runs r "
              "LEFT JOIN scenarios s ON s.id = r.scenario_id ORDER BY 1");
  return AllRows<std::string>(query, [](const Query& q) { return q.Text(0); });
}

std::vector<RunRow> ResultsReader::Runs(const ResultsFilter& filter) const {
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
  Query query(db_.connection(), sql.c_str());
  BindFilter(query, filter);
  return AllRows<RunRow>(query, [](const Query& q) {
    RunRow r;
    r.id = q.Int64(0);
    r.model = q.Text(1);
    r.scenario = q.Text(2);
    r.configuration = q.Text(3);
    r.mode = q.Text(4);
    r.sweep = q.Text(5);
    r.repetition = q.Int(6);
    r.explicit_threads_used = q.Int(7);
    r.implicit_threads_used = q.Int(8);
    r.steps = q.Int(9);
    r.wall_seconds = q.Double(10);
    r.ok = q.Int(11) != 0;
    r.failure = q.Text(12);
    r.machine = q.Text(13);
    r.created = q.Text(14);
    return r;
  });
}

std::vector<ConfigurationRow> ResultsReader::Configurations(const ResultsFilter& filter) const {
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
  Query query(db_.connection(), sql.c_str());
  BindFilter(query, filter);
  return AllRows<ConfigurationRow>(query, [](const Query& q) {
    ConfigurationRow c;
    c.id = q.Int64(0);
    c.key = q.Text(1);
    c.explicit_threads = q.Int(2);
    c.implicit_threads = q.Int(3);
    c.backend = q.Text(4);
    c.gpus = q.Int(5);
    c.gpu_interface = q.Text(6);
    c.runs = q.Int(7);
    c.best_seconds = q.Double(8);
    c.mean_seconds = q.Double(9);
    c.worst_seconds = q.Double(10);
    return c;
  });
}

std::vector<GroupTimingRow> ResultsReader::GroupTimings(int64_t run_id) const {
  Query query(db_.connection(),
              "SELECT group_name, size, sparsity, backend, routine, calls, seconds "
              "FROM group_timings WHERE run_id = ?1 ORDER BY group_name, routine");
  query.Bind(1, run_id);
  return AllRows<GroupTimingRow>(query, [](const Query& q) {
    GroupTimingRow g;
    g.group = q.Text(0);
    g.size = q.Int(1);
    g.sparsity = q.Int(2);
    g.backend = q.Text(3);
    g.routine = q.Text(4);
    g.calls = static_cast<long>(q.Int64(5));
    g.seconds = q.Double(6);
    return g;
  });
}

std::vector<TrainingSampleRow> ResultsReader::TrainingSamples() const {
  Query query(db_.connection(),
              "SELECT m.hostname, j.job, s.routine, s.size, s.sparsity, s.pattern, "
              "s.backend, s.implicit_threads, s.concurrent, s.calls, s.seconds "
              "FROM training_samples s JOIN training_jobs j ON j.id = s.job_id "
              "JOIN machines m ON m.id = j.machine_id ORDER BY s.id");
  return AllRows<TrainingSampleRow>(query, [](const Query& q) {
    TrainingSampleRow t;
    t.machine = q.Text(0);
    t.job = q.Text(1);
    TrainingSample& s = t.sample;
    s.routine = q.Text(2);
    s.size = q.Int(3);
    s.sparsity = q.Int(4);
    s.pattern = q.Text(5);
    s.backend = q.Text(6);
    s.implicit_threads = q.Int(7);
    s.concurrent = q.Int(8);
    s.calls = q.Int(9);
    s.seconds = q.Double(10);
    return t;
  });
}

}  // namespace gesim::store
