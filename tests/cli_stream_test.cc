// A mechanism's trajectory streamed to its file while `gesim run` goes (issue 17): memory that
// does not grow with the number of steps, --every and --levels keeping exactly the rows and
// columns asked for, and the files an interrupted run or a full disk leaves (none).
// gesim runs as a child process here (fork and exec), so that its peak memory (wait4's
// ru_maxrss), its file size limit and the signal it gets are its own.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "shell_support.h"

namespace gesim::testing {
namespace {

namespace fs = std::filesystem;

struct Child {
  int exit_code = -1;  // -1: killed by a signal
  int signal = 0;
  long max_rss_kb = 0;
};

class CliStreamTest : public CliFolderTest {
 protected:
  // Starts gesim with `args` in the test's folder, stdout and stderr to files; with
  // `file_size_limit` > 0 under that RLIMIT_FSIZE.
  pid_t Start(const std::vector<std::string>& args, long file_size_limit = 0) const {
    const pid_t pid = ::fork();
    if (pid != 0) return pid;
    if (::chdir(dir_.c_str()) != 0) ::_exit(120);
    if (!std::freopen("stdout.txt", "w", stdout) || !std::freopen("stderr.txt", "w", stderr)) {
      ::_exit(121);
    }
    if (file_size_limit > 0) {
      const rlimit limit{static_cast<rlim_t>(file_size_limit),
                         static_cast<rlim_t>(file_size_limit)};
      if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(122);
    }
    std::vector<std::string> argv_text = {GESIM_CLI};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(GESIM_CLI, argv.data());
    ::_exit(123);
  }

  // Waits for the child; one still running after `timeout_s` is killed (the test then fails
  // instead of hanging).
  static Child Wait(pid_t pid, int timeout_s = 120) {
    int status = 0;
    rusage usage{};
    Child c;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
    pid_t got = 0;
    while ((got = ::wait4(pid, &status, WNOHANG, &usage)) == 0 &&
           std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (got == 0) {
      ::kill(pid, SIGKILL);
      got = ::wait4(pid, &status, 0, &usage);
    }
    if (got != pid) return c;
    if (WIFEXITED(status)) c.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) c.signal = WTERMSIG(status);
    c.max_rss_kb = usage.ru_maxrss;
    return c;
  }

  Child Run(const std::vector<std::string>& args, long file_size_limit = 0) const {
    return Wait(Start(args, file_size_limit));
  }

  std::string Err() const { return Slurp(Path("stderr.txt")); }

