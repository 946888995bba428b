// gesim sweep under mpirun (docs/scaling.md): the table of a study spread over 3 ranks equals the
// single-process one byte for byte, with fewer variants than ranks too, trajectories written by
// the ranks, a SIGTERM to every rank that writes no table, and commands not yet spread over ranks
// refused. Skipped with the reason when mpirun is absent (label mpi).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "gesim/run/study_testing.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "shell_support.h"

namespace gesim::testing {
namespace {

constexpr const char* kModel = run::fixture::kCentredSliderCrank;  // study_testing.h

bool HaveMpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

class CliMpiTest : public CliFolderTest {
 protected:
  void SetUp() override {
    if (!HaveMpirun()) GTEST_SKIP() << "mpirun not found: install openmpi-bin (scripts/bootstrap)";
    CliFolderTest::SetUp();
    Write("crank.yaml", kModel);
  }

  // `mpirun -n K gesim ARGS` in the test's folder; root may run it (containers, CI).
  CliResult Mpirun(int ranks, const std::vector<std::string>& args, int timeout_s = 300) const {
    return RunCommand(
        "</dev/null mpirun -n " + std::to_string(ranks) + " --oversubscribe --allow-run-as-root",
        args, timeout_s);
  }
};

// SIGTERM to every rank, as a batch system's cancel sends it ($pid: timeout, its child mpirun,
// mpirun's children the ranks). A SIGTERM to mpirun itself is Open MPI's to handle: it kills the
// ranks at once or after its odls_base_sigkill_timeout, and then they cannot say anything
// (docs/scaling.md).
constexpr const char* kTermEveryRank = "for m in $(pgrep -P $pid); do pkill -TERM -P $m; done; ";

TEST_F(CliMpiTest, ThreeRanksWriteTheSerialTableByteForByte) {
  const std::vector<std::string> study = {"sweep",           "crank.yaml", "--vary",
                                          "l=0.055:0.205:8", "--vary",     "r=0.08:0.12:3"};
  std::vector<std::string> serial = study;
  serial.insert(serial.end(), {"--out", "serial"});
  const CliResult one = Gesim(serial);
  ASSERT_EQ(one.rc, 0) << one.err;
  std::vector<std::string> ranks = study;
  ranks.insert(ranks.end(), {"--out", "ranks"});
  const CliResult three = Mpirun(3, ranks);
  ASSERT_EQ(three.rc, 0) << three.err;
  // Rank 0 alone reports: one closing line, as the serial study's.
  EXPECT_NE(three.err.find("24 variants"), std::string::npos) << three.err;
  EXPECT_EQ(three.err.find("24 variants"), three.err.rfind("24 variants")) << three.err;
  EXPECT_NE(three.err.find("failed"), std::string::npos) << three.err;
  const std::string csv = Slurp(Path("serial/study.csv"));
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(Slurp(Path("ranks/study.csv")), csv);
  EXPECT_EQ(Slurp(Path("ranks/study.json")), Slurp(Path("serial/study.json")));
  EXPECT_FALSE(std::filesystem::exists(Path("ranks/.running")));
  EXPECT_FALSE(std::filesystem::exists(Path("ranks/variants")));
}

TEST_F(CliMpiTest, AStudyWithFewerVariantsThanRanks) {
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.05:0.3:2", "--out", "serial"}).rc, 0);
  const CliResult r =
      Mpirun(3, {"sweep", "crank.yaml", "--vary", "l=0.05:0.3:2", "--out", "ranks"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Slurp(Path("ranks/study.csv")), Slurp(Path("serial/study.csv")));
  EXPECT_EQ(Slurp(Path("ranks/study.json")), Slurp(Path("serial/study.json")));
}

TEST_F(CliMpiTest, EachVariantsTrajectoryIsWrittenByTheRankThatRanIt) {
  ASSERT_EQ(
      Gesim({"sweep", "crank.yaml", "--vary", "l=0.15:0.3:5", "--trajectories", "--out", "serial"})
          .rc,
      0);
  const CliResult r = Mpirun(
      3, {"sweep", "crank.yaml", "--vary", "l=0.15:0.3:5", "--trajectories", "--out", "ranks"});
  ASSERT_EQ(r.rc, 0) << r.err;
  for (int k = 0; k < 5; ++k) {
    const std::string v = "/variants/" + std::to_string(k) + "/trajectory.csv";
    const std::string serial = Slurp(Path("serial" + v));
    ASSERT_FALSE(serial.empty()) << v;
    EXPECT_EQ(Slurp(Path("ranks" + v)), serial) << v;
  }
  EXPECT_EQ(Slurp(Path("ranks/study.csv")), Slurp(Path("serial/study.csv")));
}

TEST_F(CliMpiTest, ATerminatedStudyWritesNoTableAndLeavesNoStaleOne) {
  // Long variants (tEnd 500: 100 000 steps each): the job is terminated while they run.
  std::string model = kModel;
  model.replace(model.find("tEnd: 1"), 7, "tEnd: 500");
  Write("long.yaml", model);
  std::filesystem::create_directories(Path("st"));
  Write("st/study.csv", "an earlier study's table\n");
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (timeout -s KILL 120 mpirun -n 3 --oversubscribe " +
      "--allow-run-as-root " + Quote(GESIM_CLI) +
      " sweep long.yaml --vary l=0.2:0.35:60 --out st 2>err.txt </dev/null & pid=$!; "
      "for i in $(seq 600); do [ -d st/.running ] && break; sleep 0.05; done; sleep 0.5; "
      "" +
      std::string(kTermEveryRank) + " wait $pid; echo $? >rc.txt)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  // Interrupted, not killed: exit 1 and rank 0's message (the timeout's KILL would give 137).
  const std::string err = Slurp(Path("err.txt"));
  EXPECT_EQ(Slurp(Path("rc.txt")), "1\n") << err;
  EXPECT_NE(err.find("interrupted before every variant ran (60 in all); no table was written"),
            std::string::npos)
      << err;
  EXPECT_FALSE(std::filesystem::exists(Path("st/study.csv"))) << err;
  EXPECT_FALSE(std::filesystem::exists(Path("st/study.json")));
}

TEST_F(CliMpiTest, SigtermOnRankZeroStopsHandingOutWorkAndWritesNoTable) {
  std::string model = kModel;
  model.replace(model.find("tEnd: 1"), 7, "tEnd: 500");
  Write("long.yaml", model);
  // Rank 0 is the child of mpirun (under timeout) whose environment says
  // OMPI_COMM_WORLD_RANK=0.
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (timeout -s KILL 120 mpirun -n 3 --oversubscribe " +
      "--allow-run-as-root " + Quote(GESIM_CLI) +
      " sweep long.yaml --vary l=0.2:0.35:60 --out st 2>err.txt </dev/null & pid=$!; "
      "for i in $(seq 600); do [ -d st/.running ] && break; sleep 0.05; done; sleep 0.5; "
      "for m in $(pgrep -P $pid); do for p in $(pgrep -P $m); do "
      "tr '\\0' '\\n' </proc/$p/environ 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=0 && "
      "kill -TERM $p && echo $p >rank0.txt; done; done; "
      "wait $pid; echo $? >rc.txt)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  const std::string err = Slurp(Path("err.txt"));
  ASSERT_FALSE(Slurp(Path("rank0.txt")).empty()) << "rank 0 not found\n" << err;
  EXPECT_EQ(Slurp(Path("rc.txt")), "1\n") << err;
  EXPECT_NE(err.find("interrupted before every variant ran (60 in all); no table was written"),
            std::string::npos)
      << err;
  EXPECT_FALSE(std::filesystem::exists(Path("st/study.csv")));
  EXPECT_FALSE(std::filesystem::exists(Path("st/study.json")));
  EXPECT_FALSE(std::filesystem::exists(Path("st/.running")));
}

// A failure before the study starts is the same on every rank: reported once, by rank 0, and
// the job ends with its exit code rather than an MPI_Abort of every rank.
TEST_F(CliMpiTest, AUsageErrorOrAnIncoherentModelIsReportedOnceWithItsExitCode) {
  const auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
      ++n;
    }
    return n;
  };
  CliResult r = Mpirun(3, {"sweep", "crank.yaml", "--vary", "l=0.1:0.2:x", "--out", "st"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_EQ(count(r.err, "--vary l=0.1:0.2:x: COUNT 'x'"), 1) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
  r = Mpirun(3, {"sweep", "missing.yaml", "--vary", "l=0.1:0.2:2", "--out", "st"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_EQ(count(r.err, "missing.yaml"), 1) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
  std::string broken = kModel;
  broken.replace(broken.find("points: [A, B], length: r}"), 26, "points: [A, Q], length: r}");
  Write("broken.yaml", broken);
  r = Mpirun(3, {"sweep", "broken.yaml", "--vary", "l=0.1:0.2:2", "--out", "st"});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_EQ(count(r.err, "incoherent model; nothing was run"), 1) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
  r = Mpirun(2, {"sweep", "--help"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(count(r.out, "gesim sweep"), count(Gesim({"sweep", "--help"}).out, "gesim sweep"));
  EXPECT_FALSE(std::filesystem::exists(Path("st/study.csv")));
}

TEST_F(CliMpiTest, CommandsNotSpreadOverRanksAreRefusedOnce) {
  for (const std::string mode : {"simple", "autotuning"}) {
    const CliResult r = Mpirun(2, {"run", "crank.yaml", "--mode", mode, "--out", "run"});
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_NE(r.err.find("under mpirun only 'gesim sweep', 'gesim run --mode normal|training' "
                         "and 'gesim run --distribute levels' run over the ranks; run 'gesim "
                         "run' in " +
                         mode + " mode without mpirun"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("usage error"), r.err.rfind("usage error")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(Path("run")));
    EXPECT_FALSE(std::filesystem::exists(Path("gesim.db")));
  }
  const CliResult r = Mpirun(2, {"check", "crank.yaml"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("run 'gesim check' without mpirun"), std::string::npos) << r.err;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// As gesim sweep's: a failure before the sweep starts is reported once, with its exit code,
// without MPI_Abort, and nothing is stored.
TEST_F(CliMpiTest, ASetUpFailureOfASweepIsReportedOnceWithItsExitCode) {
  CliResult r = Mpirun(3, {"run", "missing.yaml", "--mode", "normal", "--db", "runs.db"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_EQ(Count(r.err, "missing.yaml"), 1) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
  r = Mpirun(3, {"run", "crank.yaml", "--mode", "normal", "--threads", "2y1", "--db", "runs.db"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_EQ(Count(r.err, "--threads takes EXPLICITxIMPLICIT"), 1) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
  std::string broken = kModel;
  broken.replace(broken.find("points: [A, B], length: r}"), 26, "points: [A, Q], length: r}");
  Write("broken.yaml", broken);
  r = Mpirun(3, {"run", "broken.yaml", "--mode", "training", "--db", "runs.db"});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_EQ(Count(r.err, "incoherent model; nothing was run"), 1) << r.err;
  EXPECT_EQ(r.err.find("MPI_ABORT"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("runs.db")));
  r = Mpirun(2, {"run", "--help"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Count(r.out, "gesim run"), Count(Gesim({"run", "--help"}).out, "gesim run"));
}

// The rows of a sweep's database that do not depend on timing: mode, configuration, repetition,
// steps, status and failure, one entry per stored run (a multiset: duplicates would show).
using Row = std::tuple<std::string, std::string, int, int, bool, std::string>;
std::multiset<Row> Rows(const std::filesystem::path& database) {
  const store::Database db =
      store::Database::OpenForReading(database.string(), tuning::ThisMachineFingerprint());
  std::multiset<Row> rows;
  for (const auto& r : db.Runs({})) {
    rows.insert({r.key.mode, r.key.configuration, r.key.repetition, r.steps, r.ok, r.failure});
  }
  return rows;
}

std::set<Row> Distinct(const std::multiset<Row>& rows) { return {rows.begin(), rows.end()}; }

// Two thread pairs x two backends x two repetitions: eight runs, of a mechanism.
const std::vector<std::string> kNormal = {
    "run", "crank.yaml", "--mode",      "normal",    "--threads",  "1x1",           "--threads",
    "2x1", "--backend",  "dense-small", "--backend", "sparse-klu", "--repetitions", "2"};

TEST_F(CliMpiTest, ANormalSweepOverThreeRanksStoresTheSerialRows) {
  std::vector<std::string> serial = kNormal;
  serial.insert(serial.end(), {"--db", "serial.db"});
  const CliResult one = Gesim(serial);
  ASSERT_EQ(one.rc, 0) << one.err;
  std::vector<std::string> ranks = kNormal;
  ranks.insert(ranks.end(), {"--db", "ranks.db"});
  const CliResult three = Mpirun(3, ranks);
  ASSERT_EQ(three.rc, 0) << three.err;
  const std::multiset<Row> rows = Rows(Path("serial.db"));
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(Distinct(rows).size(), 8u);
  EXPECT_EQ(Rows(Path("ranks.db")), rows);
  // Rank 0 alone reports: one closing line and one table, as the serial sweep.
  EXPECT_EQ(Count(three.err, "normal: 8 runs now, 0 stored already, 0 failed, of 8"), 1)
      << three.err;
  EXPECT_EQ(Count(three.err, "normal ["), 8) << three.err;
  EXPECT_EQ(Count(three.out, "best: "), 1) << three.out;
  // The same sweep again stores nothing: every run is found.
  const CliResult again = Mpirun(3, ranks);
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.err.find("normal: 0 runs now, 8 stored already"), std::string::npos) << again.err;
  EXPECT_EQ(Rows(Path("ranks.db")), rows);
}

// The training jobs' keys from the JSON progress lines.
std::set<std::string> JobKeys(const std::string& jsonl) {
  std::set<std::string> keys;
  const std::string field = "\"job\":\"";
  for (std::size_t at = jsonl.find(field); at != std::string::npos;
       at = jsonl.find(field, at + 1)) {
    const std::size_t from = at + field.size();
    keys.insert(jsonl.substr(from, jsonl.find('"', from) - from));
  }
  return keys;
}

// Samples without their times: routine, size, backend, implicit threads, concurrency, calls.
std::multiset<std::tuple<std::string, int, std::string, int, int, int>> Samples(
    const std::filesystem::path& database) {
  const store::Database db =
      store::Database::OpenForReading(database.string(), tuning::ThisMachineFingerprint());
  std::multiset<std::tuple<std::string, int, std::string, int, int, int>> samples;
  for (const auto& s : db.TrainingSamples(true)) {
    samples.insert({s.routine, s.size, s.backend, s.implicit_threads, s.concurrent, s.calls});
  }
  return samples;
}

TEST_F(CliMpiTest, ATrainingOverThreeRanksStoresTheSerialJobsAndSamples) {
  const std::vector<std::string> training = {
      "run", "crank.yaml", "--mode",      "training",  "--threads",  "1x1",        "--threads",
      "2x1", "--backend",  "dense-small", "--backend", "sparse-klu", "--progress", "jsonl"};
  std::vector<std::string> serial = training;
  serial.insert(serial.end(), {"--db", "serial.db"});
  const CliResult one = Gesim(serial);
  ASSERT_EQ(one.rc, 0) << one.err;
  std::vector<std::string> ranks = training;
  ranks.insert(ranks.end(), {"--db", "ranks.db"});
  const CliResult three = Mpirun(3, ranks);
  ASSERT_EQ(three.rc, 0) << three.err;
  const std::set<std::string> keys = JobKeys(one.err);
  EXPECT_EQ(keys.size(), 4u) << one.err;
  EXPECT_EQ(JobKeys(three.err), keys) << three.err;
  EXPECT_EQ(Count(three.err, "\"event\":\"job\""), 4) << three.err;
  const auto samples = Samples(Path("serial.db"));
  EXPECT_FALSE(samples.empty());
  EXPECT_EQ(Samples(Path("ranks.db")), samples);
  EXPECT_NE(three.out.find("4 jobs planned, 4 timed now"), std::string::npos) << three.out;
  const CliResult again = Mpirun(3, ranks);
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.out.find("4 jobs planned, 0 timed now (0 samples), 4 stored already"),
            std::string::npos)
      << again.out;
  EXPECT_EQ(Samples(Path("ranks.db")), samples);
}

// SIGKILL to rank 1 while the sweep runs (mpirun then ends the job): what rank 0 stored stays,
// once each, and the same command resumes to exactly the full set.
TEST_F(CliMpiTest, ASweepKilledOnOneRankResumesToExactlyTheFullSet) {
  std::string model = kModel;
  model.replace(model.find("tEnd: 1"), 7, "tEnd: 400");  // 80 000 steps a run
  Write("long.yaml", model);
  const std::string args =
      " run long.yaml --mode normal --threads 1x1 --backend dense-small --backend sparse-klu "
      "--repetitions 12 --db runs.db";
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (timeout -s KILL 200 mpirun -n 3 --oversubscribe " +
      "--allow-run-as-root " + Quote(GESIM_CLI) + args +
      " >out.txt 2>err.txt </dev/null & pid=$!; "
      "for i in $(seq 2000); do grep -q 'normal \\[3/' err.txt 2>/dev/null && break; "
      "sleep 0.05; done; "
      "for m in $(pgrep -P $pid); do for p in $(pgrep -P $m); do "
      "tr '\\0' '\\n' </proc/$p/environ 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=1 && "
      "kill -KILL $p && echo $p >rank1.txt; done; done; "
      "wait $pid; echo $? >rc.txt)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  const std::string err = Slurp(Path("err.txt"));
  ASSERT_FALSE(Slurp(Path("rank1.txt")).empty()) << "rank 1 not found\n" << err;
  EXPECT_NE(Slurp(Path("rc.txt")), "0\n") << err;
  const std::multiset<Row> stored = Rows(Path("runs.db"));
  EXPECT_GE(stored.size(), 3u) << err;
  EXPECT_LT(stored.size(), 24u) << err;  // killed before the end
  EXPECT_EQ(Distinct(stored).size(), stored.size());

  const CliResult resumed = RunCommand(
      "</dev/null mpirun -n 3 --oversubscribe --allow-run-as-root",
      {"run", "long.yaml", "--mode", "normal", "--threads", "1x1", "--backend", "dense-small",
       "--backend", "sparse-klu", "--repetitions", "12", "--db", "runs.db"},
      300);
  ASSERT_EQ(resumed.rc, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(24 - stored.size()) + " runs now, " +
                             std::to_string(stored.size()) + " stored already"),
            std::string::npos)
      << resumed.err;
  const std::multiset<Row> full = Rows(Path("runs.db"));
  EXPECT_EQ(full.size(), 24u);
  EXPECT_EQ(Distinct(full).size(), 24u);
  for (const Row& row : stored) EXPECT_EQ(full.count(row), 1u);
  std::set<std::pair<std::string, int>> jobs;
  for (const Row& row : full) jobs.insert({std::get<1>(row), std::get<2>(row)});
  EXPECT_EQ(jobs.size(), 24u);  // 2 configurations x 12 repetitions, each once
}

// SIGTERM to every rank of the job while the sweep runs: no new job is handed out, the
// ones under way stop and are not stored, every rank exits, rank 0 says how to resume (exit 1);
// the same command then stores exactly the rest.
TEST_F(CliMpiTest, ATerminatedSweepStoresNoUnfinishedRunAndResumes) {
  std::string model = kModel;
  model.replace(model.find("tEnd: 1"), 7, "tEnd: 400");
  Write("long.yaml", model);
  const std::vector<std::string> args = {
      "run",         "long.yaml", "--mode",     "normal",        "--threads", "1x1",  "--backend",
      "dense-small", "--backend", "sparse-klu", "--repetitions", "12",        "--db", "runs.db"};
  std::string command;
  for (const auto& a : args) command += " " + Quote(a);
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (timeout -s KILL 200 mpirun -n 3 --oversubscribe " +
      "--allow-run-as-root " + Quote(GESIM_CLI) + command +
      " >out.txt 2>err.txt </dev/null & pid=$!; "
      "for i in $(seq 2000); do grep -q 'normal \\[2/' err.txt 2>/dev/null && break; "
      "sleep 0.05; done; " +
      std::string(kTermEveryRank) + " wait $pid; echo $? >rc.txt)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  const std::string err = Slurp(Path("err.txt"));
  EXPECT_EQ(Slurp(Path("rc.txt")), "1\n") << err;
  EXPECT_NE(err.find("long.yaml: interrupted; every finished run is in runs.db: run the same "
                     "command again to resume"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("MPI_ABORT"), std::string::npos) << err;
  const std::multiset<Row> stored = Rows(Path("runs.db"));
  EXPECT_GE(stored.size(), 2u) << err;
  EXPECT_LT(stored.size(), 24u) << err;
  EXPECT_EQ(Distinct(stored).size(), stored.size());
  for (const Row& row : stored) EXPECT_TRUE(std::get<4>(row)) << std::get<5>(row);  // none cut
  const CliResult resumed = Mpirun(3, args);
  ASSERT_EQ(resumed.rc, 0) << resumed.err;
  const std::multiset<Row> full = Rows(Path("runs.db"));
  EXPECT_EQ(full.size(), 24u);
  EXPECT_EQ(Distinct(full).size(), 24u);
}

// Ranks on two kinds of machines (this one pretending, through GESIM_TEST_RANK_CPU, that ranks 1
// and 2 run on another CPU): each run is stored under the machine that timed it, the sweep is
// the serial one over both, a second run finds every job stored whichever machine ran it, and
// autotuning here refuses samples that only the other machine made, naming it.
TEST_F(CliMpiTest, RanksOnAnotherKindOfMachineAreRecordedAsThatMachine) {
  std::vector<std::string> serial = kNormal;
  serial.insert(serial.end(), {"--db", "serial.db"});
  ASSERT_EQ(Gesim(serial).rc, 0);
  std::vector<std::string> args = kNormal;
  args.insert(args.end(), {"--db", "two.db"});
  // An MPMD job: rank 0 as it is, ranks 1 and 2 through env(1) with the other CPU's name.
  std::string first =
      "</dev/null mpirun --oversubscribe --allow-run-as-root -n 1 " + Quote(GESIM_CLI);
  for (const auto& a : args) first += " " + Quote(a);
  first += " : -n 2 env GESIM_TEST_RANK_CPU='Other CPU'";
  const CliResult two = RunCommand(first, args, 300);
  ASSERT_EQ(two.rc, 0) << two.err;
  const store::Database db =
      store::Database::OpenForReading(Path("two.db").string(), tuning::ThisMachineFingerprint());
  const std::vector<store::RunRecord> here = db.Runs({});
  const std::vector<store::RunRecord> all = db.Runs({.this_machine_only = false});
  EXPECT_EQ(all.size(), 8u);
  EXPECT_GE(here.size(), 1u);              // rank 0's own jobs
  EXPECT_LE(here.size(), all.size() - 2);  // ranks 1 and 2 took one job each at least
  const std::vector<store::MachineFingerprint> foreign = db.ForeignMachines();
  ASSERT_EQ(foreign.size(), 1u);
  EXPECT_EQ(foreign[0].cpu_model, "Other CPU");
  std::multiset<Row> rows;
  for (const auto& r : all) {
    rows.insert({r.key.mode, r.key.configuration, r.key.repetition, r.steps, r.ok, r.failure});
  }
  EXPECT_EQ(rows, Rows(Path("serial.db")));
  const CliResult again = RunCommand(first, args, 300);
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.err.find("normal: 0 runs now, 8 stored already"), std::string::npos) << again.err;

  // Samples of the other machine only: autotuning here refuses them unless allowed.
  const CliResult trained = RunCommand(
      "</dev/null mpirun -n 3 --oversubscribe --allow-run-as-root env "
      "GESIM_TEST_RANK_CPU='Other CPU'",
      {"run", "crank.yaml", "--mode", "training", "--threads", "1x1", "--db", "other.db"}, 300);
  ASSERT_EQ(trained.rc, 0) << trained.err;
  CliResult r =
      Gesim({"run", "crank.yaml", "--mode", "autotuning", "--threads", "1x1", "--db", "other.db"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("the training samples come only from other machines ('Other CPU'"),
            std::string::npos)
      << r.err;
  r = Gesim({"run", "crank.yaml", "--mode", "autotuning", "--threads", "1x1", "--db", "other.db",
             "--allow-foreign"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("predicting from other machines' training samples"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace gesim::testing
