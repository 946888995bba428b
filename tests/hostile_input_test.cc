// End-to-end tests of gesim against hostile input and hostile conditions (issue 16,
// docs/reliability.md): each runs the built binary on a reproducer of tests/data/hostile/ or on
// one generated here (the big ones), and checks that gesim refuses it with a located error,
// exits with the documented code and leaves no file that passes for a result.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "shell_support.h"

namespace gesim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Quote;
using testing::Slurp;

using Result = testing::CliResult;

class HostileInputTest : public testing::CliFolderTest {
 protected:
  // A reproducer of tests/data/hostile/, copied into the test's folder.
  std::string Data(const std::string& name) const {
    fs::copy_file(fs::path(GESIM_HOSTILE_DATA) / name, Path(name),
                  fs::copy_options::overwrite_existing);
    return name;
  }

  // circle.yaml with the constraint's `length: 1` (line 13) replaced by `length: "TEXT"`.
  std::string WithLength(const std::string& name, const std::string& text) const {
    std::string model = Slurp(fs::path(GESIM_HOSTILE_DATA) / "circle.yaml");
    const std::string from = "length: 1}";
    model.replace(model.find(from), from.size(), "length: \"" + text + "\"}");
    Write(name, model);
    return name;
  }
};

std::string Repeat(const std::string& piece, int count) {
  std::string out;
  for (int i = 0; i < count; ++i) out += piece;
  return out;
}

std::vector<json> JsonLines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '{') out.push_back(json::parse(line));  // throws if not JSON
  }
  return out;
}

// Point 1: these crashed `check` and `run` with SIGSEGV.
TEST_F(HostileInputTest, DeepExpressionsAreLocatedErrorsNotCrashes) {
  const std::vector<std::string> files = {
      WithLength("parentheses.yaml", Repeat("(", 19400) + "0.3" + Repeat(")", 19400)),
      WithLength("minuses.yaml", Repeat("-", 1000000) + "1"),
      WithLength("powers.yaml", Repeat("1^", 4900) + "1"),
      WithLength("abs.yaml", Repeat("abs(", 2400) + "1" + Repeat(")", 2400)),
      Data("deep-parentheses-201.yaml"),
      Data("power-chain.yaml"),
  };
  for (const std::string& file : files) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"check", file}, {"run", file, "--out", "out"}}) {
      const std::string& command = args[0];
      const Result r = Gesim(args);
      EXPECT_FALSE(r.signalled) << command << " " << file;
      EXPECT_EQ(r.rc, 3) << command << " " << file << "\n" << r.err.substr(0, 400);
      EXPECT_NE(r.err.find(file + ":13:"), std::string::npos) << r.err.substr(0, 400);
      EXPECT_NE(r.err.find("'on_circle'"), std::string::npos) << r.err.substr(0, 400);
      EXPECT_NE(r.err.find("split the expression"), std::string::npos) << r.err.substr(0, 400);
      EXPECT_LT(r.err.size(), 2000u) << "the message quotes the whole expression";
    }
  }
  EXPECT_FALSE(fs::exists(Path("out/summary.json")));
  // The deepest nesting the format allows still runs.
  ASSERT_EQ(Gesim({"check", WithLength("ok.yaml", Repeat("(", 200) + "1" + Repeat(")", 200))}).rc,
            0);
}

// Point 2: each of these passed `check`, then `run` died in JSON with half a result.
TEST_F(HostileInputTest, TextThatIsNotUtf8IsRefusedByCheckAndRun) {
  struct Case {
    std::string file;
    std::string where;  // FILE:LINE:COLUMN
  };
  const std::vector<Case> cases = {{"utf8-model-name.yaml", ":3:13:"},
                                   {"utf8-description.yaml", ":4:24:"},
                                   {"utf8-group-name.yaml", ":17:13:"},
                                   {"utf8-output-name.yaml", ":19:18:"}};
  for (const Case& c : cases) {
    Data(c.file);
    Result r = Gesim({"check", c.file});
    EXPECT_EQ(r.rc, 3) << c.file << "\n" << r.err;
    EXPECT_NE(r.err.find(c.file + c.where + " error: the byte 0x"), std::string::npos)
        << c.file << "\n"
        << r.err;
    EXPECT_NE(r.err.find("is not UTF-8 text; model files are UTF-8"), std::string::npos) << r.err;
    r = Gesim({"run", c.file, "--out", "out", "--db", "runs.db", "--progress=jsonl"});
    EXPECT_EQ(r.rc, 3) << c.file << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(Path("out/trajectory.csv"))) << c.file;
    EXPECT_FALSE(fs::exists(Path("out/summary.json"))) << c.file;
    EXPECT_FALSE(fs::exists(Path("runs.db"))) << c.file;
  }
}

