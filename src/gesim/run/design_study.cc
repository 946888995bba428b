#include "gesim/run/design_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/core/version.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/linalg/auto_solver.h"
#include "gesim/output/column_extremes.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/run/run.h"
#include "gesim/run/settings_override.h"
#include "gesim/run/simple_run.h"
#include "gesim/tuning/runnable_model.h"

namespace gesim::run {

namespace {

namespace fs = std::filesystem;

std::string FirstError(const Diagnostics& diagnostics, const std::string& file,
                       std::string* element) {
  for (const Diagnostic& d : diagnostics) {
    if (d.severity != Diagnostic::Severity::kError) continue;
    *element = d.element;
    return d.Format(file);
  }
  return "incoherent model";
}

void RemoveFolder(const std::string& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);  // best effort: a leftover folder costs space, not correctness
}

void MakeFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir + ": cannot create the study's folder: " +
                     (ec ? ec.message() : std::string("a file of that name exists")) +
                     "; choose another results folder");
  }
}

nlohmann::ordered_json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

// maxIterations takes whole numbers: a variation that gives any other value would fail every
// such variant at run time, so it is refused before any runs. A Latin hypercube draws values
// anywhere in FROM..TO.
void RequireWholeValues(const Variation& v, Design design) {
  const auto refuse = [&](const std::string& why) {
    throw ArgumentError("variation '" + v.name + "': " + v.name + " takes whole numbers; " + why,
                        "variation");
  };
  if (design == Design::kLatinHypercube) {
    refuse("a Latin hypercube draws any value in FROM..TO (use a grid whose values are whole)");
  }
  if (v.count < 1) return;  // GridPoints refuses it
  for (const std::vector<double>& point : GridPoints({v})) {
    if (point[0] != std::floor(point[0])) {
      refuse("the grid " + Number(v.from) + ":" + Number(v.to) + ":" + std::to_string(v.count) +
             " gives " + Number(point[0]));
    }
  }
}

}  // namespace

OutputLimit ParseOutputLimit(const std::string& text) {
  const auto refuse = [&](const std::string& why) {
    throw ArgumentError("limit '" + text + "': " + why, "limit");
  };
  const std::size_t eq = text.find('=');
  const std::size_t colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos) {
    refuse("needs OUTPUT=MIN:MAX (e.g. leg1_length=0.8:1.5)");
  }
  OutputLimit limit;
  limit.output = text.substr(0, eq);
  if (limit.output.empty()) refuse("names no output before '='");
  const std::string lo = text.substr(eq + 1, colon - eq - 1), hi = text.substr(colon + 1);
  if (!ParseNumber(lo, &limit.min)) refuse("MIN '" + lo + "' is not a number");
  if (!ParseNumber(hi, &limit.max)) refuse("MAX '" + hi + "' is not a number");
  if (limit.min > limit.max) refuse("MIN is above MAX");
  return limit;
}

namespace {

// DesignStudy::backends(): `texts` (else the config's, else auto) with every group auto would
// choose for resolved on one step of the base model `m`. Throws ArgumentError (reason
// "backend-choice") for texts that do not parse or name a group `m` lacks.
std::vector<std::string> ResolveBackends(const model::Model& m, const std::string& file,
                                         std::vector<std::string> texts) {
  if (texts.empty() && !m.config.backend.empty()) texts = {m.config.backend};
  if (texts.empty()) texts = {linalg::kAutoBackend};
  const exec::BackendChoice choice = exec::BackendChoice::Parse(texts);
  const tuning::RunnableModel runnable = tuning::RunnableModel::Compile(m, file);
  const auto& groups = runnable.groups();
  choice.Validate(groups);
  std::vector<std::string> assigned = choice.Assign(groups);
  if (std::find(assigned.begin(), assigned.end(), linalg::kAutoBackend) != assigned.end()) {
    // One step of the base model, as `gesim run` would start it: auto chooses at the initial
    // assembly's first factorisation.
    model::Model one = m;
    one.settings.t_end = one.settings.t_incr;
    std::vector<std::string> chosen;
    try {
      const tuning::RunnableModel first = tuning::RunnableModel::Compile(one, file);
      SimpleChoices choices;
      choices.threads = std::make_pair(1, 1);
      choices.backends = texts;
      SimpleRunOptions run;
      run.configuration = SimpleConfiguration(first, choices);
      run.write_files = false;
      chosen = RunSimple(first, run).result.chosen_backends;
    } catch (const Error&) {  // the base cannot run: the variants say why; auto's fallback
    }
    for (std::size_t g = 0; g < assigned.size(); ++g) {
      if (assigned[g] != linalg::kAutoBackend) continue;
      const bool known =
          g < chosen.size() && !chosen[g].empty() && chosen[g] != linalg::kAutoBackend;
      assigned[g] = known ? chosen[g] : exec::kDefaultBackend;
    }
  }
  std::string text;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    text += (text.empty() ? "" : ",") + groups[g].name + "=" + assigned[g];
  }
  return {text};
}

}  // namespace

