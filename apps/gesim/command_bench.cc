// gesim bench model FILE: times the time-step loop `gesim run` executes (the executor over the
// simple run's workload, with its statistics, routine timing and trajectory rows; no files).
// gesim bench solvers: the best-library map of this machine (issue #3); the measuring is in
// gesim/bench/solver_benchmark.h, this file parses and formats.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/bench/solver_benchmark.h"
#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/core/text.h"
#include "gesim/core/version.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/executor.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/linalg/auto_solver.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/output/machine_json.h"
#include "gesim/output/run_statistics.h"
#include "gesim/output/run_summary.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/run/recorded_mechanism.h"
#include "gesim/tuning/table.h"
#include "model_input.h"
#include "usage_error.h"

namespace gesim::cli {

namespace {

constexpr double kMaxMinTimeS = 3600.0;  // the longest --min-time of bench model

struct Repeat {
  long steps = 0;
  int passes = 0;
  double seconds = 0.0;
  double us_per_step() const {
    return steps > 0 ? seconds / static_cast<double>(steps) * 1e6 : 0.0;
  }
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Rows of the reused trajectory buffer: `gesim run` records a row per step, so bench does too;
// a buffer that is refilled stays in the caches as a streamed trajectory's write buffer does.
constexpr int kBufferedRows = 256;

// The loop `gesim run` executes, without its files: the executor over the simple run's workload
// (RecordedMechanism), per step the run's statistics and a trajectory row (into a buffer that is
// cleared when full), the routines timed as the run times them.
class RunLoop {
 public:
  RunLoop(const kinematics::System& system, const exec::Configuration& configuration)
      : system_(system),
        workload_(system, /*stop_on_failure=*/true),
        recorder_(system, kBufferedRows - 1),
        statistics_(system) {
    options_.configuration = configuration;
    workload_.after_initialise = [this](const kinematics::StepStatus& status) {
      statistics_.Observe(workload_.simulation(), status);
      Record();
    };
    options_.after_step = [this](int) {
      statistics_.Observe(workload_.simulation(), workload_.step_status());
      Record();
    };
  }

  // One pass: assemble at t = 0 (untimed), then `steps` timed steps. Returns the seconds of the
  // step loop (what `gesim run` reports as timings.loop_s).
  double Pass(int steps, const std::string& file) {
    statistics_ = output::RunStatistics(system_);
    options_.steps = steps;
    last_ = exec::Execute(workload_, options_);
    if (!last_.ok) {
      const kinematics::StepStatus status = workload_.stop_status();
      throw NumericalError(file + ": " + status.Describe(system_) +
                           (last_.steps == 0 && status.step == 0
                                ? "; bench needs a model that runs cleanly ('gesim run' shows more)"
                                : "; bench needs a model that runs cleanly (fewer --steps, or see "
                                  "'gesim run')"));
    }
    return last_.wall_seconds;
  }

  int step_count() const { return workload_.step_count(); }
  const kinematics::Simulation& simulation() const { return workload_.simulation(); }
  long rows_recorded() const { return rows_; }
  int columns() const { return recorder_.columns(); }
  int routine_sample_interval() const { return last_.routine_sample_interval; }

 private:
  void Record() {
    if (recorder_.rows() == recorder_.capacity()) recorder_.Clear();
    recorder_.Record(workload_.simulation());
    ++rows_;
  }

