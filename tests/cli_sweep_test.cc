// gesim sweep end to end (docs/design-studies.md): the study of a slider-crank's rod length
// against the closed form, a variant's extremes against a direct `gesim run` of it, the designs,
// the threads, the plot and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gesim/run/study_testing.h"
#include "shell_support.h"

namespace gesim::testing {
namespace {

constexpr const char* kModel = run::fixture::kCentredSliderCrank;  // study_testing.h

// The CSV as rows of fields (no quoted commas in the columns read here but the reason, which is
// last but two of the fixed ones: fields are split outside quotes).
std::vector<std::vector<std::string>> Csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (char c : text) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      row.push_back(field);
      field.clear();
    } else if (c == '\n' && !quoted) {
      row.push_back(field);
      rows.push_back(row);
      row.clear();
      field.clear();
    } else {
      field += c;
    }
  }
  return rows;
}

int Column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

class CliSweepTest : public CliFolderTest {
 protected:
  void SetUp() override {
    CliFolderTest::SetUp();
    Write("crank.yaml", kModel);
  }
};

TEST_F(CliSweepTest, TheFailedAssembledBoundaryIsWhereTheClosedFormPutsIt) {
  const CliResult r = Gesim({"sweep", "crank.yaml", "--vary", "l=0.055:0.205:16", "--out", "st"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("16 variants (11 assembled, 5 failed)"), std::string::npos) << r.err;
  const auto rows = Csv(Slurp(Path("st/study.csv")));
  ASSERT_EQ(rows.size(), 17u);
  const auto& h = rows[0];
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double l = std::stod(rows[k][Column(h, "l")]);
    const std::string status = rows[k][Column(h, "status")];
    if (l < 0.1) {
      EXPECT_EQ(status, "failed") << l;
      EXPECT_EQ(rows[k][Column(h, "group")], "rod");
      const double t = std::stod(rows[k][Column(h, "time")]);
      const double t_star = std::asin(l / 0.1) / (2 * std::numbers::pi);
      EXPECT_GE(t, t_star - 0.01) << l;
      EXPECT_LE(t, t_star + 0.005 + 1e-12) << l;
      EXPECT_EQ(rows[k][Column(h, "piston:max")], "");
    } else {
      EXPECT_EQ(status, "assembled") << l;
      EXPECT_NEAR(std::stod(rows[k][Column(h, "piston:max")]), l + 0.1, 1e-12);
      EXPECT_NEAR(std::stod(rows[k][Column(h, "piston:min")]), l - 0.1, 1e-12);
    }
  }
  EXPECT_FALSE(std::filesystem::exists(Path("st/variants")));
  EXPECT_FALSE(std::filesystem::exists(Path("st/.running")));
}

TEST_F(CliSweepTest, AVariantsExtremesEqualADirectRunOfIt) {
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.2:0.4:3", "--vary", "tIncr=0.002:0.004:2",
                   "--out", "st"})
                .rc,
            0);
  const auto rows = Csv(Slurp(Path("st/study.csv")));
  ASSERT_EQ(rows.size(), 7u);
  const auto& h = rows[0];
  const auto& row = rows[4];  // l = 0.3, tIncr = 0.004
  const CliResult run = Gesim({"run", "crank.yaml", "--set", "l=" + row[Column(h, "l")], "--set",
                               "tIncr=" + row[Column(h, "tIncr")], "--out", "direct"});
  ASSERT_EQ(run.rc, 0) << run.err;
  const auto trajectory = Csv(Slurp(Path("direct/trajectory.csv")));
  const int c = Column(trajectory[0], "q:piston");
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    const double v = std::stod(trajectory[i][c]);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_EQ(trajectory.size(), 1u + 250u + 1u);  // header, t = 0, 250 steps
  EXPECT_EQ(std::stod(row[Column(h, "piston:min")]), lo);
  EXPECT_EQ(std::stod(row[Column(h, "piston:max")]), hi);
  EXPECT_EQ(row[Column(h, "piston:final")], trajectory.back()[c]);  // the same %.17g text
}