// Point 2, the bytes the reader cannot see: a file name that is not UTF-8 goes into
// summary.json, the events and the database. The run completes, all of it valid JSON.
TEST_F(HostileInputTest, AFileNameThatIsNotUtf8StillGivesAWholeResult) {
  const std::string name = "circle-\xFF.yaml";
  fs::copy_file(fs::path(GESIM_HOSTILE_DATA) / "circle.yaml", Path(name));
  const Result r = Gesim({"run", name, "--out", "out", "--db", "runs.db", "--progress=jsonl"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto events = JsonLines(r.err);
  ASSERT_FALSE(events.empty()) << r.err;
  EXPECT_EQ(events.back()["event"], "done");
  EXPECT_EQ(events.back()["status"], "ok");
  const json summary = json::parse(Slurp(Path("out/summary.json")));
  EXPECT_EQ(summary["model"]["file"], "circle-\xEF\xBF\xBD.yaml");  // U+FFFD for the 0xFF
  EXPECT_TRUE(fs::exists(Path("out/trajectory.csv")));
  EXPECT_TRUE(fs::exists(Path("runs.db")));
}

// Point 2 and point 8: an I/O failure on --out (here trajectory.csv is a folder, which even
// root cannot replace with a file) fails the run with exit 1, leaves no summary.json of the
// earlier run beside the error, stores nothing, and the event stream still ends with `done`.
TEST_F(HostileInputTest, AnOutputFailureLeavesNoResultAndStoresNothing) {
  Data("circle.yaml");
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "out"}).rc, 0);
  ASSERT_TRUE(fs::exists(Path("out/summary.json")));
  fs::remove(Path("out/trajectory.csv"));
  fs::create_directories(Path("out/trajectory.csv"));
  const Result r = Gesim({"run", "circle.yaml", "--out", "out", "--db", "runs.db",
                          "--progress=jsonl", "--set", "tEnd=0.1"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("trajectory.csv: is a folder, not a regular file"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("out/summary.json"))) << "the earlier run's summary is left";
  EXPECT_TRUE(fs::is_directory(Path("out/trajectory.csv")));  // not ours to remove
  const auto events = JsonLines(r.err);
  ASSERT_FALSE(events.empty()) << r.err;
  EXPECT_EQ(events.back()["event"], "done");
  EXPECT_EQ(events.back()["status"], "error");
  // The trajectory is streamed: its path is refused when its file is opened, before any step.
  EXPECT_EQ(events.back()["steps_completed"], 0);
  EXPECT_FALSE(fs::exists(Path("runs.db"))) << "a run whose results failed was stored";
}

// Point 3: -o replaced a FIFO (and a device) with a regular file and a symbolic link with a
// file. Devices themselves are not tried here: a gesim without the fix would replace them.
TEST_F(HostileInputTest, OutputFilesAreRegularFilesOnly) {
  ASSERT_EQ(::mkfifo(Path("pipe.yaml").c_str(), 0600), 0);
  Result r = Gesim({"new", "four-bar", "-o", "pipe.yaml"}, 30);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("pipe.yaml: is a FIFO, not a regular file"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_fifo(Path("pipe.yaml")));

  fs::create_symlink("/dev/null", Path("null.yaml"));
  r = Gesim({"new", "four-bar", "-o", "null.yaml"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("null.yaml (a link to /dev/null): is a device"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_symlink(Path("null.yaml")));

  // A link to a regular file (or to none yet) is written through and stays a link.
  fs::create_directories(Path("models"));
  fs::create_symlink("models/four-bar.yaml", Path("latest.yaml"));
  r = Gesim({"new", "four-bar", "-o", "latest.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(Path("latest.yaml")));
  EXPECT_NE(Slurp(Path("models/four-bar.yaml")).find("name: four-bar"), std::string::npos);
  EXPECT_EQ(Gesim({"check", "latest.yaml"}).rc, 0);

  // plot -o and the files of run --out go the same way.
  Data("circle.yaml");
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "out"}).rc, 0);
  ASSERT_EQ(::mkfifo(Path("chart.svg").c_str(), 0600), 0);
  r = Gesim({"plot", "out", "-o", "chart.svg"}, 30);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("chart.svg: is a FIFO"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_fifo(Path("chart.svg")));
  fs::remove(Path("out/summary.json"));
  ASSERT_EQ(::mkfifo(Path("out/summary.json").c_str(), 0600), 0);
  r = Gesim({"run", "circle.yaml", "--out", "out"}, 30);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("summary.json: is a FIFO"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_fifo(Path("out/summary.json")));
  EXPECT_FALSE(fs::exists(Path("out/trajectory.csv"))) << "a trajectory without its summary";
}

// Point 7: `check /dev/zero` read forever, `check FIFO` could block forever, a huge file was
// read whole.
TEST_F(HostileInputTest, ModelFilesAreRegularAndBounded) {
  Result r = Gesim({"check", "/dev/zero"}, 30);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/zero: is not a regular file"), std::string::npos) << r.err;
  ASSERT_EQ(::mkfifo(Path("pipe.yaml").c_str(), 0600), 0);
  for (const char* command : {"check", "run"}) {
    r = Gesim({command, "pipe.yaml"}, 30);  // no writer: the old gesim blocked here
    EXPECT_EQ(r.rc, 1) << command << " " << r.err;
    EXPECT_NE(r.err.find("pipe.yaml: is not a regular file"), std::string::npos) << r.err;
  }
  {
    std::ofstream big(Path("big.yaml"), std::ios::binary);
    big << Slurp(fs::path(GESIM_HOSTILE_DATA) / "circle.yaml") << "#";
    const std::string chunk(1 << 20, 'x');
    for (int i = 0; i < 65; ++i) big << chunk;
  }
  r = Gesim({"check", "big.yaml"});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("big.yaml: error: the model file is larger than the limit of 64 MiB"),
            std::string::npos)
      << r.err;
  fs::remove(Path("big.yaml"));  // 65 MiB need not stay in the build tree
}