DesignStudy DesignStudy::Prepare(const std::string& file, const std::string& text,
                                 const StudySpec& spec) {
  DesignStudy study;
  study.file_ = file;
  study.text_ = text;
  study.spec_ = spec;
  study.base_ = CheckModelText(text, file);
  const model::Model& m = study.base_.model;
  study.name_ = ModelName(m, file);
  if (!study.base_.coherent()) return study;
  if (m.is_synthetic()) {
    throw ArgumentError(file + " is a synthetic scenario: a design study varies a mechanism",
                        "variation");
  }
  if (spec.variations.empty()) {
    throw ArgumentError("a design study needs at least one varied quantity", "variation");
  }
  for (const Variation& v : spec.variations) {
    if (IsSettingKey(v.name)) {
      if (!IsNumericSetting(v.name)) {
        throw ArgumentError("variation '" + v.name + "': the setting " + v.name +
                                " takes a word, not a range of numbers",
                            "variation");
      }
      if (v.name == "maxIterations") RequireWholeValues(v, spec.design);
      study.is_setting_.push_back(true);
      continue;
    }
    const bool found = std::any_of(m.parameters.begin(), m.parameters.end(),
                                   [&](const model::Parameter& p) { return p.name == v.name; });
    if (!found) {
      std::string known;
      for (const auto& p : m.parameters) known += (known.empty() ? "" : ", ") + p.name;
      std::string settings;
      for (const auto& k : SettingKeys()) {
        if (IsNumericSetting(k)) settings += (settings.empty() ? "" : ", ") + k;
      }
      throw ArgumentError("variation '" + v.name + "': '" + v.name +
                              "' is neither a numeric setting (" + settings +
                              ") nor a parameter of " + file +
                              (known.empty() ? " (it has none)" : " (" + known + ")"),
                          "variation");
    }
    study.is_setting_.push_back(false);
  }
  for (const auto& o : m.outputs) study.outputs_.push_back(o.name);
  for (const OutputLimit& limit : spec.limits) {
    if (std::find(study.outputs_.begin(), study.outputs_.end(), limit.output) !=
        study.outputs_.end()) {
      continue;
    }
    std::string known;
    for (const auto& o : study.outputs_) known += (known.empty() ? "" : ", ") + o;
    throw ArgumentError("limit '" + limit.output + "': " + file + " has no output '" +
                            limit.output + "'" +
                            (known.empty() ? " (it has none)" : " (" + known + ")"),
                        "limit");
  }
  // Refused here, not as a failed row in every variant.
  study.backends_ = ResolveBackends(m, file, spec.backends);
  const std::vector<std::vector<double>> points =
      spec.design == Design::kGrid ? GridPoints(spec.variations)
                                   : LatinHypercubePoints(spec.variations, spec.samples, spec.seed);
  for (std::size_t k = 0; k < points.size(); ++k) {
    study.variants_.push_back({static_cast<int>(k), points[k]});
  }
  return study;
}

