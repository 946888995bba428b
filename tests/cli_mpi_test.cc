// gesim sweep under mpirun (docs/scaling.md): the table of a study spread over 3 ranks equals the
// single-process one byte for byte, with fewer variants than ranks too, trajectories written by
// the ranks, a SIGTERM to the job that writes no table, and commands not yet spread over ranks
// refused. Skipped with the reason when mpirun is absent (label mpi).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gesim/run/study_testing.h"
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
    std::string command = "cd " + Quote(dir_.string()) + " && timeout -s KILL " +
                          std::to_string(timeout_s) + " mpirun -n " + std::to_string(ranks) +
                          " --oversubscribe --allow-run-as-root " + Quote(GESIM_CLI);
    for (const auto& a : args) command += " " + Quote(a);
    command += " >stdout.txt 2>stderr.txt </dev/null";
    const int status = std::system(command.c_str());
    CliResult r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.signalled = !WIFEXITED(status) || r.rc > 128;
    r.out = Slurp(dir_ / "stdout.txt");
    r.err = Slurp(dir_ / "stderr.txt");
    return r;
  }
};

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
  // Long variants (tEnd 50: 10000 steps each): the job is terminated while they run.
  std::string model = kModel;
  model.replace(model.find("tEnd: 1"), 7, "tEnd: 50");
  Write("long.yaml", model);
  std::filesystem::create_directories(Path("st"));
  Write("st/study.csv", "an earlier study's table\n");
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (timeout -s KILL 120 mpirun -n 3 --oversubscribe " +
      "--allow-run-as-root " + Quote(GESIM_CLI) +
      " sweep long.yaml --vary l=0.2:0.35:60 --out st 2>err.txt </dev/null & pid=$!; "
      "for i in $(seq 600); do [ -d st/.running ] && break; sleep 0.05; done; sleep 0.5; "
      "kill -TERM $pid; wait $pid; echo $? >rc.txt)";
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
  model.replace(model.find("tEnd: 1"), 7, "tEnd: 50");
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
  const CliResult r = Mpirun(2, {"run", "crank.yaml", "--out", "run"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("under mpirun only 'gesim sweep' runs over the ranks"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("usage error"), r.err.rfind("usage error")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("run")));
}

}  // namespace
}  // namespace gesim::testing
