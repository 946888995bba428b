#include "gesim/tuning/report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "gesim/exec/configuration.h"

namespace gesim::tuning {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Micro(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, seconds >= 1e-3 ? "%.0f" : "%.2f", seconds * 1e6);
  return buf;
}

std::string ShortHash(const std::string& hash) { return hash.substr(0, 12); }

// Runs grouped by what makes their times comparable: the machine, the model (hash) and the
// steps.
using ModelKey =
    std::tuple<int64_t, std::string, std::string, std::string, int>;  // machine,
                                                                      // name, hash, scenario, steps
ModelKey KeyOf(const store::RunRecord& r) {
  return {r.machine_id, r.model_name, r.key.model_hash, r.scenario, r.steps};
}

// Records of several machines (--all-machines) are never compared with each other: each row
// then says whose it is, in a first column "machine" (the database's machine id).
template <typename Record>
bool SeveralMachines(const std::vector<Record>& records) {
  for (const auto& r : records) {
    if (r.machine_id != records.front().machine_id) return true;
  }
  return false;
}

void AddMachineColumn(Table* t, const std::vector<int64_t>& row_machines) {
  t->columns.insert(t->columns.begin(), "machine");
  for (std::size_t i = 0; i < t->rows.size(); ++i) {
    t->rows[i].insert(t->rows[i].begin(), std::to_string(row_machines[i]));
  }
}

// The lowest time of each configuration among `runs` (ok ones).
struct ConfigurationTimes {
  std::string label;
  std::vector<double> seconds;
  double lowest() const { return *std::min_element(seconds.begin(), seconds.end()); }
};

std::map<std::string, ConfigurationTimes> ByConfiguration(
    const std::vector<const store::RunRecord*>& runs) {
  std::map<std::string, ConfigurationTimes> out;
  for (const auto* r : runs) {
    auto& c = out[r->key.configuration];
    c.label = ConfigurationLabel(*r);
    c.seconds.push_back(r->wall_seconds);
  }
  return out;
}

}  // namespace

std::string ConfigurationLabel(const store::RunRecord& run) {
  exec::Configuration c;
  c.explicit_threads = run.explicit_threads;
  c.implicit_threads = run.implicit_threads;
  c.backend = run.backend;
  c.gpus = run.gpus;
  exec::ParseGpuInterface(run.gpu_interface, &c.gpu_interface);
  return c.Label();
}

std::vector<store::RunRecord> RunsOfModel(const std::vector<store::RunRecord>& runs,
                                          const std::string& model) {
  if (model.empty()) return runs;
  const bool hex =
      model.size() >= 6 && model.find_first_not_of("0123456789abcdef") == std::string::npos;
  std::vector<store::RunRecord> out;
  for (const auto& r : runs) {
    if (r.model_name == model || (hex && r.key.model_hash.rfind(model, 0) == 0)) {
      out.push_back(r);
    }
  }
  return out;
}

Table BestBackendTable(const std::vector<store::TrainingSample>& samples) {
  Table t;
  t.name = "table2";
  t.title = "Table 2: best backend per size and sparsity (factorisation + solve, per call)";
  t.columns = {"threads", "size",   "sparsity",  "pattern", "best",
               "best_us", "second", "second_us", "compared"};
  // (machine, I, pattern, size, sparsity) -> backend -> routine -> times
  using Point = std::tuple<int64_t, int, std::string, int, int>;
  std::map<Point, std::map<std::string, std::map<std::string, std::vector<double>>>> by_point;
  int most_threads = 1;
  for (const auto& s : samples) {
    if (s.concurrent != 1 || (s.routine != "factorisation" && s.routine != "solve")) continue;
    by_point[{s.machine_id, s.implicit_threads, s.pattern, s.size, s.sparsity}][s.backend]
            [s.routine]
                .push_back(s.seconds);
    most_threads = std::max(most_threads, s.implicit_threads);
  }
  std::vector<int64_t> row_machines;
  for (const auto& [point, backends] : by_point) {
    const auto& [machine, threads, pattern, size, sparsity] = point;
    if (threads != 1 && threads != most_threads) continue;
    std::vector<std::pair<double, std::string>> ranked;
    for (const auto& [backend, routines] : backends) {
      if (!routines.count("factorisation") || !routines.count("solve")) continue;
      ranked.emplace_back(Median(routines.at("factorisation")) + Median(routines.at("solve")),
                          backend);
    }
    if (ranked.empty()) continue;
    std::sort(ranked.begin(), ranked.end());
    t.rows.push_back(
        {std::to_string(threads), std::to_string(size), std::to_string(sparsity), pattern,
         ranked[0].second, Micro(ranked[0].first), ranked.size() > 1 ? ranked[1].second : "",
         ranked.size() > 1 ? Micro(ranked[1].first) : "", std::to_string(ranked.size())});
    row_machines.push_back(machine);
  }
  if (SeveralMachines(samples)) AddMachineColumn(&t, row_machines);
  if (t.rows.empty()) {
    t.notes.push_back(
        "no factorisation and solve training samples on this machine: run a model in training "
        "mode first");
  } else {
    t.notes.push_back(
        "threads: implicit threads per call (1 and the most trained); one call "
        "at a time (concurrency 1); times are medians of the samples, in µs; "
        "compared: backends with both routines trained at that point. Samples of "
        "pattern 'mechanism' are per time step (all Newton iterations).");
  }
  return t;
}