  // The names in the results folder `out`.
  std::vector<std::string> Files(const std::string& out) const {
    std::vector<std::string> names;
    if (!fs::exists(Path(out))) return names;
    for (const auto& e : fs::directory_iterator(Path(out))) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  void NewFourBar() const {
    const CliResult r = Gesim({"new", "four-bar", "-o", "fb.yaml"});
    ASSERT_EQ(r.rc, 0) << r.err;
  }
};

std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

// 1e6 steps take no more memory than 1e5: the rows go to the file, not to memory. The
// trajectory keeps every 100th step of the positions (a 1e6-row CSV would take the disk's time,
// not the run's), which leaves the loop, the recording and the writer as they are for every row.
TEST_F(CliStreamTest, AMillionStepsRunInTheMemoryOfAHundredThousand) {
  NewFourBar();
  const std::vector<std::string> common = {"run", "fb.yaml",  "--set", "tEnd=1",     "--every",
                                           "100", "--levels", "q",     "--progress", "none"};
  std::vector<std::string> small = common, large = common;
  small.insert(small.end(), {"--set", "tIncr=1e-5", "--out", "small"});
  large.insert(large.end(), {"--set", "tIncr=1e-6", "--out", "large"});
  const Child a = Run(small);
  ASSERT_EQ(a.exit_code, 0) << Err();
  const Child b = Run(large);
  ASSERT_EQ(b.exit_code, 0) << Err();
  const auto summary = nlohmann::json::parse(Slurp(Path("large/summary.json")));
  EXPECT_EQ(summary["steps_completed"], 1000000);
  EXPECT_EQ(summary["trajectory"], "trajectory.csv");
  EXPECT_EQ(CsvRows(Slurp(Path("large/trajectory.csv"))).size(), 1u + 10001u);
  // Kept in memory, the million rows of the positions alone would be 1e6 x 5 x 8 bytes = 40 MB.
  EXPECT_LE(static_cast<double>(b.max_rss_kb), 1.3 * static_cast<double>(a.max_rss_kb) + 10240.0)
      << "1e5 steps: " << a.max_rss_kb << " kB, 1e6 steps: " << b.max_rss_kb << " kB";
}

// --every 7 over 100 steps keeps the steps 0, 7, ..., 98 and the last, 100; --levels q,a the
// positions and accelerations only.
TEST_F(CliStreamTest, EveryAndLevelsKeepExactlyTheRowsAndColumnsAskedFor) {
  NewFourBar();
  const Child c = Run({"run", "fb.yaml", "--set", "tEnd=0.1", "--set", "tIncr=0.001", "--every",
                       "7", "--levels", "a,q", "--progress", "none", "--out", "out"});
  ASSERT_EQ(c.exit_code, 0) << Err();
  const auto rows = CsvRows(Slurp(Path("out/trajectory.csv")));
  ASSERT_EQ(rows.size(), 1u + 16u);
  const auto& header = rows[0];
  EXPECT_EQ(header[0], "t");
  std::size_t q = 0, a = 0;
  for (std::size_t i = 1; i < header.size(); ++i) {
    const std::string level = header[i].substr(0, 2);
    EXPECT_TRUE(level == "q:" || level == "a:") << header[i];
    (level == "q:" ? q : a) += 1;
    if (level == "a:") {
      EXPECT_GT(q, 0u) << "the positions come first";
    }
  }
  EXPECT_EQ(q, a);
  EXPECT_GT(q, 0u);
  std::vector<int> steps;
  for (int s = 0; s <= 100; s += 7) steps.push_back(s);
  steps.push_back(100);
  for (std::size_t r = 0; r < steps.size(); ++r) {
    EXPECT_NEAR(std::stod(rows[r + 1][0]), steps[r] * 0.001, 1e-12) << "row " << r;
  }
  // The same through the model's settings, and --set.
  const Child d = Run({"run", "fb.yaml", "--set", "tEnd=0.1", "--set", "tIncr=0.001", "--set",
                       "trajectoryEvery=7", "--set", "trajectoryLevels=q,a", "--progress", "none",
                       "--out", "set"});
  ASSERT_EQ(d.exit_code, 0) << Err();
  EXPECT_EQ(Slurp(Path("set/trajectory.csv")), Slurp(Path("out/trajectory.csv")));
}

TEST_F(CliStreamTest, BadTrajectoryFlagsAreUsageErrors) {
  NewFourBar();
  EXPECT_EQ(Run({"run", "fb.yaml", "--every", "0"}).exit_code, 2);
  EXPECT_EQ(Run({"run", "fb.yaml", "--levels", "q,x"}).exit_code, 2);
  EXPECT_NE(Err().find("--levels"), std::string::npos) << Err();
  EXPECT_EQ(Run({"run", "fb.yaml", "--trajectory-format", "xlsx"}).exit_code, 2);
  EXPECT_EQ(Run({"run", "fb.yaml", "--set", "trajectoryFormat=xlsx"}).exit_code, 2);
  EXPECT_FALSE(fs::exists(Path("out")));
}

// Ctrl-C while the trajectory is being written: exit 1, summary.json says stopped, and neither
// a trajectory nor its temporary file is left.
TEST_F(CliStreamTest, AnInterruptedRunLeavesNoTrajectoryAndNoTemporaryFile) {
  NewFourBar();
  const pid_t pid = Start({"run", "fb.yaml", "--set", "tEnd=100", "--set", "tIncr=1e-5", "--every",
                           "10", "--progress", "none", "--out", "out"});
  // Until the temporary file has rows in it (its first buffer written: the run is in its
  // loop), at most 30 s.
  bool writing = false;
  for (int i = 0; i < 3000 && !writing; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (const auto& name : Files("out")) {
      std::error_code ec;
      writing = writing || (name.find(".tmp.") != name.npos &&
                            fs::file_size(Path("out/" + name), ec) > 0 && !ec);
    }
  }
  EXPECT_TRUE(writing) << "no temporary trajectory appeared";
  ::kill(pid, SIGINT);
  const Child c = Wait(pid, 30);
  EXPECT_EQ(c.exit_code, 1) << "signal " << c.signal << "; " << Err();
  EXPECT_NE(Err().find("interrupted after"), std::string::npos) << Err();
  EXPECT_EQ(Files("out"), std::vector<std::string>{"summary.json"});
  const auto summary = nlohmann::json::parse(Slurp(Path("out/summary.json")));
  EXPECT_EQ(summary["status"], "stopped");
  EXPECT_TRUE(summary["trajectory"].is_null());
}

// A file size limit (a full disk, as the process sees it) reached by the trajectory: exit 1, a
// message naming the file, and nothing in the results folder (no partial file, no temporary).
TEST_F(CliStreamTest, AFullDiskIsAClearErrorAndLeavesNoPartialFile) {
  NewFourBar();
  const Child c = Run({"run", "fb.yaml", "--set", "tEnd=1", "--set", "tIncr=1e-4", "--progress",
                       "none", "--out", "out"},
                      /*file_size_limit=*/256 * 1024);
  EXPECT_EQ(c.signal, 0) << "killed by a signal (SIGXFSZ?)";
  EXPECT_EQ(c.exit_code, 1) << Err();
  const std::string err = Err();
  EXPECT_NE(err.find("out/trajectory.csv: cannot write: the file size limit"), std::string::npos)
      << err;
  EXPECT_TRUE(Files("out").empty()) << Files("out").front();
}

}  // namespace
}  // namespace gesim::testing
