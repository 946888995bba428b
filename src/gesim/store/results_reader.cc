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

}  // namespace

ResultsReader ResultsReader::Open(const std::string& path, const MachineFingerprint& machine) {
  return ResultsReader(Database::OpenForReading(path, machine));
}

std::vector<std::string> ResultsReader::Models() const {
  std::vector<std::string> names;
  Query query(db_.connection(),
              "SELECT DISTINCT mo.name FROM runs r JOIN models mo ON mo.id = r.model_id "
              "ORDER BY 1");
  while (query.Step()) names.push_back(query.Text(0));
  return names;
}

std::vector<std::string> ResultsReader::Scenarios() const {
  std::vector<std::string> scenarios;
  Query query(db_.connection(),
              "SELECT DISTINCT coalesce(s.parameters, '') FROM runs r "
              "LEFT JOIN scenarios s ON s.id = r.scenario_id ORDER BY 1");
  while (query.Step()) scenarios.push_back(query.Text(0));
  return scenarios;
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

std::vector<GroupTimingRow> ResultsReader::GroupTimings(int64_t run_id) const {
  Query query(db_.connection(),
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

std::vector<TrainingSampleRow> ResultsReader::TrainingSamples() const {
  Query query(db_.connection(),
              "SELECT m.hostname, j.job, s.routine, s.size, s.sparsity, s.pattern, "
              "s.backend, s.implicit_threads, s.concurrent, s.calls, s.seconds "
              "FROM training_samples s JOIN training_jobs j ON j.id = s.job_id "
              "JOIN machines m ON m.id = j.machine_id ORDER BY s.id");
  std::vector<TrainingSampleRow> rows;
  while (query.Step()) {
    TrainingSampleRow t;
    t.machine = query.Text(0);
    t.job = query.Text(1);
    TrainingSample& s = t.sample;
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

}  // namespace gesim::store