Table LowestTimeTable(const std::vector<store::RunRecord>& runs) {
  Table t;
  t.name = "table3";
  t.title = "Table 3: lowest time per configuration";
  t.columns = {"model", "hash",     "scenario", "steps", "configuration",
               "runs",  "lowest_s", "median_s", "rank"};
  std::map<ModelKey, std::vector<const store::RunRecord*>> by_model;
  for (const auto& r : runs) {
    if (r.ok) by_model[KeyOf(r)].push_back(&r);
  }
  std::vector<int64_t> row_machines;
  for (const auto& [key, model_runs] : by_model) {
    const auto& [machine, name, hash, scenario, steps] = key;
    const auto configurations = ByConfiguration(model_runs);
    std::vector<const ConfigurationTimes*> ranked;
    for (const auto& [k, c] : configurations) ranked.push_back(&c);
    std::sort(ranked.begin(), ranked.end(),
              [](const auto* a, const auto* b) { return a->lowest() < b->lowest(); });
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      t.rows.push_back({name, ShortHash(hash), scenario, std::to_string(steps), ranked[i]->label,
                        std::to_string(ranked[i]->seconds.size()),
                        FormatSeconds(ranked[i]->lowest()),
                        FormatSeconds(Median(ranked[i]->seconds)), std::to_string(i + 1)});
      row_machines.push_back(machine);
    }
  }
  if (SeveralMachines(runs)) AddMachineColumn(&t, row_machines);
  if (t.rows.empty()) {
    t.notes.push_back("no successful runs on this machine: run a model in normal mode");
  } else {
    t.notes.push_back(
        "seconds of the time-step loop, every mode's runs; rank 1 is the fastest "
        "configuration of its model");
  }
  return t;
}

Table AutotunedTable(const std::vector<store::RunRecord>& runs) {
  Table t;
  t.name = "table5";
  t.title = "Table 5: autotuned configuration against the measured optimum (normal mode)";
  t.columns = {"model",     "hash",    "steps",     "autotuned",     "predicted_s", "measured_s",
               "error_pct", "optimum", "optimum_s", "deviation_pct", "hit"};
  std::map<ModelKey, const store::RunRecord*> autotuned;
  std::map<ModelKey, std::vector<const store::RunRecord*>> normal;
  for (const auto& r : runs) {
    if (!r.ok) continue;
    if (r.key.mode == "autotuning") {
      const store::RunRecord*& latest = autotuned[KeyOf(r)];
      if (latest == nullptr || r.id > latest->id) latest = &r;
    } else if (r.key.mode == "normal") {
      normal[KeyOf(r)].push_back(&r);
    }
  }
  std::vector<int64_t> row_machines;
  for (const auto& [key, a] : autotuned) {
    const auto& [machine, name, hash, scenario, steps] = key;
    std::string optimum, optimum_s, deviation, hit;
    const auto it = normal.find(key);
    if (it != normal.end()) {
      const auto configurations = ByConfiguration(it->second);
      const ConfigurationTimes* best = nullptr;
      std::string best_key;
      for (const auto& [k, c] : configurations) {
        if (best == nullptr || c.lowest() < best->lowest()) {
          best = &c;
          best_key = k;
        }
      }
      optimum = best->label;
      optimum_s = FormatSeconds(best->lowest());
      deviation = FormatPercent(100.0 * (a->wall_seconds - best->lowest()) / best->lowest());
      hit = best_key == a->key.configuration ? "yes" : "no";
    }
    const double error = 100.0 * (a->predicted_seconds - a->wall_seconds) / a->wall_seconds;
    t.rows.push_back({name, ShortHash(hash), std::to_string(steps), ConfigurationLabel(*a),
                      FormatSeconds(a->predicted_seconds), FormatSeconds(a->wall_seconds),
                      FormatPercent(error), optimum, optimum_s, deviation, hit});
    row_machines.push_back(machine);
  }
  if (SeveralMachines(runs)) AddMachineColumn(&t, row_machines);
  if (t.rows.empty()) {
    t.notes.push_back(
        "no autotuned runs on this machine: run a model in autotuning mode (after training "
        "mode)");
  } else {
    t.notes.push_back(
        "error_pct: (predicted - measured) / measured; deviation_pct: (autotuned "
        "measured - optimum) / optimum, the optimum being the lowest time of any "
        "configuration in the normal-mode runs of the same model and steps; hit: "
        "the autotuner chose the optimum's configuration");
  }
  return t;
}

}  // namespace gesim::tuning