  const kinematics::System& system_;
  run::RecordedMechanism workload_;
  output::TrajectoryRecorder recorder_;
  output::RunStatistics statistics_;
  exec::ExecutionOptions options_;
  exec::ExecutionResult last_;
  long rows_ = 0;
};

// One printf-formatted number or short line (the tables' cells keep printf's formats).
std::string Printf(const char* format, auto... values) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, values...);
  return buf;
}

// `count` right-aligned columns after `first`.
std::vector<tuning::ColumnAlign> Aligned(tuning::ColumnAlign first, std::size_t count,
                                         tuning::ColumnAlign rest) {
  std::vector<tuning::ColumnAlign> align(count + 1, rest);
  align.front() = first;
  return align;
}

// `text` as a CSV field that is always in quotes (as spreadsheets have read the free-text columns
// so far): CsvField's quoting where the text needs it, plain quotes around it otherwise.
std::string QuotedCsvField(const std::string& text) {
  const std::string field = CsvField(text);
  return field != text ? field : "\"" + field + "\"";
}

// What one `gesim bench model` measured, for the three formats to print.
struct ModelBench {
  std::string name;
  std::string file;
  int coordinates = 0;
  std::size_t groups = 0;
  int steps = 0;
  std::vector<Repeat> repeats;
  double median = 0.0;  // us per step
  double min = 0.0;
  double max = 0.0;
  double steps_per_second = 0.0;
  std::string backend;     // the --backend spec
  std::string chosen;      // exec::AutoChoiceText: what the auto backend chose ("" when not asked)
  long rows_recorded = 0;  // trajectory rows of every pass, the warm-up's included
  int columns = 0;         // per row
  int routine_sample_interval = 1;
};

std::string ModelBenchCsv(const ModelBench& b, const MachineInfo& machine) {
  return "model,file,coordinates,groups,steps_per_pass,repeats,us_per_step_median,"
         "us_per_step_min,us_per_step_max,steps_per_second,backend,explicit_threads,"
         "implicit_threads,cpu,logical_cores\n" +
         CsvField(b.name) + "," + CsvField(b.file) +
         Printf(",%d,%zu,%d,%zu,%.6g,%.6g,%.6g,%.6g,", b.coordinates, b.groups, b.steps,
                b.repeats.size(), b.median, b.min, b.max, b.steps_per_second) +
         CsvField(b.backend) + ",1,1," + QuotedCsvField(machine.cpu_model) +
         Printf(",%d\n", machine.logical_cores);
}

std::string ModelBenchMarkdown(const ModelBench& b, const MachineInfo& machine) {
  using tuning::ColumnAlign;
  tuning::Table t;
  t.columns = {
      "model", "coordinates", "groups",  "steps/pass", "repeats",        "us/step (median)",
      "min",   "max",         "steps/s", "backend",    "threads (E x I)"};
  t.align = Aligned(ColumnAlign::kLeft, 8, ColumnAlign::kRight);
  t.align.resize(t.columns.size(), ColumnAlign::kLeft);
  t.rows = {{b.name, std::to_string(b.coordinates), std::to_string(b.groups),
             std::to_string(b.steps), std::to_string(b.repeats.size()), Printf("%.3f", b.median),
             Printf("%.3f", b.min), Printf("%.3f", b.max), Printf("%.0f", b.steps_per_second),
             b.chosen.empty()      ? b.backend
             : b.backend == "auto" ? b.chosen
                                   : b.backend + " (" + b.chosen + ")",
             "1 x 1"}};
  return tuning::FormatMarkdownTable(t) +
         Printf(
             "\nloop: as 'gesim run' executes it (statistics, routines timed every %d steps, "
             "a trajectory row of %d columns per step into a reused buffer; no files)\n",
             b.routine_sample_interval, b.columns) +
         "machine: " + machine.cpu_model + ", " + std::to_string(machine.logical_cores) +
         " logical cores, " + machine.os + "; gesim " + kVersion + " (" + BuildDescription() +
         ")\n";
}

nlohmann::ordered_json ModelBenchJson(const ModelBench& b, const kinematics::System& system,
                                      const kinematics::Simulation& sim,
                                      const std::vector<std::string>& group_backends,
                                      const MachineInfo& machine) {
  nlohmann::ordered_json repeats_json = nlohmann::ordered_json::array();
  for (const auto& r : b.repeats) {
    repeats_json.push_back({{"steps", r.steps},
                            {"passes", r.passes},
                            {"seconds", r.seconds},
                            {"us_per_step", r.us_per_step()}});
  }
  nlohmann::ordered_json backends = nlohmann::ordered_json::array();
  for (std::size_t g = 0; g < system.groups().size(); ++g) {
    nlohmann::ordered_json entry = {{"group", system.groups()[g].name},
                                    {"backend", group_backends[g]}};
    // The auto backend's choice (made in the warm-up pass's assembly) and why.
    if (const auto* chosen =
            dynamic_cast<const linalg::AutoSolver*>(&sim.solver(static_cast<int>(g)));
        chosen != nullptr && !chosen->decision().backend.empty()) {
      entry["backend"] = chosen->decision().backend;
      entry["choice"] = output::BackendChoiceJson(chosen->decision());
    }
    backends.push_back(std::move(entry));
  }
  return {{"model", {{"name", b.name}, {"file", b.file}}},
          {"coordinates", b.coordinates},
          {"groups", b.groups},
          {"steps_per_pass", b.steps},
          {"repeats", repeats_json},
          {"us_per_step", {{"median", b.median}, {"min", b.min}, {"max", b.max}}},
          {"steps_per_second", b.steps_per_second},
          {"configuration",
           {{"mode", "simple"},
            {"explicit_threads", 1},
            {"implicit_threads", 1},
            {"backends", backends}}},
          {"loop",
           {{"as", "gesim run"},
            {"statistics", true},
            {"routine_sample_interval", b.routine_sample_interval},
            {"recording", true},
            {"rows_recorded", b.rows_recorded},
            {"columns", b.columns}}},
          {"machine", output::MachineJson(machine)},
          {"gesim", {{"version", kVersion}, {"build", BuildDescription()}}}};
}

int BenchModel(const Arguments& arguments) {
  ArgParser parser(
      "gesim bench model", "FILE [--steps N] [--repeat R] [--format md|json|csv]",
      "Times the time-step loop that 'gesim run' executes (positions, velocities, "
      "accelerations, one thread; per step the run's statistics, its routine timing and a "
      "trajectory row, recorded into a reused buffer instead of a file): assembles at t = 0, "
      "then runs N steps, in passes repeated until each of the R repeats has run for at least "
      "MIN_TIME / R seconds. Reports microseconds per step and steps per second (median of the "
      "repeats, with min and max; what 'gesim run' reports as timings.loop_s per step), the "
      "configuration and the machine. Data on stdout.");
  parser.Option("steps", 0, "N", "steps per pass (default: the model's tEnd / tIncr)")
      .Option("repeat", 0, "R", "repeats to take the median of (default 5)")
      .Option("min-time", 0, "SECONDS",
              "total time to measure for at least, 0 to 3600 (default 0.5)")
      .Option("format", 0, "md|json|csv", "output format (default md)")
      .Option("set", 0, "KEY=VALUE", "override a setting or a parameter, as 'gesim run' does", true)
      .Option("backend", 0, "SPEC",
              "linear-algebra backend per group, as 'gesim run' does (default: the config's, "
              "else auto)",
              true)
      .Positionals(1, 1, "FILE (the model file to time)")
      .Epilog("example:\n  gesim bench model stewart.yaml --format json");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const std::string format = args.Value("format", "md");
  if (format != "md" && format != "json" && format != "csv") {
    throw UsageError("gesim bench model: --format must be md, json or csv, not '" + format + "'");
  }
  const int repeats = args.Has("repeat") ? ParseInt("--repeat", args.Value("repeat"), 1) : 5;
  const double min_time =
      args.Has("min-time") ? ParseDouble("--min-time", args.Value("min-time")) : 0.5;
  // A negative time was taken silently and 1e300 never ended: an hour is more than any
  // measurement needs.
  if (!(min_time >= 0.0 && min_time <= kMaxMinTimeS)) {
    throw UsageError("gesim bench model: --min-time must be from 0 to " +
                     std::to_string(static_cast<int>(kMaxMinTimeS)) + " seconds, not '" +
                     args.Value("min-time") + "'");
  }
  const Overrides overrides = ParseOverrides(args.Values("set"));
  const std::string file = args.positional.front();

  const CheckedModel checked = ReadAndCheck(file, overrides);
  PrintDiagnostics(checked.diagnostics, file);
  if (!checked.coherent()) return kExitIncoherent;
  const kinematics::System system = kinematics::System::Compile(checked.model, file);
  // --backend, else the config's, else the auto backend's choice per group (as `gesim run`).
  std::vector<std::string> backend_texts = args.Values("backend");
  if (backend_texts.empty() && !checked.model.config.backend.empty()) {
    backend_texts = {checked.model.config.backend};
  }
  if (backend_texts.empty()) backend_texts = {linalg::kAutoBackend};
  const exec::BackendChoice choice = exec::BackendChoice::Parse(backend_texts);
  choice.Validate(system);
  const std::vector<std::string> group_backends = choice.Assign(system);
  exec::Configuration configuration;  // 1 x 1, as the help says
  configuration.backend = choice.ToString();
  RunLoop loop(system, configuration);
  const int steps = args.Has("steps") ? ParseInt("--steps", args.Value("steps"), 1)
                                      : std::max(1, loop.step_count());

  loop.Pass(steps, file);  // warm-up: caches, branch predictors, page faults
  std::vector<Repeat> results(static_cast<std::size_t>(repeats));
  const double target = min_time / repeats;
  for (auto& r : results) {
    do {
      r.seconds += loop.Pass(steps, file);
      r.steps += steps;
      ++r.passes;
    } while (r.seconds < target);
  }
  ModelBench b;
  b.name = system.name();
  b.file = file;
  for (const auto& c : system.coordinates()) b.coordinates += c.fixed ? 0 : 1;
  b.groups = system.groups().size();
  b.steps = steps;
  b.repeats = results;
  std::vector<double> us;
  for (const auto& r : results) us.push_back(r.us_per_step());
  b.median = Median(us);
  b.min = *std::min_element(us.begin(), us.end());
  b.max = *std::max_element(us.begin(), us.end());
  b.steps_per_second = b.median > 0.0 ? 1e6 / b.median : 0.0;
  b.backend = choice.ToString();
  b.rows_recorded = loop.rows_recorded();
  b.columns = loop.columns();
  b.routine_sample_interval = loop.routine_sample_interval();
  const kinematics::Simulation& sim = loop.simulation();
  std::vector<std::string> ran;
  for (std::size_t g = 0; g < group_backends.size(); ++g) {
    ran.push_back(sim.solver(static_cast<int>(g)).name());
  }
  b.chosen = exec::AutoChoiceText(group_backends, ran);
  const MachineInfo& machine = ThisMachine();

  if (format == "json") {
    std::printf("%s\n", ModelBenchJson(b, system, sim, group_backends, machine).dump(2).c_str());
  } else if (format == "csv") {
    std::fputs(ModelBenchCsv(b, machine).c_str(), stdout);
  } else {
    std::fputs(ModelBenchMarkdown(b, machine).c_str(), stdout);
  }
  return kExitOk;
}

std::string Us(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, seconds >= 1e-3 ? "%.0f" : "%.2f", seconds * 1e6);
  return buf;
}