TEST_F(CliSweepTest, TheTableIsTheSameWithOneAndTwoThreads) {
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.055:0.205:8", "--vary", "r=0.08:0.12:3",
                   "--threads", "1", "--out", "one"})
                .rc,
            0);
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.055:0.205:8", "--vary", "r=0.08:0.12:3",
                   "--threads", "2", "--out", "two"})
                .rc,
            0);
  EXPECT_EQ(Slurp(Path("one/study.csv")), Slurp(Path("two/study.csv")));
  EXPECT_EQ(Slurp(Path("one/study.json")), Slurp(Path("two/study.json")));
}

TEST_F(CliSweepTest, LatinHypercubeHitsEachStratumOnceAndRepeatsWithItsSeed) {
  const std::vector<std::string> args = {"sweep",     "crank.yaml", "--vary",   "l=0.2:0.4",
                                         "--vary",    "r=0.05:0.1", "--design", "lhs",
                                         "--samples", "10",         "--seed",   "3"};
  auto first = args;
  first.insert(first.end(), {"--out", "a"});
  auto again = args;
  again.insert(again.end(), {"--out", "b"});
  ASSERT_EQ(Gesim(first).rc, 0);
  ASSERT_EQ(Gesim(again).rc, 0);
  EXPECT_EQ(Slurp(Path("a/study.csv")), Slurp(Path("b/study.csv")));
  const auto rows = Csv(Slurp(Path("a/study.csv")));
  ASSERT_EQ(rows.size(), 11u);
  std::set<int> l_strata, r_strata;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    l_strata.insert(static_cast<int>((std::stod(rows[k][1]) - 0.2) / 0.2 * 10));
    r_strata.insert(static_cast<int>((std::stod(rows[k][2]) - 0.05) / 0.05 * 10));
  }
  EXPECT_EQ(l_strata.size(), 10u);
  EXPECT_EQ(r_strata.size(), 10u);
  auto other = args;
  other.back() = "4";
  other.insert(other.end(), {"--out", "c"});
  ASSERT_EQ(Gesim(other).rc, 0);
  EXPECT_NE(Slurp(Path("a/study.csv")), Slurp(Path("c/study.csv")));
}

TEST_F(CliSweepTest, TrajectoriesAreKeptPerVariantWhenAsked) {
  ASSERT_EQ(
      Gesim({"sweep", "crank.yaml", "--vary", "l=0.05:0.3:2", "--trajectories", "--out", "st"}).rc,
      0);
  // Variant 0 (l = 0.05) failed: its summary records it, no trajectory; variant 1 assembled.
  EXPECT_TRUE(std::filesystem::is_regular_file(Path("st/variants/0/summary.json")));
  EXPECT_FALSE(std::filesystem::exists(Path("st/variants/0/trajectory.csv")));
  EXPECT_TRUE(std::filesystem::is_regular_file(Path("st/variants/1/trajectory.csv")));
  // A study without them removes the earlier study's.
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.05:0.3:2", "--out", "st"}).rc, 0);
  EXPECT_FALSE(std::filesystem::exists(Path("st/variants")));
}

TEST_F(CliSweepTest, VariantsRunTheBackendsChosenOnceForTheStudy) {
  // auto (the default, as gesim run's) is resolved once on the base model and every variant runs
  // its choice by name: no variant records a choice of its own (auto's "choice"), so the table
  // does not rest on each variant's timings. The crank's groups are small: auto's dense-small.
  for (const std::vector<std::string>& backend :
       {std::vector<std::string>{}, std::vector<std::string>{"--backend", "auto"}}) {
    std::vector<std::string> args = {"sweep",          "crank.yaml", "--vary", "l=0.3:0.3:1",
                                     "--trajectories", "--out",      "st"};
    args.insert(args.end(), backend.begin(), backend.end());
    ASSERT_EQ(Gesim(args).rc, 0);
    const std::string summary = Slurp(Path("st/variants/0/summary.json"));
    EXPECT_NE(summary.find("\"backend\": \"dense-small\""), std::string::npos) << summary;
    EXPECT_EQ(summary.find("\"choice\""), std::string::npos) << summary;
  }
  // A named backend is every variant's.
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.3:0.3:1", "--backend", "sparse-klu",
                   "--trajectories", "--out", "st"})
                .rc,
            0);
  const std::string summary = Slurp(Path("st/variants/0/summary.json"));
  EXPECT_NE(summary.find("\"backend\": \"sparse-klu\""), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"backend\": \"dense-small\""), std::string::npos) << summary;
}

