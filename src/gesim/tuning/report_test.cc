#include "gesim/tuning/report.h"

#include <gtest/gtest.h>

namespace gesim::tuning {
namespace {

store::TrainingSample Sample(const std::string& routine, const std::string& backend, int size,
                             int sparsity, int threads, double seconds, int concurrent = 1) {
  store::TrainingSample s;
  s.routine = routine;
  s.backend = backend;
  s.pattern = "random";
  s.size = size;
  s.sparsity = sparsity;
  s.implicit_threads = threads;
  s.concurrent = concurrent;
  s.seconds = seconds;
  return s;
}

TEST(Report, Table2PicksTheFastestFactorisationPlusSolve) {
  const std::vector<store::TrainingSample> samples = {
      // n = 100, 50 %: blis 30 + 5 us against klu 20 + 20 us: blis wins on the sum.
      Sample("factorisation", "dense-blis", 100, 50, 1, 30e-6),
      Sample("solve", "dense-blis", 100, 50, 1, 5e-6),
      Sample("factorisation", "sparse-klu", 100, 50, 1, 20e-6),
      Sample("solve", "sparse-klu", 100, 50, 1, 20e-6),
      // Two threads: klu unchanged, blis twice as fast on the factorisation.
      Sample("factorisation", "dense-blis", 100, 50, 2, 15e-6),
      Sample("solve", "dense-blis", 100, 50, 2, 5e-6),
      // A backend with one routine only is not compared; concurrency 2 is left out.
      Sample("factorisation", "dense-small", 100, 50, 1, 1e-6),
      Sample("factorisation", "sparse-klu", 100, 50, 1, 1e-9, 2),
      Sample("solve", "sparse-klu", 100, 50, 1, 1e-9, 2),
      Sample("multiply", "sparse-klu", 100, 50, 1, 1e-9),
  };
  const Table t = BestBackendTable(samples);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"1", "100", "50", "random", "dense-blis", "35.00",
                                                 "sparse-klu", "40.00", "2"}));
  EXPECT_EQ(t.rows[1][0], "2");
  EXPECT_EQ(t.rows[1][4], "dense-blis");
  EXPECT_EQ(t.rows[1][5], "20.00");
  EXPECT_EQ(t.rows[1][8], "1");
  EXPECT_TRUE(BestBackendTable({}).rows.empty());
  EXPECT_NE(BestBackendTable({}).notes[0].find("training mode"), std::string::npos);
  EXPECT_EQ(BestBackendTable({}).notes[0].find("--"), std::string::npos);  // no CLI syntax
}

store::RunRecord MakeRun(int64_t id, const std::string& mode, int e, const std::string& backend,
                         double seconds, const std::string& hash = "abcdef0123456789") {
  store::RunRecord r;
  r.id = id;
  r.key.model_hash = hash;
  r.key.mode = mode;
  r.key.configuration = "E=" + std::to_string(e) + " I=1 backend=" + backend + " gpus=0";
  r.model_name = hash == "abcdef0123456789" ? "scenario" : "other";
  r.explicit_threads = e;
  r.backend = backend;
  r.steps = 10;
  r.wall_seconds = seconds;
  return r;
}