// The report as JSON: every table's rows as objects, the notes, the machine and the build.
nlohmann::ordered_json SolversJson(const bench::SolverBenchReport& r) {
  nlohmann::ordered_json timings = nlohmann::ordered_json::array();
  for (const auto& t : r.timings) {
    timings.push_back({{"size", t.size},
                       {"sparsity", t.sparsity},
                       {"nonzeros", t.nonzeros},
                       {"threads", t.threads},
                       {"threads_used", t.threads_used},
                       {"backend", t.backend},
                       {"seconds", t.seconds},
                       {"min", t.min},
                       {"max", t.max},
                       {"repeats", t.repeats},
                       {"fastest", t.fastest},
                       {"skipped", t.skipped}});
  }
  nlohmann::ordered_json overheads = nlohmann::ordered_json::array();
  for (const auto& h : r.overheads) {
    overheads.push_back({{"backend", h.backend},
                         {"direct", h.direct},
                         {"size", h.size},
                         {"sparsity", h.sparsity},
                         {"backend_seconds", h.backend_seconds},
                         {"direct_seconds", h.direct_seconds},
                         {"overhead", h.overhead()}});
  }
  nlohmann::ordered_json peaks = nlohmann::ordered_json::array();
  for (const auto& p : r.peaks) {
    peaks.push_back({{"size", p.size},
                     {"threads", p.threads},
                     {"dgemm_gflops", p.dgemm_gflops},
                     {"blis_lu_gflops", p.blis_lu_gflops},
                     {"lapack_lu_gflops", p.lapack_lu_gflops},
                     {"ratio", p.ratio()}});
  }
  nlohmann::ordered_json nested = nlohmann::ordered_json::array();
  for (const auto& e : r.nested) {
    nested.push_back({{"size", e.size},
                      {"explicit_threads", e.explicit_threads},
                      {"implicit_threads", e.implicit_threads},
                      {"explicit_threads_used", e.explicit_threads_used},
                      {"implicit_threads_used", e.implicit_threads_used},
                      {"oversubscribed", e.oversubscribed},
                      {"calls", e.calls},
                      {"repeats", e.repeats},
                      {"wall_seconds", e.wall_seconds},
                      {"cpu_seconds", e.cpu_seconds},
                      {"calls_per_second", e.calls_per_second()},
                      {"speedup", e.speedup},
                      {"busy_cores", e.busy_cores()}});
  }
  return {{"timings", timings},
          {"overheads", overheads},
          {"dgemm_rate", peaks},
          {"nested", nested},
          {"notes", r.notes},
          {"machine", output::MachineJson(ThisMachine())},
          {"gesim", {{"version", kVersion}, {"build", BuildDescription()}}}};
}

