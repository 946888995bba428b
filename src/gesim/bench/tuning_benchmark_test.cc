#include "gesim/bench/tuning_benchmark.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::bench {

// The tuning module's modes and tables, which this benchmark drives.
using tuning::FormatTables;
using tuning::FreshTestFolder;
using tuning::Table;
using tuning::TableFormat;
using tuning::ThisMachineFingerprint;
namespace {

ValidationRow Row(double best, double tuned, double baseline, bool hit, double sweep) {
  ValidationRow r;
  r.best_seconds = best;
  r.autotuned_seconds = tuned;
  r.autotuned_slowdown_percent = 100.0 * (tuned / best - 1.0);
  r.baseline_seconds = baseline;
  r.baseline_slowdown_percent = 100.0 * (baseline / best - 1.0);
  r.hit = hit;
  r.sweep_seconds = sweep;
  r.best_spread_percent = 100.0 * best;  // any value: its mean is checked
  return r;
}

TEST(TuningBenchmark, DefaultGridsAreTheIssuesAndDisjoint) {
  const TuningBenchmarkOptions o;
  EXPECT_NO_THROW(CheckBenchmarkOptions(o));
  const auto train = ScenarioGrid(o.train_sizes, o.train_sparsities, o.train_groups);
  const auto validate = ScenarioGrid(o.validate_sizes, o.validate_sparsities, o.validate_groups);
  EXPECT_EQ(train.size(), 4u * 3u * 3u);
  EXPECT_EQ(validate.size(), 3u * 2u * 2u);
  for (const auto& v : validate) {
    EXPECT_EQ(std::count(train.begin(), train.end(), v), 0);
  }
  // Size outermost, groups innermost.
  EXPECT_EQ(train.front(), (BenchmarkScenario{100, 50, 2}));
  EXPECT_EQ(train[1], (BenchmarkScenario{100, 50, 4}));
  EXPECT_EQ(train.back(), (BenchmarkScenario{800, 85, 8}));
}

TEST(TuningBenchmark, RefusesValidationPointsThatWereTrained) {
  TuningBenchmarkOptions o;
  o.validate_sizes = {150, 400};
  EXPECT_THROW(CheckBenchmarkOptions(o), ArgumentError);
  o = {};
  o.validate_sparsities = {70};
  EXPECT_THROW(CheckBenchmarkOptions(o), ArgumentError);
  o = {};
  o.validate_groups = {4};
  EXPECT_THROW(CheckBenchmarkOptions(o), ArgumentError);
  o = {};
  o.train_sizes = {};
  EXPECT_THROW(CheckBenchmarkOptions(o), ArgumentError);
  o = {};
  o.validate_sparsities = {100};
  EXPECT_THROW(CheckBenchmarkOptions(o), ArgumentError);
  o = {};
  o.backends = {"no-such-backend"};
  EXPECT_ANY_THROW(CheckBenchmarkOptions(o));
}

// Each refusal names the quantity, not the CLI's flag or command (the CLI adds those by the
// reason).
TEST(TuningBenchmark, RefusalsNameTheQuantityWithoutCommandLineSyntax) {
  std::vector<TuningBenchmarkOptions> cases(7);
  cases[0].validate_sizes = {400};
  cases[1].train_sizes = {};
  cases[2].validate_sparsities = {100};
  cases[3].steps = 0;
  cases[4].repetitions = 0;
  cases[5].training_repetitions = 0;
  cases[6].training_passes = 0;
  const std::vector<std::string> quantities = {
      "validation size",        "the training sizes",   "the validation sparsities",
      "the step count",         "the repetition count", "the training repetition count",
      "the training pass count"};
  for (size_t i = 0; i < cases.size(); ++i) {
    try {
      CheckBenchmarkOptions(cases[i]);
      ADD_FAILURE() << "case " << i << " was accepted";
    } catch (const ArgumentError& e) {
      const std::string m = e.what();
      EXPECT_EQ(e.reason(), "tuning-benchmark") << m;
      EXPECT_NE(m.find(quantities[i]), std::string::npos) << m;
      EXPECT_EQ(m.find("--"), std::string::npos) << m;
      EXPECT_EQ(m.find("gesim bench"), std::string::npos) << m;
    }
  }
}

TEST(TuningBenchmark, SummaryArithmetic) {
  // Slowdowns 0 %, 10 %, 2 %: mean 4, worst 10; baselines 50 %, 0 %, 100 %.
  const std::vector<ValidationRow> rows = {Row(2.0, 2.0, 3.0, true, 10.0),
                                           Row(1.0, 1.1, 1.0, false, 20.0),
                                           Row(5.0, 5.1, 10.0, false, 30.0)};
  const TuningBenchmarkSummary s = Summarise(rows, 12.0, 8);
  EXPECT_EQ(s.scenarios, 3);
  EXPECT_NEAR(s.mean_slowdown_percent, 4.0, 1e-9);
  EXPECT_NEAR(s.worst_slowdown_percent, 10.0, 1e-9);
  EXPECT_EQ(s.hits, 1);
  EXPECT_NEAR(s.hit_rate_percent, 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(s.baseline_mean_slowdown_percent, 50.0, 1e-9);
  EXPECT_NEAR(s.baseline_worst_slowdown_percent, 100.0, 1e-9);
  EXPECT_NEAR(s.mean_best_spread_percent, 100.0 * (2.0 + 1.0 + 5.0) / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.sweep_seconds, 60.0);
  EXPECT_NEAR(s.ratio_percent, 20.0, 1e-9);
  EXPECT_NEAR(s.break_even_steps, 8.0 * 20.0 / 25.0, 1e-9);
  EXPECT_TRUE(s.mean_target_met);
  EXPECT_TRUE(s.worst_target_met);
  EXPECT_TRUE(s.ratio_target_met);

  const TuningBenchmarkSummary slow = Summarise({Row(1.0, 1.2, 1.0, false, 1.0)}, 1.0, 4);
  EXPECT_FALSE(slow.mean_target_met);   // 20 % > 5 %
  EXPECT_FALSE(slow.worst_target_met);  // 20 % > 15 %
  EXPECT_FALSE(slow.ratio_target_met);  // 100 % > 25 %
  EXPECT_NEAR(slow.break_even_steps, 16.0, 1e-9);

  const TuningBenchmarkSummary none = Summarise({}, 1.0, 4);
  EXPECT_EQ(none.scenarios, 0);
  EXPECT_FALSE(none.mean_target_met);
  EXPECT_FALSE(none.ratio_target_met);
}

TEST(TuningBenchmark, BaselineSpreadsTheGroupsOverTheCores) {
  const exec::Configuration few = BaselineConfiguration({300, 60, 3}, 2);
  EXPECT_EQ(few.explicit_threads, 2);
  EXPECT_EQ(few.implicit_threads, 1);
  const exec::Configuration many = BaselineConfiguration({300, 60, 6}, 4);
  EXPECT_EQ(many.explicit_threads, 4);
  EXPECT_EQ(many.implicit_threads, 1);
  const exec::Configuration small = BaselineConfiguration({12, 60, 1}, 2);
  EXPECT_EQ(small.explicit_threads, 1);
  EXPECT_EQ(small.backend, "dense-small");
  EXPECT_EQ(small.implicit_threads, 1);  // dense-small has no thread control
}

TEST(TuningBenchmark, TinyGridRowsAndSummaryAgree) {
  const std::string folder = FreshTestFolder();
  TuningBenchmarkOptions o;
  o.train_sizes = {8, 16};
  o.train_sparsities = {40, 80};
  o.train_groups = {2, 4};
  o.validate_sizes = {12};
  o.validate_sparsities = {60};
  o.validate_groups = {1, 3};
  o.backends = {"dense-small", "sparse-klu"};
  o.max_threads = 2;
  o.steps = 2;
  o.repetitions = 2;
  o.training_repetitions = 1;
  o.training_min_seconds = 0.0;
  o.database = folder + "/bench.db";
  int lines = 0;
  o.progress = [&](const std::string&) { ++lines; };
  const TuningBenchmarkReport report = RunTuningBenchmark(o);
  ASSERT_FALSE(report.cancelled);
  EXPECT_GT(lines, 0);
  EXPECT_EQ(report.training.size(), 8u);
  ASSERT_EQ(report.rows.size(), 2u);

  int hits = 0;
  for (const auto& r : report.rows) {
    EXPECT_GT(r.configurations, 0);
    // The best is the lowest run of the sweep, the autotuned time one of its runs.
    EXPECT_LE(r.best_seconds, r.autotuned_seconds);
    EXPECT_GE(r.autotuned_slowdown_percent, 0.0);
    EXPECT_NEAR(r.autotuned_slowdown_percent, 100.0 * (r.autotuned_seconds / r.best_seconds - 1.0),
                1e-9);
    EXPECT_NEAR(r.baseline_slowdown_percent, 100.0 * (r.baseline_seconds / r.best_seconds - 1.0),
                1e-9);
    if (r.baseline_in_space) {
      EXPECT_GE(r.baseline_slowdown_percent, 0.0);
    }
    EXPECT_EQ(r.hit, r.autotuned == r.best);
    if (r.hit) {
      EXPECT_DOUBLE_EQ(r.autotuned_seconds, r.best_seconds);
    }
    EXPECT_GT(r.autotuned_predicted_seconds, 0.0);
    EXPECT_GE(r.best_spread_percent, 0.0);
    hits += r.hit ? 1 : 0;
    EXPECT_EQ(std::count(report.training.begin(), report.training.end(), r.scenario), 0);
  }
  EXPECT_EQ(report.rows[0].baseline.explicit_threads, 1);  // numSG = 1
  EXPECT_EQ(report.rows[1].baseline.explicit_threads, 2);  // numSG = 3 on 2 threads

  const TuningBenchmarkSummary again =
      Summarise(report.rows, report.summary.training_seconds, report.steps);
  EXPECT_EQ(report.summary.hits, hits);
  EXPECT_DOUBLE_EQ(report.summary.mean_slowdown_percent, again.mean_slowdown_percent);
  EXPECT_DOUBLE_EQ(report.summary.worst_slowdown_percent,
                   std::max(report.rows[0].autotuned_slowdown_percent,
                            report.rows[1].autotuned_slowdown_percent));
  EXPECT_DOUBLE_EQ(report.summary.sweep_seconds,
                   report.rows[0].sweep_seconds + report.rows[1].sweep_seconds);
  EXPECT_GT(report.summary.training_seconds, 0.0);

  // The database: training samples only at the training sizes and sparsities (the validation
  // points were never trained), and every normal run of both sweeps.
  store::Database db = store::Database::Open(o.database, ThisMachineFingerprint());
  const auto samples = db.TrainingSamples(false);
  ASSERT_FALSE(samples.empty());
  for (const auto& s : samples) {
    EXPECT_TRUE(s.size == 8 || s.size == 16) << s.size;
    EXPECT_TRUE(s.sparsity == 40 || s.sparsity == 80) << s.sparsity;
  }
  const auto runs = db.Runs({.mode = std::string("normal")});
  EXPECT_EQ(static_cast<int>(runs.size()),
            (report.rows[0].configurations + report.rows[1].configurations) * o.repetitions);

  const std::vector<Table> tables = TuningBenchmarkTables(report);
  ASSERT_EQ(tables.size(), 2u);
  EXPECT_EQ(tables[0].rows.size(), 2u);
  EXPECT_EQ(tables[0].rows[0].size(), tables[0].columns.size());
  EXPECT_FALSE(FormatTables(tables, TableFormat::kJson).empty());

  // The same database again: every run is stored already, and the report says so instead of
  // passing the near-zero sweep time off as a measurement.
  const TuningBenchmarkReport again_report = RunTuningBenchmark(o);
  int stored_notes = 0;
  for (const auto& note : again_report.notes) {
    if (note.find("already") != std::string::npos) ++stored_notes;
  }
  EXPECT_EQ(stored_notes, 2);  // one per validation scenario
  ASSERT_EQ(again_report.rows.size(), 2u);
  EXPECT_EQ(again_report.rows[0].best, report.rows[0].best);
}

// This process's temporary benchmark databases (and their WAL files) in the temp folder.
int TemporaryDatabases() {
  const std::string prefix = "gesim-bench-tuning-" + std::to_string(::getpid()) + "-";
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    if (entry.path().filename().string().rfind(prefix, 0) == 0) ++count;
  }
  return count;
}

TEST(TuningBenchmark, OneConfigurationIsAHitAndTheTemporaryDatabaseIsRemoved) {
  const int before = TemporaryDatabases();
  TuningBenchmarkOptions o;
  o.train_sizes = {8};
  o.train_sparsities = {40};
  o.train_groups = {2};
  o.validate_sizes = {10};
  o.validate_sparsities = {60};
  o.validate_groups = {1};
  o.backends = {"dense-small"};
  o.max_threads = 1;
  o.steps = 1;
  o.repetitions = 1;
  o.training_repetitions = 1;
  o.training_min_seconds = 0.0;
  const TuningBenchmarkReport report = RunTuningBenchmark(o);
  ASSERT_EQ(report.rows.size(), 1u);
  // One configuration only: the autotuner cannot miss it.
  EXPECT_EQ(report.rows[0].configurations, 1);
  EXPECT_TRUE(report.rows[0].hit);
  EXPECT_EQ(report.summary.hits, 1);
  EXPECT_DOUBLE_EQ(report.summary.worst_slowdown_percent, 0.0);
  EXPECT_EQ(TemporaryDatabases(), before);
}

}  // namespace
}  // namespace gesim::bench
