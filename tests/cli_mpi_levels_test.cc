// gesim run --distribute levels under mpirun (docs/scaling.md, "Distributed levels"): a synthetic
// scenario's groups spread over 3 ranks give the one-process run's checksums bit for bit (forced,
// with a written DAG of three levels too); a tiny scenario does not pay and says so; a SIGTERM
// stops every rank after the same step; a mechanism is refused. Skipped with the reason when mpirun
// is absent (label mpi).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gesim/run/study_testing.h"
#include "shell_support.h"

namespace gesim::testing {
namespace {

bool HaveMpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

// Three levels: T, then A1..A4 after T, then B1 after A1 and A2, B2 after A3 and A4 (so
// solutions cross ranks after two levels), mixed sizes so the ranks' loads differ.
constexpr const char* kThreeLevels = R"(gesim: 1
name: three-levels
scenario: {dimT: 60, dimSG: 40, sparsity: 50, nIntIter: 2, pattern: random,
           routines: [solve, multiply, add], seed: 7}
groups:
  - {name: T, size: 60}
  - {name: A1, size: 50}
  - {name: A2, size: 30}
  - {name: A3, size: 45}
  - {name: A4, size: 20}
  - {name: B1, size: 35}
  - {name: B2, size: 25}
connections:
  - {from: T, to: A1}
  - {from: T, to: A2}
  - {from: T, to: A3}
  - {from: T, to: A4}
  - {from: A1, to: B1}
  - {from: A2, to: B1}
  - {from: A3, to: B2}
  - {from: A4, to: B2}
settings: {tEnd: 0.02, tIncr: 0.001}
)";

class CliMpiLevelsTest : public CliFolderTest {
 protected:
  void SetUp() override {
    if (!HaveMpirun()) GTEST_SKIP() << "mpirun not found: install openmpi-bin (scripts/bootstrap)";
    CliFolderTest::SetUp();
  }

  CliResult Mpirun(int ranks, const std::vector<std::string>& args, int timeout_s = 300) const {
    return RunCommand(
        "</dev/null mpirun -n " + std::to_string(ranks) + " --oversubscribe --allow-run-as-root",
        args, timeout_s);
  }

  nlohmann::json Summary(const std::string& dir) const {
    const std::string text = Slurp(Path(dir + "/summary.json"));
    EXPECT_FALSE(text.empty()) << dir;
    return text.empty() ? nlohmann::json() : nlohmann::json::parse(text);
  }

  // Each group's checksum as summary.json's text has it (17 digits: the double's bits).
  static std::vector<std::string> Checksums(const nlohmann::json& summary) {
    std::vector<std::string> out;
    for (const auto& g : summary["groups"]) out.push_back(g["checksum"].dump());
    return out;
  }