// The report as one CSV table: the kind of row first, then the timing columns; what does not
// fit them in the last column, always quoted (as spreadsheets have read it so far).
std::string SolversCsv(const bench::SolverBenchReport& r) {
  std::string out =
      "table,size,sparsity,nonzeros,threads,threads_used,backend,seconds,min,max,"
      "repeats,fastest,skipped\n";
  for (const auto& t : r.timings) {
    out += Printf("timing,%d,%d,%d,%d,%d,", t.size, t.sparsity, t.nonzeros, t.threads,
                  t.threads_used) +
           CsvField(t.backend) +
           Printf(",%.6g,%.6g,%.6g,%d,%d,", t.seconds, t.min, t.max, t.repeats, t.fastest ? 1 : 0) +
           QuotedCsvField(t.skipped) + "\n";
  }
  for (const auto& h : r.overheads) {
    out += Printf("overhead,%d,%d,,1,1,", h.size, h.sparsity) + CsvField(h.backend) +
           Printf(",%.6g,%.6g,,,,", h.backend_seconds, h.direct_seconds) +
           QuotedCsvField("direct: " + h.direct) + "\n";
  }
  for (const auto& p : r.peaks) {
    out +=
        Printf("dgemm_rate,%d,0,,%d,%d,dense-blis,%.6g,%.6g,,,,", p.size, p.threads, p.threads,
               p.blis_lu_seconds, p.dgemm_seconds) +
        QuotedCsvField(Printf("GFLOP/s: dgemm %.2f, LU %.2f", p.dgemm_gflops, p.blis_lu_gflops)) +
        "\n";
  }
  for (const auto& e : r.nested) {
    out +=
        Printf("nested,%d,0,,%d,%d,dense-blis,%.6g,,,%d,,", e.size,
               e.explicit_threads * e.implicit_threads,
               e.explicit_threads_used * e.implicit_threads_used, e.wall_seconds, e.repeats) +
        QuotedCsvField(Printf("E %d x I %d%s: speed-up %.2f, busy cores %.2f", e.explicit_threads,
                              e.implicit_threads, e.oversubscribed ? " oversubscribed" : "",
                              e.speedup, e.busy_cores())) +
        "\n";
  }
  return out;
}