TEST_F(CliSweepTest, PlotDrawsALineOrAHeatMapWithTheFailuresMarked) {
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.055:0.205:16", "--out", "one"}).rc, 0);
  CliResult r = Gesim({"plot", "one", "-o", "line.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  std::string svg = Slurp(Path("line.svg"));
  EXPECT_NE(svg.find("data-name=\"piston:max\""), std::string::npos);
  EXPECT_NE(svg.find("data-name=\"failed (5)\""), std::string::npos);
  r = Gesim({"plot", "one", "--y", "piston:min", "--y", "piston:max", "-o", "both.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  svg = Slurp(Path("both.svg"));
  EXPECT_NE(svg.find("data-name=\"piston:min\""), std::string::npos);
  EXPECT_NE(svg.find("data-name=\"piston:max\""), std::string::npos);
  ASSERT_EQ(Gesim({"sweep", "crank.yaml", "--vary", "l=0.055:0.205:4", "--vary", "r=0.08:0.12:3",
                   "--out", "two"})
                .rc,
            0);
  r = Gesim({"plot", "two", "--y", "piston:min", "-o", "map.png"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Slurp(Path("map.png")).substr(1, 3), "PNG");
  r = Gesim({"plot", "two", "--size", "640x400", "-o", "small.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(Slurp(Path("small.svg")).find("width=\"640\" height=\"400\""), std::string::npos);
  r = Gesim({"plot", "two", "--y", "piston:mean", "-o", "map.svg"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("piston:max"), std::string::npos) << r.err;  // the available columns
}

TEST_F(CliSweepTest, BadArgumentsAreUsageErrorsNamingThem) {
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--vary", "l=0.1:0.2:x", "--out", "st"}, "--vary l=0.1:0.2:x: COUNT 'x'"},
      {{"--vary", "l0.1:0.2:3", "--out", "st"}, "--vary l0.1:0.2:3: needs NAME=FROM:TO:COUNT"},
      {{"--vary", "q=1:2:3", "--out", "st"}, "--vary q=1:2:3: 'q' is neither"},
      {{"--vary", "onFailure=1:2:3", "--out", "st"}, "--vary onFailure=1:2:3: the setting"},
      {{"--vary", "l=0.1:0.2", "--out", "st"}, "a grid needs a COUNT"},
      {{"--vary", "l=0.1:0.2:3", "--vary", "l=0.3:0.4:2", "--out", "st"}, "varied twice"},
      {{"--vary", "l=0.1:0.2", "--design", "lhs", "--out", "st"}, "--design lhs needs --samples"},
      {{"--vary", "l=0.1:0.2:2", "--design", "sobol", "--out", "st"}, "--design must be grid"},
      {{"--vary", "l=0.1:0.2:2", "--seed", "3", "--out", "st"}, "--samples and --seed are for"},
      {{"--vary", "l=0.1:0.2:2"}, "--out DIR"},
      {{"--out", "st"}, "at least one --vary"},
      {{"--vary", "l=0.1:0.2:2", "--threads", "0", "--out", "st"}, "--threads"},
      {{"--vary", "l=0.1:0.2:2", "--limit", "valve=0:1", "--out", "st"},
       "--limit valve=0:1: crank.yaml has no output 'valve' (piston)"},
      {{"--vary", "l=0.1:0.2:2", "--limit", "piston=0:x", "--out", "st"},
       "--limit piston=0:x: MAX 'x' is not a number"},
      {{"--vary", "l=0.1:0.2", "--design", "lhs", "--samples", "1000001", "--out", "st"},
       "gesim sweep: a Latin hypercube of 1000001 samples has more than 1000000 points"},
      {{"--vary", "l=0.1:0.2:2", "--backend", "valve=auto", "--out", "st"},
       "gesim sweep: backend choice: "},
      {{"--vary", "l=0.1:0.2:2", "--backend", "no-such-backend", "--out", "st"},
       "gesim sweep: backend choice: "},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"sweep", "crank.yaml"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliResult r = Gesim(args);
    EXPECT_EQ(r.rc, 2) << c.expected << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(Path("st/study.csv")));
  }
}

TEST_F(CliSweepTest, AnIncoherentOrMissingModelIsRefusedBeforeAnyVariant) {
  Write("broken.yaml", std::string(kModel) + "bogus: [\n");
  CliResult r = Gesim({"sweep", "broken.yaml", "--vary", "l=0.1:0.2:2", "--out", "st"});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("broken.yaml:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("st")));
  r = Gesim({"sweep", "absent.yaml", "--vary", "l=0.1:0.2:2", "--out", "st"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("absent.yaml"), std::string::npos) << r.err;
}

TEST_F(CliSweepTest, CtrlCStopsBetweenVariantsAndWritesNoTable) {
  // Long variants (tEnd 50: 10000 steps each) after a few short failed ones, whose lines tell
  // the script that the study is under way.
  std::string model = kModel;
  model.replace(model.find("tEnd: 1"), 7, "tEnd: 50");
  Write("long.yaml", model);
  std::filesystem::create_directories(Path("st"));
  Write("st/study.csv", "an earlier study's table\n");
  ASSERT_TRUE(std::filesystem::exists(Path("st/study.csv")));
  const std::string script =
      "cd " + Quote(dir_.string()) + " && (" + Quote(GESIM_CLI) +
      " sweep long.yaml --vary l=0.05:0.35:200 --threads 2 --out st 2>err.txt & pid=$!; "
      "for i in $(seq 600); do grep -q 'variant 0 ' err.txt 2>/dev/null && break; sleep 0.05; "
      "done; kill -INT $pid; wait $pid; echo $? >rc.txt)";
  ASSERT_EQ(std::system(script.c_str()), 0);
  EXPECT_EQ(Slurp(Path("rc.txt")), "1\n") << Slurp(Path("err.txt"));
  EXPECT_NE(Slurp(Path("err.txt")).find("interrupted"), std::string::npos)
      << Slurp(Path("err.txt"));
  EXPECT_FALSE(std::filesystem::exists(Path("st/study.csv")));
  EXPECT_FALSE(std::filesystem::exists(Path("st/study.json")));
  EXPECT_FALSE(std::filesystem::exists(Path("st/.running")));
}

TEST_F(CliSweepTest, HelpDescribesTheCommandAndTheToolListsIt) {
  CliResult r = Gesim({"sweep", "--help"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("usage: gesim sweep"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--vary"), std::string::npos);
  EXPECT_NE(r.out.find("--limit"), std::string::npos);
  r = Gesim({"--help"});
  EXPECT_NE(r.out.find("  sweep FILE --vary"), std::string::npos) << r.out;
  r = Gesim({"swep"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("run, sweep, plot"), std::string::npos) << r.err;
}

// The Stewart workspace example of docs/design-studies.md, run line by line as a user would, so
// that the page cannot rot; its numbers are checked against the page's.
TEST_F(CliSweepTest, TheDocumentedStewartWorkspaceExampleRuns) {
  const std::string page = Slurp(GESIM_DOCS_DIR "/design-studies.md");
  const std::size_t marker = page.find("<!-- design-studies-doc-test:");
  ASSERT_NE(marker, std::string::npos) << "docs/design-studies.md lost its example";
  const std::size_t open = page.find("```sh\n", marker);
  const std::size_t close = page.find("\n```", open + 6);
  ASSERT_NE(close, std::string::npos);
  std::istringstream block(page.substr(open + 6, close - open - 6));
  int commands = 0;
  for (std::string line; std::getline(block, line);) {
    if (line.rfind("$ ", 0) != 0) continue;
    std::string command = line.substr(2);
    if (command.rfind("gesim ", 0) == 0) command = Quote(GESIM_CLI) + command.substr(5);
    const std::string shell =
        "cd " + Quote(dir_.string()) + " && " + command + " >doc-out.txt 2>doc-err.txt";
    const int status = std::system(shell.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << line << "\n"
                                                               << Slurp(Path("doc-err.txt"));
    ++commands;
  }
  EXPECT_EQ(commands, 5);
  EXPECT_NE(Slurp(Path("doc-err.txt")).find("wrote workspace.png"), std::string::npos);
  const auto rows = Csv(Slurp(Path("workspace/study.csv")));
  ASSERT_EQ(rows.size(), 64u);  // the header and 9 x 7 variants
  int failed = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    failed += rows[k][Column(rows[0], "status")] == "failed";
  }
  EXPECT_EQ(failed, 28);                                  // as the page says
  EXPECT_EQ(rows[21][Column(rows[0], "kind")], "limit");  // variant 20: heave 0.1, roll 30
}

}  // namespace
}  // namespace gesim::testing