  void ExpectSameRun(const std::string& serial_dir, const std::string& ranks_dir) const {
    const nlohmann::json serial = Summary(serial_dir);
    const nlohmann::json ranks = Summary(ranks_dir);
    ASSERT_TRUE(serial.contains("groups") && ranks.contains("groups"));
    const std::vector<std::string> expected = Checksums(serial);
    ASSERT_FALSE(expected.empty());
    for (const std::string& c : expected) EXPECT_NE(c, "null");
    EXPECT_EQ(Checksums(ranks), expected);
    EXPECT_EQ(ranks["steps_completed"], serial["steps_completed"]);
    EXPECT_EQ(ranks["status"], "ok");
    // Every routine was called as often as in the one-process run (rank 0 gathered them all).
    for (std::size_t g = 0; g < serial["groups"].size(); ++g) {
      EXPECT_EQ(ranks["groups"][g]["routines"]["solve"]["calls"],
                serial["groups"][g]["routines"]["solve"]["calls"])
          << g;
    }
  }
};

// SIGTERM to every rank, as a batch system's cancel sends it ($pid: timeout, its child mpirun,
// mpirun's children the ranks). A SIGTERM to mpirun itself is Open MPI's to handle: it kills the
// ranks at once or after its odls_base_sigkill_timeout, and then they cannot say anything
// (docs/scaling.md).
constexpr const char* kTermEveryRank = "for m in $(pgrep -P $pid); do pkill -TERM -P $m; done; ";

TEST_F(CliMpiLevelsTest, ThreeRanksGiveTheSerialChecksumsBitForBit) {
  ASSERT_EQ(Gesim({"new", "scenario", "--numSG", "5", "--dimT", "80", "--dimSG", "60", "--tEnd",
                   "0.02", "-o", "s.yaml"})
                .rc,
            0);
  const CliResult one = Gesim({"run", "s.yaml", "--out", "serial", "--progress", "none"});
  ASSERT_EQ(one.rc, 0) << one.err;
  const CliResult three =
      Mpirun(3, {"run", "s.yaml", "--out", "ranks", "--progress", "none", "--distribute",
                 "levels-always", "--threads", "2x1", "--allow-oversubscription"});
  ASSERT_EQ(three.rc, 0) << three.err;
  ExpectSameRun("serial", "ranks");
  // Rank 0 alone reports: one closing line and one note.
  EXPECT_EQ(three.err.find("gesim run: scenario:"), three.err.rfind("gesim run: scenario:"))
      << three.err;
  EXPECT_NE(three.err.find("distributed levels"), std::string::npos) << three.err;
  const nlohmann::json d = Summary("ranks")["distribution"];
  EXPECT_EQ(d["ranks"], 3);
  EXPECT_EQ(d["distributed"], true);
  // The measured interconnect: a positive latency and a finite bandwidth.
  EXPECT_GT(d["interconnect"]["latency_us"].get<double>(), 0.0);
  EXPECT_GT(d["interconnect"]["bandwidth_MB_per_s"].get<double>(), 0.0);
  // Every group owned by a rank; the five subgroups over all three ranks.
  std::vector<int> owners = d["owners"].get<std::vector<int>>();
  ASSERT_EQ(owners.size(), 6u);
  std::vector<int> count(3, 0);
  for (int r : owners) {
    ASSERT_GE(r, 0);
    ASSERT_LT(r, 3);
    ++count[r];
  }
  for (int c : count) EXPECT_GT(c, 0);
  EXPECT_FALSE(Summary("serial").contains("distribution"));
}

TEST_F(CliMpiLevelsTest, AThreeLevelDagOverThreeRanksEqualsTheSerialRun) {
  Write("dag.yaml", kThreeLevels);
  const CliResult one = Gesim({"run", "dag.yaml", "--out", "serial", "--progress", "none"});
  ASSERT_EQ(one.rc, 0) << one.err;
  const CliResult three = Mpirun(3, {"run", "dag.yaml", "--out", "ranks", "--progress", "none",
                                     "--distribute", "levels-always"});
  ASSERT_EQ(three.rc, 0) << three.err;
  ExpectSameRun("serial", "ranks");
}

TEST_F(CliMpiLevelsTest, ATinyScenarioDoesNotPayAndRunsOnRankZero) {
  ASSERT_EQ(Gesim({"new", "scenario", "--numSG", "2", "--dimT", "4", "--dimSG", "4", "--tEnd",
                   "0.01", "-o", "tiny.yaml"})
                .rc,
            0);
  ASSERT_EQ(Gesim({"run", "tiny.yaml", "--out", "serial", "--progress", "none"}).rc, 0);
  const CliResult three = Mpirun(
      3, {"run", "tiny.yaml", "--out", "ranks", "--progress", "none", "--distribute", "levels"});
  ASSERT_EQ(three.rc, 0) << three.err;
  EXPECT_NE(three.err.find("distributed levels do not pay on 3 ranks"), std::string::npos)
      << three.err;
  EXPECT_NE(three.err.find("ran on rank 0 alone"), std::string::npos) << three.err;
  const nlohmann::json d = Summary("ranks")["distribution"];
  EXPECT_EQ(d["distributed"], false);
  EXPECT_LT(d["predicted"]["gain"].get<double>(), 1.1);
  ExpectSameRun("serial", "ranks");
}

// A SIGTERM to every rank; the step's all-reduce makes them stop after the same
// step, and rank 0 records the interrupted run (exit 1, status "stopped").
TEST_F(CliMpiLevelsTest, ATerminatedRunStopsEveryRankAfterTheSameStep) {
  ASSERT_EQ(Gesim({"new", "scenario", "--numSG", "4", "--dimT", "60", "--dimSG", "60", "--tEnd",
                   "100", "-o", "long.yaml"})
                .rc,
            0);
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (timeout -s KILL 120 mpirun -n 3 --oversubscribe " +
      "--allow-run-as-root " + Quote(GESIM_CLI) +
      " run long.yaml --out long --distribute levels-always --progress jsonl 2>err.txt "
      "</dev/null & pid=$!; "
      "for i in $(seq 1200); do grep -q progress err.txt 2>/dev/null && break; sleep 0.05; "
      "done; sleep 0.5; " +
      std::string(kTermEveryRank) + " wait $pid; echo $? >rc.txt)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  const std::string err = Slurp(Path("err.txt"));
  EXPECT_EQ(Slurp(Path("rc.txt")), "1\n") << err;
  EXPECT_NE(err.find("interrupted after"), std::string::npos) << err;
  const nlohmann::json summary = Summary("long");
  EXPECT_EQ(summary["status"], "stopped");
  EXPECT_GT(summary["steps_completed"].get<int>(), 0);
  EXPECT_LT(summary["steps_completed"].get<int>(), 100000);
}

TEST_F(CliMpiLevelsTest, AMechanismIsRefusedOnce) {
  Write("crank.yaml", run::fixture::kCentredSliderCrank);
  const CliResult r = Mpirun(2, {"run", "crank.yaml", "--out", "run", "--distribute", "levels"});
  EXPECT_EQ(r.rc, 2) << r.err;
  const std::string refusal = "--distribute levels is for synthetic scenarios";
  EXPECT_NE(r.err.find(refusal), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(refusal), r.err.rfind(refusal)) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("run")));
}

TEST_F(CliMpiLevelsTest, WithoutMpirunTheOptionChangesNothing) {
  ASSERT_EQ(Gesim({"new", "scenario", "--numSG", "3", "--dimT", "20", "--dimSG", "20", "--tEnd",
                   "0.01", "-o", "s.yaml"})
                .rc,
            0);
  ASSERT_EQ(Gesim({"run", "s.yaml", "--out", "serial", "--progress", "none"}).rc, 0);
  const CliResult r =
      Gesim({"run", "s.yaml", "--out", "plain", "--progress", "none", "--distribute", "levels"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Checksums(Summary("plain")), Checksums(Summary("serial")));
  EXPECT_FALSE(Summary("plain").contains("distribution"));
  EXPECT_EQ(Gesim({"run", "s.yaml", "--distribute", "ranks"}).rc, 2);
}

}  // namespace
}  // namespace gesim::testing