// The report as markdown: the map (fastest per size and sparsity, one thread and all threads),
// then every timing, each backend against its library, the dgemm rate and the E x I table.
std::string SolversMarkdown(const bench::SolverBenchOptions& o, const bench::SolverBenchReport& r) {
  using tuning::ColumnAlign;
  using tuning::FormatMarkdownTable;
  const ColumnAlign kL = ColumnAlign::kLeft, kR = ColumnAlign::kRight;
  const int all = *std::max_element(o.threads.begin(), o.threads.end());
  std::string out = "### Fastest backend (factorise + solve, µs per call)\n\n";
  for (int threads : {1, all}) {
    tuning::Table map;
    map.columns = {"n"};
    for (int s : o.sparsity) map.columns.push_back(std::to_string(s) + " % zeros");
    map.align = Aligned(kR, o.sparsity.size(), kL);
    for (int n : o.sizes) {
      std::vector<std::string> row = {std::to_string(n)};
      for (int s : o.sparsity) {
        std::string cell = "—";
        for (const auto& t : r.timings) {
          if (t.size == n && t.sparsity == s && t.threads == threads && t.fastest) {
            cell = t.backend + " (" + Us(t.seconds) + ")";
          }
        }
        row.push_back(cell);
      }
      map.rows.push_back(row);
    }
    out += "\n" + std::to_string(threads) + " thread(s) per call:\n\n" + FormatMarkdownTable(map);
    if (all == 1) break;
  }

  std::vector<std::string> names = o.backends;
  if (names.empty()) {
    for (const auto& b : linalg::BackendRegistry::Instance().backends()) names.push_back(b.name);
  }
  tuning::Table timings;
  timings.columns = {"n", "zeros %", "threads"};
  timings.columns.insert(timings.columns.end(), names.begin(), names.end());
  timings.align.assign(timings.columns.size(), kR);
  for (int s : o.sparsity) {
    for (int n : o.sizes) {
      for (int threads : o.threads) {
        std::vector<std::string> row = {std::to_string(n), std::to_string(s),
                                        std::to_string(threads)};
        for (const auto& b : names) {
          std::string cell = " ";
          for (const auto& t : r.timings) {
            if (t.size != n || t.sparsity != s || t.threads != threads || t.backend != b) continue;
            cell = t.skipped.empty() ? Us(t.seconds) + (t.fastest ? "*" : "") +
                                           (t.threads_used != threads ? " (1 thr)" : "")
                                     : "skipped";
          }
          row.push_back(cell);
        }
        timings.rows.push_back(row);
      }
    }
  }
  out += "\n### All timings (µs per call, median; * = fastest)\n\n" + FormatMarkdownTable(timings);

  if (!r.overheads.empty()) {
    tuning::Table t;
    t.columns = {"backend", "direct calls", "n", "zeros %", "backend µs", "direct µs", "overhead"};
    t.align = {kL, kL, kR, kR, kR, kR, kR};
    for (const auto& h : r.overheads) {
      t.rows.push_back({h.backend, h.direct, std::to_string(h.size), std::to_string(h.sparsity),
                        Us(h.backend_seconds), Us(h.direct_seconds),
                        Printf("%+.1f %%", 100.0 * h.overhead())});
    }
    out += "\n### Backend against its library called directly\n\n" + FormatMarkdownTable(t);
  }
  if (!r.peaks.empty()) {
    tuning::Table t;
    t.columns = {"n",
                 "threads",
                 "bli_dgemm GFLOP/s",
                 "dense-blis LU GFLOP/s",
                 "ratio",
                 "dense-lapack LU GFLOP/s"};
    t.align.assign(t.columns.size(), kR);
    for (const auto& p : r.peaks) {
      t.rows.push_back(
          {std::to_string(p.size), std::to_string(p.threads), Printf("%.2f", p.dgemm_gflops),
           Printf("%.2f", p.blis_lu_gflops), Printf("%.0f %%", 100.0 * p.ratio()),
           p.lapack_lu_gflops > 0.0 ? std::to_string(p.lapack_lu_gflops).substr(0, 5) : "—"});
    }
    out += "\n### Dense LU against BLIS's dgemm rate\n\n" + FormatMarkdownTable(t);
  }
  if (!r.nested.empty()) {
    tuning::Table t;
    t.columns = {"n",      "E",       "I",        "threads used (E x I)", "calls per thread",
                 "wall s", "calls/s", "speed-up", "busy cores",           "CPU ms per call"};
    t.align.assign(t.columns.size(), kR);
    for (const auto& e : r.nested) {
      const int all_calls = e.explicit_threads_used * e.calls;
      t.rows.push_back(
          {std::to_string(e.size), std::to_string(e.explicit_threads),
           std::to_string(e.implicit_threads) + (e.oversubscribed ? " (oversubscribed)" : ""),
           std::to_string(e.explicit_threads_used) + " x " +
               std::to_string(e.implicit_threads_used),
           std::to_string(e.calls), Printf("%.3f", e.wall_seconds),
           Printf("%.1f", e.calls_per_second()), Printf("%.2f", e.speedup),
           Printf("%.2f", e.busy_cores()),
           Printf("%.2f", all_calls > 0 ? 1e3 * e.cpu_seconds / all_calls : 0.0)});
    }
    out +=
        "\n### E explicit x I implicit threads (dense-blis)\n\n"
        "E threads each run `calls` factorise + solve of their own n x n matrix with I threads "
        "per call; wall time for all of them (median of the repeats), speed-up in calls per "
        "second against E = 1, I = 1, busy cores = process CPU time / wall time, CPU ms per call "
        "= process CPU time / all calls (what the threads cost, whatever the load).\n\n" +
        FormatMarkdownTable(t);
  }
  for (const auto& note : r.notes) out += "\nnote: " + note + "\n";
  const MachineInfo& machine = ThisMachine();
  out += "\nmachine: " + machine.cpu_model + ", " + std::to_string(machine.logical_cores) +
         " logical cores, " + machine.os + "; gesim " + kVersion + " (" + BuildDescription() +
         ")\n";
  return out;
}