TEST(Report, Table3RanksTheLowestTimeOfEachConfigurationPerModel) {
  std::vector<store::RunRecord> runs = {
      MakeRun(1, "normal", 1, "dense-small", 0.30),
      MakeRun(2, "normal", 1, "dense-small", 0.20),
      MakeRun(3, "normal", 2, "dense-small", 0.25),
      MakeRun(4, "normal", 2, "dense-blis", 0.10),
      MakeRun(5, "normal", 1, "dense-small", 9.0, "0123456789abcdef"),
  };
  runs.push_back(MakeRun(6, "normal", 2, "dense-blis", 0.01));
  runs.back().ok = false;  // a failed run does not count
  const Table t = LowestTimeTable(runs);
  ASSERT_EQ(t.rows.size(), 4u);
  // "other" sorts before "scenario" (by model name, then by time).
  EXPECT_EQ(t.rows[0][0], "other");
  EXPECT_EQ(t.rows[1][4], "E=2 I=1 dense-blis");
  EXPECT_EQ(t.rows[1][6], "0.1");
  EXPECT_EQ(t.rows[1][8], "1");
  EXPECT_EQ(t.rows[2][4], "E=1 I=1 dense-small");
  EXPECT_EQ(t.rows[2][5], "2");     // two runs
  EXPECT_EQ(t.rows[2][6], "0.2");   // the lowest
  EXPECT_EQ(t.rows[2][7], "0.25");  // the median
  EXPECT_EQ(t.rows[3][8], "3");

  EXPECT_EQ(RunsOfModel(runs, "other").size(), 1u);
  EXPECT_EQ(RunsOfModel(runs, "abcdef").size(), 5u);
  EXPECT_EQ(RunsOfModel(runs, "abc").size(), 0u);  // too short a prefix to be a hash
  EXPECT_EQ(RunsOfModel(runs, "").size(), runs.size());
}

TEST(Report, Table5ComparesTheLatestAutotunedRunWithTheNormalOptimum) {
  std::vector<store::RunRecord> runs = {
      MakeRun(1, "normal", 1, "dense-small", 0.20),
      MakeRun(2, "normal", 2, "dense-blis", 0.10),
      MakeRun(3, "autotuning", 2, "dense-small", 0.30),
      MakeRun(4, "autotuning", 2, "dense-blis", 0.11),
      MakeRun(5, "autotuning", 1, "dense-small", 1.0, "0123456789abcdef"),
  };
  runs[3].predicted_seconds = 0.12;
  runs[4].predicted_seconds = 0.5;
  const Table t = AutotunedTable(runs);
  ASSERT_EQ(t.rows.size(), 2u);
  const auto& row = t.rows[1];  // "scenario"
  EXPECT_EQ(row[0], "scenario");
  EXPECT_EQ(row[3], "E=2 I=1 dense-blis");  // the latest autotuned run (id 4)
  EXPECT_EQ(row[4], "0.12");
  EXPECT_EQ(row[5], "0.11");
  EXPECT_EQ(row[6], "9.1");  // (0.12 - 0.11) / 0.11
  EXPECT_EQ(row[7], "E=2 I=1 dense-blis");
  EXPECT_EQ(row[8], "0.1");
  EXPECT_EQ(row[9], "10.0");  // (0.11 - 0.10) / 0.10
  EXPECT_EQ(row[10], "yes");
  EXPECT_EQ(t.rows[0][7], "");  // "other" has no normal-mode runs
  EXPECT_EQ(t.rows[0][6], "-50.0");
}

TEST(Report, RecordsOfAnotherMachineAreNeverItsOptimum) {
  std::vector<store::RunRecord> runs = {
      MakeRun(1, "normal", 2, "dense-blis", 0.10),      // this machine's optimum
      MakeRun(2, "autotuning", 2, "dense-blis", 0.11),  // another machine's autotuned run
  };
  runs[0].machine_id = 1;
  runs[1].machine_id = 2;
  const Table t = AutotunedTable(runs);
  ASSERT_EQ(t.rows.size(), 1u);
  ASSERT_EQ(t.columns.front(), "machine");
  EXPECT_EQ(t.rows[0][0], "2");
  EXPECT_EQ(t.rows[0][8], "");  // no optimum: the normal-mode runs are machine 1's
  EXPECT_EQ(t.rows[0][11], "");

  const Table lowest = LowestTimeTable(runs);
  ASSERT_EQ(lowest.rows.size(), 2u);  // one row per machine, each rank 1
  EXPECT_EQ(lowest.rows[0].back(), "1");
  EXPECT_EQ(lowest.rows[1].back(), "1");

  // One machine's records alone: no machine column.
  runs[1].machine_id = 1;
  EXPECT_EQ(AutotunedTable(runs).columns.front(), "model");
}

}  // namespace
}  // namespace gesim::tuning
