// End-to-end tests of the limits a run meets (issue 16): the thread limit, the memory estimate
// of `gesim check` and its refusal in `gesim run`, a signal during the set-up, and `gesim
// report` on a database it must only read. They run the built binary in a folder of their own.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "shell_support.h"

namespace gesim {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::Slurp;

using Result = testing::CliResult;

class CliLimitsTest : public testing::CliFolderTest {};

// 65536 threads crashed inside the OpenMP runtime; now a usage error before any thread starts.
TEST_F(CliLimitsTest, HugeThreadCountsAreRefusedWithAMessage) {
  ASSERT_EQ(Gesim({"new", "four-bar", "--t-end", "0.01", "-o", "fb.yaml"}).rc, 0);
  for (const char* threads : {"65536x1", "40000x1", "1x65536", "33x32"}) {
    const Result r = Gesim(
        {"run", "fb.yaml", "--threads", threads, "--allow-oversubscription", "--progress", "none"});
    EXPECT_EQ(r.rc, 2) << threads << ": " << r.err;
    EXPECT_NE(r.err.find("threads a configuration may use in all"), std::string::npos) << r.err;
  }
  std::string text = Slurp(dir_ / "fb.yaml");
  text += "config: {explicitThreads: 65536}\n";
  Write("many.yaml", text);
  const Result r = Gesim({"check", "many.yaml"});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("many.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("explicitThreads must be from 1 to 1024, not 65536"), std::string::npos)
      << r.err;
}

// The scenario was called coherent and grew past 9.5 GB: now check estimates it and
// says it does not fit, and run refuses it before generating anything.
TEST_F(CliLimitsTest, ARunTooLargeForTheMachineIsEstimatedAndRefused) {
  ASSERT_EQ(Gesim({"new", "scenario", "--dimT", "20000", "--dimSG", "20000", "--numSG", "50", "-o",
                   "big.yaml"})
                .rc,
            0);
  Result r = Gesim({"check", "big.yaml"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.out.find("big.yaml: coherent: synthetic scenario, 51 groups"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("big.yaml: estimate: 100 steps, memory about "), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("big.yaml: error: the run would need about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--allow-large"), std::string::npos) << r.err;
  r = Gesim({"check", "big.yaml", "--allow-large"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("warning: the run would need"), std::string::npos) << r.err;

  const auto start = std::chrono::steady_clock::now();
  r = Gesim({"run", "big.yaml", "--out", "out", "--progress", "none"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("the run would need about"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 10.0);  // refused, not generated
  EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json"));
  r = Gesim({"run", "big.yaml", "--mode", "normal", "--db", "big.db", "--progress", "none"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("the run would need about"), std::string::npos) << r.err;

  // A small one is estimated and runs.
  ASSERT_EQ(Gesim({"new", "scenario", "--numSG", "2", "--dimT", "12", "--dimSG", "10", "--tEnd",
                   "0.005", "-o", "small.yaml"})
                .rc,
            0);
  r = Gesim({"check", "small.yaml"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("small.yaml: estimate: 5 steps, memory about "), std::string::npos) << r.out;
}

// Ctrl-C while a scenario's matrices were generated was ignored for 30-80 s; now the run stops
// within a second and is reported as interrupted, as during the steps.
TEST_F(CliLimitsTest, ASignalDuringTheSetUpInterruptsTheRun) {
  // 400 groups: generating and warming up each takes milliseconds, all of them about 3.5 s on
  // the 2-core CI machine, longer under the sanitizers (the signal comes after 1 s, so that a
  // loaded machine has started gesim and its handler by then).
  Write("slow.yaml",
        "gesim: 1\nname: slow-setup\n"
        "scenario: {numSG: 400, dimT: 20, dimSG: 250, sparsity: 95, routines: [solve]}\n"
        "settings: {tEnd: 1, tIncr: 0.001}\n");
  const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (chdir(dir_.c_str()) != 0) _exit(100);
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(101);
    execl(GESIM_CLI, GESIM_CLI, "run", "slow.yaml", "--out", "out", "--progress", "none",
          static_cast<char*>(nullptr));
    _exit(102);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ASSERT_EQ(kill(child, SIGINT), 0);
  const auto signalled = std::chrono::steady_clock::now();
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  const std::string errors = Slurp(err);
  ASSERT_TRUE(WIFEXITED(status)) << errors;
  EXPECT_EQ(WEXITSTATUS(status), 1) << errors;
  EXPECT_LT(seconds, 1.0) << errors;
  EXPECT_NE(errors.find("slow.yaml: interrupted after 0 steps"), std::string::npos) << errors;
}

// report refused a read-only database and called a folder "no such database".
TEST_F(CliLimitsTest, ReportReadsWithoutWritingAndNamesAFolder) {
  ASSERT_EQ(Gesim({"new", "scenario", "--numSG", "2", "--dimT", "12", "--dimSG", "10", "--tEnd",
                   "0.005", "-o", "s.yaml"})
                .rc,
            0);
  ASSERT_EQ(Gesim({"run", "s.yaml", "--mode", "normal", "--db", "r.db", "--repetitions", "1",
                   "--threads", "1x1", "--progress", "none"})
                .rc,
            0);
  ASSERT_FALSE(fs::exists(dir_ / "r.db-wal"));
  const std::string before = Slurp(dir_ / "r.db");
  Result r = Gesim({"report", "--db", "r.db", "--table", "3"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("Table 3"), std::string::npos) << r.out;
  EXPECT_EQ(Slurp(dir_ / "r.db"), before);
  EXPECT_FALSE(fs::exists(dir_ / "r.db-wal"));
  EXPECT_FALSE(fs::exists(dir_ / "r.db-shm"));
  r = Gesim({"report", "--db", "."});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find(". is a folder, not a database"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gesim