int BenchSolvers(const Arguments& arguments) {
  ArgParser parser(
      "gesim bench solvers",
      "[--sizes N,...] [--sparsity P,...] [--threads T,...] [--repeat R] [--backends B,...] "
      "[--peak-size N] [--format md|csv|json]",
      "Times factorise + solve (one right-hand side, refactorisation after a first untimed "
      "factorisation) of every registered linear-algebra backend on random matrices with a "
      "dominant diagonal (sparsity = percentage of zeros), for each size, sparsity and thread "
      "count, and marks the fastest (the analog of the source paper's Table 2). Also: each "
      "backend against its library called directly, dense LU against BLIS's dgemm rate, and E "
      "explicit x I implicit threads. Data on stdout, progress on stderr.");
  parser.Option("sizes", 0, "N,...", "matrix sizes (default 12,36,60,400,1000)")
      .Option("sparsity", 0, "P,...", "percentages of zeros (default 10,30,50,85)")
      .Option("threads", 0, "T,...", "implicit threads per call (default 1,2)")
      .Option("repeat", 0, "R", "repeats to take the median of (default 5)")
      .Option("backends", 0, "B,...", "backends to time (default all registered)")
      .Option("max-call", 0, "SECONDS", "skip a backend predicted slower per call (default 1)")
      .Option("overhead-size", 0, "N", "size of the overhead case, 0 = none (default 400)")
      .Option("peak-size", 0, "N", "size of the dgemm-rate case, 0 = none (default 4000)")
      .Option("nested-size", 0, "N,...",
              "sizes of the E x I table, 0 = none (default 400,600,1000)")
      .Option("format", 0, "md|json|csv", "output format (default md)")
      .Positionals(0, 0, "")
      .Epilog("example:\n  gesim bench solvers --sizes 12,400 --sparsity 50 --format csv");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const std::string format = args.Value("format", "md");
  if (format != "md" && format != "json" && format != "csv") {
    throw UsageError("gesim bench solvers: --format must be md, json or csv, not '" + format + "'");
  }
  bench::SolverBenchOptions o;
  if (args.Has("sizes")) o.sizes = ParseIntList("--sizes", args.Value("sizes"), 1);
  if (args.Has("sparsity")) o.sparsity = ParseIntList("--sparsity", args.Value("sparsity"), 0);
  for (int s : o.sparsity) {
    if (s > 99) throw UsageError("gesim bench solvers: --sparsity values are 0 to 99");
  }
  if (args.Has("threads")) o.threads = ParseIntList("--threads", args.Value("threads"), 1);
  if (args.Has("repeat")) o.repeat = ParseInt("--repeat", args.Value("repeat"), 1);
  if (args.Has("max-call")) o.max_call = ParseDouble("--max-call", args.Value("max-call"));
  if (args.Has("overhead-size")) {
    o.overhead_size = ParseInt("--overhead-size", args.Value("overhead-size"), 0);
  }
  if (args.Has("peak-size")) o.peak_size = ParseInt("--peak-size", args.Value("peak-size"), 0);
  if (args.Has("nested-size")) {
    o.nested_sizes = ParseIntList("--nested-size", args.Value("nested-size"), 0);
    o.nested_size = -1;
    if (std::find(o.nested_sizes.begin(), o.nested_sizes.end(), 0) != o.nested_sizes.end()) {
      o.nested_size = 0;  // 0 anywhere: no table
    }
  }
  if (args.Has("backends")) {
    std::stringstream in(args.Value("backends"));
    std::string b;
    while (std::getline(in, b, ',')) {
      linalg::BackendRegistry::Instance().Get(b);  // unknown names fail before any timing
      o.backends.push_back(b);
    }
  }
  const bench::SolverBenchReport r = bench::RunSolverBenchmark(o, [](const std::string& line) {
    std::fprintf(stderr, "bench solvers: %s\n", line.c_str());
  });
  if (format == "json") {
    std::printf("%s\n", SolversJson(r).dump(2).c_str());
  } else if (format == "csv") {
    std::fputs(SolversCsv(r).c_str(), stdout);
  } else {
    std::fputs(SolversMarkdown(o, r).c_str(), stdout);
  }
  return kExitOk;
}

}  // namespace

