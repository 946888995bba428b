// What the end-to-end tests share: reading a file whole, quoting an argument for the shell that
// runs the built binary, and a fixture that gives each test its own folder and runs gesim there.
// A test target that uses the fixture defines GESIM_CLI (the binary) and GESIM_TEST_TMP.
#ifndef GESIM_TESTS_SHELL_SUPPORT_H_
#define GESIM_TESTS_SHELL_SUPPORT_H_

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gesim::testing {

inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// 'arg' for /bin/sh, with every ' inside written as '\''.
inline std::string Quote(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

#if defined(GESIM_CLI) && defined(GESIM_TEST_TMP)

struct CliResult {
  int rc = -1;
  bool signalled = false;  // killed by a signal (a crash, or the timeout) rather than exiting
  std::string out;         // stdout
  std::string err;         // stderr
};

// Each test works in GESIM_TEST_TMP/SUITE.TEST, made empty before it starts.
class CliFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(GESIM_TEST_TMP) /
           (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }

  // Runs `prefix` (a launcher and its options, with any redirection of stdin: "</dev/null
  // mpirun -n 3"; "" for none) then gesim with `args` in the test's folder, stdout and stderr to
  // stdout.txt and stderr.txt there; `timeout_s` ends a command that would block forever, so
  // that a regression fails the test instead of hanging it.
  CliResult RunCommand(const std::string& prefix, const std::vector<std::string>& args,
                       int timeout_s) const {
    std::string command = "cd " + Quote(dir_.string()) + " && timeout -s KILL " +
                          std::to_string(timeout_s) + " " + prefix + (prefix.empty() ? "" : " ") +
                          Quote(GESIM_CLI);
    for (const auto& a : args) command += " " + Quote(a);
    command += " >stdout.txt 2>stderr.txt";
    const int status = std::system(command.c_str());
    CliResult r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    // The shell reports a child killed by signal N as exit 128 + N.
    r.signalled = !WIFEXITED(status) || r.rc > 128;
    r.out = Slurp(dir_ / "stdout.txt");
    r.err = Slurp(dir_ / "stderr.txt");
    return r;
  }

  // Runs gesim with `args` in the test's folder (RunCommand without a launcher).
  CliResult Gesim(const std::vector<std::string>& args, int timeout_s = 600) const {
    return RunCommand("", args, timeout_s);
  }

  std::filesystem::path Path(const std::string& name) const { return dir_ / name; }

  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
  }

  std::filesystem::path dir_;
};

#endif  // GESIM_CLI && GESIM_TEST_TMP

}  // namespace gesim::testing

#endif  // GESIM_TESTS_SHELL_SUPPORT_H_