VariantOutcome DesignStudy::RunVariant(int k, const VariantRunOptions& options) const {
  const StudyVariant& variant = variants_.at(static_cast<std::size_t>(k));
  VariantOutcome out;
  output::StudyRow& row = out.row;
  row.variant = variant.index;
  row.values = variant.values;
  const auto fail = [&](const std::string& kind, const std::string& group,
                        const std::string& reason) {
    row.assembled = false;
    row.kind = kind;
    row.group = group;
    row.reason = reason;
    row.outputs.clear();
  };

  CheckOptions check;
  for (std::size_t i = 0; i < spec_.variations.size(); ++i) {
    if (!is_setting_[i]) check.parameters[spec_.variations[i].name] = variant.values[i];
  }
  check.adjust = [&](model::Model& m) {
    m.settings.trajectory_levels.q = true;  // the extremes and limits are of the positions
    for (std::size_t i = 0; i < spec_.variations.size(); ++i) {
      if (is_setting_[i]) {
        SetNumericSetting(m.settings, spec_.variations[i].name, variant.values[i]);
      }
    }
  };
  try {
    const CheckedModel checked = CheckModelText(text_, file_, check);
    if (!checked.coherent()) {
      std::string element;
      const std::string reason = FirstError(checked.diagnostics, file_, &element);
      fail("incoherent", element, reason);
      return out;
    }
    const tuning::RunnableModel runnable = tuning::RunnableModel::Compile(checked.model, file_);
    SimpleRunOptions run;
    SimpleChoices choices;
    // One variant per thread, and one thread per variant: then the executor's OpenMP nesting
    // level, a process-wide setting each run sets and restores, cannot change a variant's run.
    choices.threads = std::make_pair(1, 1);
    // The study's choice, auto's resolved once on the base model: the table is then the same
    // in every run, on any number of threads or ranks.
    choices.backends = backends_;
    run.configuration = SimpleConfiguration(runnable, choices);
    run.out_dir = options.out_dir;
    run.cancel = options.cancel;
    bool failed = false;
    bool out_of_limits = false;
    run.on_failure = [&](const SimpleRunFailure& f) {
      if (failed) return;
      failed = true;
      row.group = f.group;
      row.time = f.time;
      row.step = f.step;
      row.kind = f.kind;
      row.reason = f.message;
    };
    // The extremes of each output's position over the rows recorded, accumulated while the
    // run goes (no row stays in memory): the same numbers the variant's trajectory.csv holds.
    std::vector<std::string> position_columns;
    for (const auto& o : outputs_) position_columns.push_back("q:" + o);
    const output::TrajectoryRecorder columns =
        output::TrajectoryRecorder::Keeping(*runnable.system(), 0);
    output::ColumnExtremes extremes(columns.column_names(), position_columns);
    // Per limit the column of its output's position (-1: not recorded).
    std::vector<int> limit_columns;
    for (const OutputLimit& limit : spec_.limits) {
      const auto& names = columns.column_names();
      const auto it = std::find(names.begin(), names.end(), "q:" + limit.output);
      limit_columns.push_back(it == names.end() ? -1 : static_cast<int>(it - names.begin()));
    }
    // The first row where an output leaves its limits (rows come in time order, column 0 is t);
    // its text is made after the run, outside the step loop.
    int limit_hit = -1;
    double limit_value = 0.0, limit_time = 0.0;
    int limit_step = 0;
    run.keep_rows = false;
    run.on_row = [&](int step, std::span<const double> values) {
      extremes.Observe(values);
      if (limit_hit >= 0) return;
      for (std::size_t l = 0; l < limit_columns.size(); ++l) {
        if (limit_columns[l] < 0) continue;
        const double v = values[static_cast<std::size_t>(limit_columns[l])];
        const OutputLimit& limit = spec_.limits[l];
        if (v >= limit.min && v <= limit.max) continue;
        limit_hit = static_cast<int>(l);
        limit_value = v;
        limit_time = values[0];
        limit_step = step;
        break;
      }
    };
    run.on_end = [&](const output::TrajectoryRecorder&, const output::RunStatistics& statistics) {
      row.max_residual = statistics.max_constraint_residual();
      row.outputs.assign(outputs_.size(), {});
      if (extremes.rows() > 0) row.outputs = extremes.extremes();
      // A failed step is the variant's first failure, before any limit.
      if (failed || limit_hit < 0) return;
      const OutputLimit& limit = spec_.limits[static_cast<std::size_t>(limit_hit)];
      out_of_limits = true;
      row.time = limit_time;
      row.step = limit_step;
      row.reason = limit.output + " = " + Number(limit_value) + " at t = " + Number(limit_time) +
                   " is outside " + Number(limit.min) + ".." + Number(limit.max);
    };
    const SimpleRunOutcome outcome = RunSimple(runnable, run);
    out.cancelled = outcome.cancelled;
    row.assembled = !failed && outcome.status == "ok";
    if (!row.assembled) {
      row.outputs.clear();
      if (!failed) fail("error", "", outcome.failure);
    } else if (out_of_limits) {
      row.assembled = false;  // it ran, but outside the limits: the extremes stay
      row.kind = "limit";
    }
  } catch (const std::bad_alloc&) {
    if (!options.keep_files) RemoveFolder(options.out_dir);
    throw;
  } catch (const std::exception& e) {
    fail("error", row.group, e.what());
  }
  if (!options.keep_files) RemoveFolder(options.out_dir);
  return out;
}