// Point 8: tIncr > tEnd ran to t = tIncr.
TEST_F(HostileInputTest, TimeStepPastTheEndIsIncoherent) {
  const std::string file = Data("tincr-past-tend.yaml");
  Result r = Gesim({"check", file});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find(file + ":20:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'settings': tIncr = 0.5 is larger than tEnd = 0.1"), std::string::npos)
      << r.err;
  Data("circle.yaml");
  r = Gesim({"run", "circle.yaml", "--out", "out", "--set", "tIncr=0.5"});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_FALSE(fs::exists(Path("out/summary.json")));
}

// Point 8: --min-time -1 was taken silently, 1e300 never ended.
TEST_F(HostileInputTest, BenchMinTimeOutOfRangeIsAUsageError) {
  Data("circle.yaml");
  for (const char* value : {"-1", "1e300", "3601", "nan", "inf"}) {
    const Result r = Gesim({"bench", "model", "circle.yaml", "--min-time", value}, 30);
    EXPECT_EQ(r.rc, 2) << value << "\n" << r.err;
    EXPECT_NE(r.err.find("--min-time"), std::string::npos) << r.err;
  }
  EXPECT_EQ(Gesim({"bench", "model", "circle.yaml", "--min-time", "0", "--repeat", "1"}).rc, 0);
}

// Point 8: `note` events came after `done`, which docs/cli.md says is last.
TEST_F(HostileInputTest, NotesComeBeforeDone) {
  Data("circle.yaml");
  const Result r = Gesim({"run", "circle.yaml", "--mode", "normal", "--db", "runs.db", "--threads",
                          "1x1", "--threads", "1x2", "--backend", "dense-small", "--repetitions",
                          "1", "--progress=jsonl"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto events = JsonLines(r.err);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back()["event"], "done");
  int notes = 0;
  for (const auto& e : events) notes += e["event"] == "note" ? 1 : 0;
  EXPECT_GE(notes, 1) << r.err;  // 1x2 with dense-small: I > 1 left out
}

// Point 8: SIGHUP (a closed terminal) ended gesim with exit 129; now it stops as SIGINT does:
// exit 1, a summary that says "stopped".
TEST_F(HostileInputTest, HangupStopsARunCleanly) {
  ASSERT_EQ(Gesim({"new", "scenario", "--numSG", "1", "--dimT", "2", "--dimSG", "2", "--tEnd",
                   "10000", "--tIncr", "0.001", "-o", "long.yaml"})
                .rc,
            0);
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (" + Quote(GESIM_CLI) +
      " run long.yaml --out out --progress=jsonl 2>err.txt & pid=$!; "
      "for i in $(seq 600); do grep -q '\"start\"' err.txt 2>/dev/null && break; sleep 0.05; "
      "done; kill -HUP $pid; wait $pid; echo $? >rc.txt)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  EXPECT_EQ(Slurp(Path("rc.txt")), "1\n") << Slurp(Path("err.txt"));
  EXPECT_NE(Slurp(Path("err.txt")).find("interrupted"), std::string::npos);
  EXPECT_EQ(json::parse(Slurp(Path("out/summary.json")))["status"], "stopped");
}

}  // namespace
}  // namespace gesim