int BenchTuning(const Arguments& arguments);  // command_bench_tuning.cc

int CommandBench(const Arguments& arguments) {
  const std::string usage =
      "usage: gesim bench model FILE [--steps N] [--repeat R] [--format md|json|csv]\n"
      "       gesim bench solvers [--sizes N,...] [--sparsity P,...] [--threads T,...] "
      "[--format md|json|csv]\n"
      "       gesim bench tuning [--steps N] [--repetitions R] [--train-sizes N,...] ... "
      "[--format md|json|csv]\n";
  if (arguments.empty()) {
    throw UsageError(
        "gesim bench: say what to time: 'gesim bench model FILE' or 'gesim bench solvers'; "
        "see 'gesim bench --help'");
  }
  const std::string what = arguments.front();
  if (what == "-h" || what == "--help") {
    std::fputs(usage.c_str(), stdout);
    return kExitOk;
  }
  if (what == "model") return BenchModel(Arguments(arguments.begin() + 1, arguments.end()));
  if (what == "solvers") return BenchSolvers(Arguments(arguments.begin() + 1, arguments.end()));
  if (what == "tuning") return BenchTuning(Arguments(arguments.begin() + 1, arguments.end()));
  throw UsageError("gesim bench: unknown benchmark '" + what +
                   "'; use 'gesim bench model FILE', 'gesim bench solvers' or "
                   "'gesim bench tuning'");
}

}  // namespace gesim::cli