output::StudyTable MakeStudyTable(const DesignStudy& study, std::vector<output::StudyRow> rows) {
  output::StudyTable table;
  for (const auto& v : study.spec().variations) table.quantities.push_back(v.name);
  table.outputs = study.outputs();
  std::sort(rows.begin(), rows.end(), [](const output::StudyRow& a, const output::StudyRow& b) {
    return a.variant < b.variant;
  });
  table.rows = std::move(rows);
  return table;
}

std::string StudyJson(const DesignStudy& study, const output::StudyTable& table) {
  using nlohmann::ordered_json;
  ordered_json variations = ordered_json::array();
  for (const auto& v : study.spec().variations) {
    ordered_json j = {{"name", v.name}, {"from", v.from}, {"to", v.to}};
    if (study.spec().design == Design::kGrid) j["count"] = v.count;
    variations.push_back(j);
  }
  ordered_json design = {{"kind", ToString(study.spec().design)}, {"variations", variations}};
  if (!study.spec().limits.empty()) {
    ordered_json limits = ordered_json::array();
    for (const auto& l : study.spec().limits) {
      limits.push_back({{"output", l.output}, {"min", l.min}, {"max", l.max}});
    }
    design["limits"] = limits;
  }
  if (study.spec().design == Design::kLatinHypercube) {
    design["samples"] = study.spec().samples;
    design["seed"] = study.spec().seed;
  }
  ordered_json rows = ordered_json::array();
  for (const output::StudyRow& r : table.rows) {
    ordered_json values = ordered_json::object();
    for (std::size_t i = 0; i < table.quantities.size() && i < r.values.size(); ++i) {
      values[table.quantities[i]] = r.values[i];
    }
    ordered_json outputs = ordered_json::object();
    for (std::size_t i = 0; i < table.outputs.size() && i < r.outputs.size(); ++i) {
      outputs[table.outputs[i]] = {{"min", NumberOrNull(r.outputs[i].min)},
                                   {"max", NumberOrNull(r.outputs[i].max)},
                                   {"final", NumberOrNull(r.outputs[i].final)}};
    }
    ordered_json failure = nullptr;
    if (!r.assembled) {
      failure = {{"group", r.group},
                 {"time", NumberOrNull(r.time)},
                 {"step", r.step >= 0 ? ordered_json(r.step) : ordered_json(nullptr)},
                 {"kind", r.kind},
                 {"reason", r.reason}};
    }
    rows.push_back({{"variant", r.variant},
                    {"values", values},
                    {"status", r.assembled ? "assembled" : "failed"},
                    {"failure", failure},
                    {"max_residual", NumberOrNull(r.max_residual)},
                    {"outputs", r.outputs.empty() ? ordered_json(nullptr) : outputs}});
  }
  ordered_json outputs = ordered_json::array();
  for (const auto& o : table.outputs) outputs.push_back(o);
  const ordered_json out = {{"gesim", {{"version", kVersion}}},
                            {"model", {{"name", study.name()}, {"file", study.file()}}},
                            {"design", design},
                            {"outputs", outputs},
                            {"variants", rows}};
  return out.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

void WriteStudyTable(const DesignStudy& study, const output::StudyTable& table,
                     const std::string& dir) {
  WriteFileAtomically((fs::path(dir) / "study.csv").string(), output::FormatStudyCsv(table));
  WriteFileAtomically((fs::path(dir) / "study.json").string(), StudyJson(study, table));
}

std::string PrepareStudyFolder(const StudyOptions& options, StudyOutcome* outcome) {
  const fs::path dir = options.out_dir;
  outcome->csv_path = (dir / "study.csv").string();
  outcome->json_path = (dir / "study.json").string();
  MakeFolder(options.out_dir);
  // A folder, device or FIFO where the table goes is refused before any variant runs.
  RequireWritableFilePath(outcome->csv_path);
  RequireWritableFilePath(outcome->json_path);
  RemoveEarlierResult(outcome->csv_path);
  RemoveEarlierResult(outcome->json_path);
  RemoveFolder((dir / "variants").string());
  // Without --trajectories each variant's folder lives here while it runs.
  return (dir / (options.trajectories ? "variants" : ".running")).string();
}

void FinishStudy(const DesignStudy& study, const StudyOptions& options,
                 std::vector<output::StudyRow> rows, StudyOutcome* outcome) {
  if (!options.trajectories) RemoveFolder((fs::path(options.out_dir) / ".running").string());
  outcome->table = MakeStudyTable(study, std::move(rows));
  for (const auto& r : outcome->table.rows) (r.assembled ? outcome->assembled : outcome->failed)++;
  WriteStudyTable(study, outcome->table, options.out_dir);
}

StudyOutcome RunStudy(const DesignStudy& study, const StudyOptions& options) {
  StudyOutcome outcome;
  const fs::path work = PrepareStudyFolder(options, &outcome);

  const int total = static_cast<int>(study.variants().size());
  std::vector<output::StudyRow> rows(static_cast<std::size_t>(total));
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // the callback, the count and the first exception
  int done = 0;
  std::exception_ptr error;
  const auto cancelled = [&] {
    return stop.load() || (options.cancel != nullptr && options.cancel->load());
  };
  const auto worker = [&] {
    while (!cancelled()) {
      const int k = next.fetch_add(1);
      if (k >= total) return;
      VariantRunOptions run;
      run.out_dir = (work / std::to_string(k)).string();
      run.keep_files = options.trajectories;
      run.cancel = options.cancel;
      try {
        VariantOutcome v = study.RunVariant(k, run);
        if (v.cancelled) return;
        std::lock_guard<std::mutex> lock(mutex);
        rows[static_cast<std::size_t>(k)] = std::move(v.row);
        ++done;
        if (options.on_variant) options.on_variant(done, total, rows[static_cast<std::size_t>(k)]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  const int threads = std::clamp(options.threads, 1, std::max(1, total));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  try {
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  } catch (...) {
    // No thread left joinable (its destructor would call std::terminate): the ones started
    // stop after their variant.
    stop = true;
    for (auto& t : pool) t.join();
    if (!options.trajectories) RemoveFolder(work.string());
    throw;
  }
  worker();
  for (auto& t : pool) t.join();
  if (!options.trajectories) RemoveFolder(work.string());
  if (error) std::rethrow_exception(error);
  if (done < total) {
    outcome.cancelled = true;
    return outcome;
  }
  FinishStudy(study, options, std::move(rows), &outcome);
  return outcome;
}

}  // namespace gesim::run
