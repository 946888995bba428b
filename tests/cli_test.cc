// End-to-end tests of the gesim command-line tool: they run the built binary in a temporary
// folder and check its exit codes, messages and files (docs/cli.md).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "gesim/model/model.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"
#include "shell_support.h"

namespace gesim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Result = testing::CliResult;

using testing::Quote;
using testing::Slurp;

class CliTest : public testing::CliFolderTest {};

// The trajectory.csv columns, read independently of the output module.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  std::string cell;
  while (std::getline(header, cell, ',')) csv.names.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    while (std::getline(s, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

std::vector<json> JsonLines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(json::parse(line));  // throws when not JSON
  return out;
}

// The value of a point or vector of the model at one row: from the CSV for an unknown, from the
// model for a fixed one.
std::vector<double> Element(const model::Model& m, const Csv& csv, const std::vector<double>& row,
                            const std::string& name) {
  const model::Point* p = m.FindPoint(name);
  if (p == nullptr) p = m.FindVector(name);
  EXPECT_NE(p, nullptr) << name;
  if (p == nullptr) return {};
  std::vector<double> v;
  for (int k = 0; k < m.dimension; ++k) {
    if (p->fixed) {
      v.push_back(p->at[static_cast<std::size_t>(k)].value);
    } else {
      const int c = csv.Column("q:" + name + "." + "xyz"[k]);
      EXPECT_GE(c, 0) << name;
      v.push_back(c >= 0 ? row[static_cast<std::size_t>(c)] : NAN);
    }
  }
  return v;
}

std::vector<double> Operand(const model::Model& m, const Csv& csv, const std::vector<double>& row,
                            const model::Operand& o) {
  if (o.is_vector()) return Element(m, csv, row, o.vector);
  auto to = Element(m, csv, row, o.to);
  const auto from = Element(m, csv, row, o.from);
  for (std::size_t k = 0; k < to.size(); ++k) to[k] -= from[k];
  return to;
}

double Norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// Recomputes every output of the model from the trajectory's coordinates and compares it with
// the output columns gesim wrote: two independent routes to the same number.
int CrossCheckOutputs(const model::Model& m, const Csv& csv) {
  int checked = 0;
  for (const auto& o : m.outputs) {
    const int c = csv.Column("q:" + o.name);
    EXPECT_GE(c, 0) << o.name;
    if (c < 0) continue;
    for (const auto& row : csv.rows) {
      const double written = row[static_cast<std::size_t>(c)];
      double expected = NAN;
      if (o.kind == model::Output::Kind::kDistance) {
        auto d = Element(m, csv, row, o.points[1]);
        const auto a = Element(m, csv, row, o.points[0]);
        for (std::size_t k = 0; k < d.size(); ++k) d[k] -= a[k];
        expected = Norm(d);
      } else if (o.kind == model::Output::Kind::kCoordinate) {
        expected = Element(m, csv, row, o.point)[static_cast<std::size_t>(o.axis)];
      } else {
        const auto a = Operand(m, csv, row, o.a);
        const auto b = Operand(m, csv, row, o.b);
        if (m.dimension == 2) {
          expected = std::atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]);
          // The same angle up to whole turns.
          const double turns = std::round((written - expected) / (2.0 * M_PI));
          expected += turns * 2.0 * M_PI;
        } else {
          double dot = 0.0;
          for (int k = 0; k < 3; ++k) dot += a[k] * b[k];
          expected = std::acos(dot / (Norm(a) * Norm(b)));
        }
      }
      EXPECT_NEAR(written, expected, 1e-9 * std::max(1.0, std::abs(expected)))
          << o.name << " at t = " << row[0];
      ++checked;
    }
  }
  return checked;
}

TEST_F(CliTest, StewartNewCheckRunPlot) {
  Result r = Gesim({"new", "stewart", "--t-end", "0.05", "-o", "stewart.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  ASSERT_TRUE(fs::exists(Path("stewart.yaml")));

  r = Gesim({"check", "stewart.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  // "stewart.yaml: coherent: N coordinates, 7 groups, DAG depth 2", then the estimate's line
  const std::string first = r.out.substr(0, r.out.find('\n') + 1);
  EXPECT_EQ(r.out.find("stewart.yaml: estimate: ", first.size()), first.size()) << r.out;
  const std::string head = "stewart.yaml: coherent: ";
  const std::string tail = " coordinates, 7 groups, DAG depth 2\n";
  ASSERT_EQ(first.rfind(head, 0), 0u) << r.out;
  ASSERT_GT(first.size(), head.size() + tail.size()) << r.out;
  ASSERT_EQ(first.substr(first.size() - tail.size()), tail) << r.out;
  const int coordinates = std::stoi(first.substr(head.size()));

  r = Gesim({"run", "stewart.yaml", "--out", "out"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json summary = json::parse(Slurp(Path("out/summary.json")));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["steps"], 50);  // tEnd 0.05 / tIncr 0.001
  EXPECT_EQ(summary["steps_completed"], 50);
  EXPECT_EQ(summary["coordinates"], coordinates);
  EXPECT_EQ(summary["model"]["name"], "stewart");
  EXPECT_EQ(summary["groups"].size(), 7u);
  EXPECT_EQ(summary["groups"][0]["level"], 0);
  for (std::size_t g = 1; g < 7; ++g) {
    EXPECT_EQ(summary["groups"][g]["level"], 1);
    EXPECT_EQ(summary["groups"][g]["predecessors"].size(), 1u);
  }
  EXPECT_LE(summary["max_constraint_residual"].get<double>(), 1e-10);
  EXPECT_EQ(summary["failures_total"], 0);
  EXPECT_EQ(summary["configuration"]["explicit_threads"], 1);
  EXPECT_GT(summary["timings"]["steps_per_second"].get<double>(), 0.0);
  EXPECT_GE(summary["machine"]["logical_cores"].get<int>(), 1);

  const Csv csv = ReadCsv(Path("out/trajectory.csv"));
  const std::size_t outputs = summary["outputs"].size();
  EXPECT_EQ(outputs, 6u);  // six leg lengths
  ASSERT_EQ(csv.names.size(), 1 + 3 * (coordinates + outputs));
  EXPECT_EQ(csv.names[0], "t");
  const std::size_t block = coordinates + outputs;
  for (std::size_t i = 0; i < block; ++i) {
    const std::string name = csv.names[1 + i].substr(2);
    EXPECT_EQ(csv.names[1 + i], "q:" + name);
    EXPECT_EQ(csv.names[1 + block + i], "v:" + name);
    EXPECT_EQ(csv.names[1 + 2 * block + i], "a:" + name);
  }
  ASSERT_EQ(csv.rows.size(), 51u);
  for (std::size_t r2 = 0; r2 < csv.rows.size(); ++r2) {
    ASSERT_EQ(csv.rows[r2].size(), csv.names.size());
    EXPECT_NEAR(csv.rows[r2][0], 0.001 * static_cast<double>(r2), 1e-12);
  }

  // Leg lengths |B_i - A_i| from the coordinates equal the leg length outputs.
  const model::Model m = model::LoadModel(Path("stewart.yaml").string());
  EXPECT_EQ(CrossCheckOutputs(m, csv), 6 * 51);
  // The leg extension rate is (B - A) . B' / |B - A| with A fixed.
  for (const auto& o : m.outputs) {
    const int c = csv.Column("v:" + o.name);
    ASSERT_GE(c, 0);
    for (const auto& row : csv.rows) {
      const auto b = Element(m, csv, row, o.points[1]);
      const auto a = Element(m, csv, row, o.points[0]);
      double rate = 0.0;
      for (int k = 0; k < 3; ++k) {
        rate += (b[k] - a[k]) * row[csv.Column("v:" + o.points[1] + "." + "xyz"[k])];
      }
      rate /= Norm({b[0] - a[0], b[1] - a[1], b[2] - a[2]});
      EXPECT_NEAR(row[c], rate, 1e-9) << o.name;
    }
  }

  r = Gesim({"plot", "out", "-o", "legs.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string svg = Slurp(Path("legs.svg"));
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  int series = 0;
  for (std::size_t i = svg.find("<polyline"); i != std::string::npos;
       i = svg.find("<polyline", i + 1), ++series) {
    const std::size_t start = svg.find(" points=\"", i) + 9;
    const std::string points = svg.substr(start, svg.find('"', start) - start);
    EXPECT_EQ(std::count(points.begin(), points.end(), ','), 51);
  }
  EXPECT_EQ(series, 6);  // every output by default
  EXPECT_NE(svg.find("q:leg1_length"), std::string::npos);
}

TEST_F(CliTest, FourBarNewCheckRunPlot) {
  Result r = Gesim({"new", "four-bar", "--t-end", "0.1", "-o", "fb.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"check", "fb.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n') + 1),
            "fb.yaml: coherent: 4 coordinates, 2 groups, DAG depth 2\n");  // B, C

  r = Gesim({"run", "fb.yaml"});  // default folder: out/<model name>
  ASSERT_EQ(r.rc, 0) << r.err;
  ASSERT_TRUE(fs::exists(Path("out/four-bar/trajectory.csv")));
  const json summary = json::parse(Slurp(Path("out/four-bar/summary.json")));
  EXPECT_EQ(summary["steps"], 100);
  const Csv csv = ReadCsv(Path("out/four-bar/trajectory.csv"));
  EXPECT_EQ(csv.rows.size(), 101u);
  for (const char* name : {"q:B.x", "q:B.y", "q:C.x", "q:C.y", "v:C.y", "a:B.x"}) {
    EXPECT_GE(csv.Column(name), 0) << name;
  }
  const model::Model m = model::LoadModel(Path("fb.yaml").string());
  EXPECT_EQ(CrossCheckOutputs(m, csv), static_cast<int>(m.outputs.size()) * 101);
  // The links keep their lengths: |B - A| = crank, |C - D| = rocker (A, D fixed).
  const auto* crank = m.FindConstraint("crank_length");
  ASSERT_NE(crank, nullptr);
  for (const auto& row : csv.rows) {
    const auto a = Element(m, csv, row, crank->points[0]);
    const auto b = Element(m, csv, row, crank->points[1]);
    EXPECT_NEAR(Norm({b[0] - a[0], b[1] - a[1]}), crank->length.value, 1e-10);
  }

  // --set tEnd=0.01 with tIncr = 0.001: 10 steps, 11 rows.
  r = Gesim({"run", "fb.yaml", "--out", "short", "--set", "tEnd=0.01"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(ReadCsv(Path("short/trajectory.csv")).rows.size(), 11u);
  EXPECT_EQ(json::parse(Slurp(Path("short/summary.json")))["steps"], 10);

  r = Gesim({"plot", "out/four-bar", "--y", "C.y", "--y", "v:C.y", "-o", "c.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string svg = Slurp(Path("c.svg"));
  EXPECT_NE(svg.find("data-name=\"q:C.y\""), std::string::npos);
  EXPECT_NE(svg.find("data-name=\"v:C.y\""), std::string::npos);
}

// A point sliding on the unit circle: x = x0 + rate t. Past x = 1 there is no solution.
constexpr const char* kCircle = R"(gesim: 1
name: circle
dimension: 2
parameters:
  - {name: x0, value: 0.6}
  - {name: rate, value: 0.1}
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [x0, 0.9]}
constraints:
  - {name: on_circle, kind: distance, points: [A, B], length: 1}
drivers:
  - {name: drive_x, kind: coordinate, point: B, axis: x, law: {type: linear, value: x0, rate: rate}}
outputs:
  - {name: height, kind: coordinate, point: B, axis: y}
settings: {tEnd: 0.2, tIncr: 0.01}
)";

TEST_F(CliTest, SetChangesSettingsAndParameters) {
  Write("circle.yaml", kCircle);
  Result r = Gesim({"run", "circle.yaml", "--out", "a", "--set", "tEnd=0.05"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(ReadCsv(Path("a/trajectory.csv")).rows.size(), 6u);
  EXPECT_EQ(json::parse(Slurp(Path("a/summary.json")))["steps"], 5);

  r = Gesim({"run", "circle.yaml", "--out", "b", "--set", "x0=0", "--set", "tIncr=0.05"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv csv = ReadCsv(Path("b/trajectory.csv"));
  ASSERT_EQ(csv.rows.size(), 5u);  // 0.2 / 0.05 steps + 1
  // x0 = 0: B.x = 0.1 t and B.y = sqrt(1 - x^2).
  const double x = 0.1 * csv.rows[4][0];
  EXPECT_NEAR(csv.rows[4][csv.Column("q:B.x")], x, 1e-12);
  EXPECT_NEAR(csv.rows[4][csv.Column("q:height")], std::sqrt(1 - x * x), 1e-12);

  r = Gesim({"run", "circle.yaml", "--set", "L9=1"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("'L9' is neither a setting"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(x0, rate)"), std::string::npos) << r.err;
  r = Gesim({"run", "circle.yaml", "--set", "tEnd=soon"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--set tEnd"), std::string::npos) << r.err;
}

TEST_F(CliTest, NumericalFailureStopsWithExitOneAndNoTrajectory) {
  Write("circle.yaml", kCircle);
  // x = 0.95 + t leaves the circle after t = 0.05.
  fs::create_directories(Path("out"));
  Write("out/trajectory.csv", "t\n0\n");  // left by an earlier run
  Result r = Gesim({"run", "circle.yaml", "--out", "out", "--set", "x0=0.95", "--set", "rate=1"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("circle.yaml: error: group '"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(step "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("out/trajectory.csv")));  // neither partial nor stale
  const json summary = json::parse(Slurp(Path("out/summary.json")));
  EXPECT_EQ(summary["status"], "stopped");
  EXPECT_TRUE(summary["trajectory"].is_null());
  EXPECT_EQ(summary["failures_total"], 1);
  const int step = summary["failures"][0]["step"];
  EXPECT_GE(step, 5);
  EXPECT_LE(step, 6);
  EXPECT_EQ(summary["steps_completed"], step);
  for (const auto& entry : fs::directory_iterator(Path("out"))) {
    EXPECT_EQ(entry.path().filename(), "summary.json");  // no temporary files either
  }
}

TEST_F(CliTest, OnFailureContinueRecordsFailuresInTheSummary) {
  Write("circle.yaml", kCircle);
  Result r = Gesim({"run", "circle.yaml", "--out", "out", "--set", "x0=0.95", "--set", "rate=1",
                    "--on-failure", "continue"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  const json summary = json::parse(Slurp(Path("out/summary.json")));
  EXPECT_EQ(summary["status"], "failures");
  EXPECT_EQ(summary["steps_completed"], 20);
  EXPECT_GE(summary["failures_total"].get<int>(), 10);  // t = 0.06 ... 0.2: x > 1
  const json& first = summary["failures"][0];
  EXPECT_EQ(first["group"], summary["groups"][0]["name"]);
  EXPECT_NEAR(first["time"].get<double>(), 0.01 * first["step"].get<int>(), 1e-12);
  EXPECT_NE(first["kind"], "none");
  EXPECT_FALSE(first["message"].get<std::string>().empty());
  EXPECT_EQ(ReadCsv(Path("out/trajectory.csv")).rows.size(), 21u);  // every step, failed ones too
  EXPECT_EQ(summary["trajectory"], "trajectory.csv");
  // The same through the settings key.
  r = Gesim({"run", "circle.yaml", "--out", "out2", "--set", "x0=0.95", "--set", "rate=1", "--set",
             "onFailure=continue"});
  EXPECT_EQ(r.rc, 0) << r.err;
}

TEST_F(CliTest, ProgressJsonlEventsParse) {
  Write("circle.yaml", kCircle);
  Result r = Gesim({"run", "circle.yaml", "--out", "out", "--progress=jsonl", "--set", "x0=0.95",
                    "--set", "rate=1", "--on-failure", "continue"});
  ASSERT_EQ(r.rc, 0) << r.err;
  std::vector<json> events = JsonLines(r.err);  // every line is JSON
  ASSERT_GE(events.size(), 3u) << r.err;
  // x0 = 0.95 moves B far from its guess: the check's warning is an event, before the start.
  ASSERT_EQ(events.front()["event"], "diagnostic") << r.err;
  EXPECT_EQ(events.front()["severity"], "warning");
  EXPECT_EQ(events.front()["file"], "circle.yaml");
  EXPECT_EQ(events.front()["element"], "B");
  EXPECT_NE(events.front()["message"].get<std::string>().find("assembled"), std::string::npos);
  while (!events.empty() && events.front()["event"] == "diagnostic") events.erase(events.begin());
  ASSERT_GE(events.size(), 3u) << r.err;
  EXPECT_EQ(events.front()["event"], "start");
  EXPECT_EQ(events.front()["model"], "circle");
  EXPECT_EQ(events.front()["steps"], 20);
  EXPECT_EQ(events.back()["event"], "done");
  EXPECT_EQ(events.back()["status"], "failures");
  EXPECT_EQ(events.back()["steps_completed"], 20);
  EXPECT_EQ(events.back()["out"], "out");
  int failures = 0;
  for (const auto& e : events) {
    if (e["event"] == "failure") {
      ++failures;
      EXPECT_TRUE(e.contains("group") && e.contains("step") && e.contains("t"));
    } else if (e["event"] == "progress") {
      EXPECT_LE(e["step"].get<int>(), 20);
      EXPECT_GE(e["remaining_s"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(failures, events.back()["failures"].get<int>());
  EXPECT_GE(failures, 10);

  r = Gesim({"run", "circle.yaml", "--out", "out", "--progress=none"});
  ASSERT_EQ(r.rc, 0);
  EXPECT_EQ(r.err.find("{\"event\""), std::string::npos);
  r = Gesim({"run", "circle.yaml", "--progress=fancy"});
  EXPECT_EQ(r.rc, 2);
}

TEST_F(CliTest, IncoherentModelExitsThreeNamingTheLine) {
  std::string text = kCircle;
  // Line 11 (1-based) is the constraint; make it name a point that does not exist.
  const std::string good = "points: [A, B], length: 1";
  text.replace(text.find(good), good.size(), "points: [A, Q], length: 1");
  Write("bad.yaml", text);
  Result r = Gesim({"check", "bad.yaml"});
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("bad.yaml:11:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Q"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");

  r = Gesim({"run", "bad.yaml", "--out", "out"});
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("bad.yaml:11:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("out/trajectory.csv")));

  Write("broken.yaml", "gesim: 1\nname: x\npoints: [\n");  // malformed YAML
  r = Gesim({"check", "broken.yaml"});
  EXPECT_EQ(r.rc, 3);
  EXPECT_EQ(r.err.rfind("broken.yaml:", 0), 0u) << r.err;  // FILE:LINE[:COLUMN]: error:
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(r.err[12]))) << r.err;
  EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
}

TEST_F(CliTest, UnreadableFileExitsOne) {
  Result r = Gesim({"check", "missing.yaml"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  r = Gesim({"run", "missing.yaml"});
  EXPECT_EQ(r.rc, 1);
  fs::create_directories(Path("folder.yaml"));
  r = Gesim({"check", "folder.yaml"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("folder.yaml: is a folder"), std::string::npos) << r.err;
  Write("circle.yaml", kCircle);
  Write("taken", "a file, not a folder");
  r = Gesim({"run", "circle.yaml", "--out", "taken"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("taken: cannot create the output folder"), std::string::npos) << r.err;
  r = Gesim({"plot", "nowhere", "-o", "x.svg"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("nowhere/trajectory.csv"), std::string::npos) << r.err;
}

TEST_F(CliTest, UsageErrorsExitTwo) {
  Write("circle.yaml", kCircle);
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"frobnicate"},
      {"run", "circle.yaml", "--bogus"},
      {"run"},
      {"run", "circle.yaml", "--mode", "fastest"},
      {"run", "circle.yaml", "--threads", "2"},
      {"run", "circle.yaml", "--threads", "1x1", "--threads", "2x1"},  // simple mode: one pair
      {"run", "circle.yaml", "--mode", "normal", "--threads", "9x9"},  // above the cores
      {"run", "circle.yaml", "--on-failure", "maybe"},
      {"new", "no-such-mechanism", "-o", "x.yaml"},
      {"new", "four-bar", "--no-such-parameter", "1", "-o", "x.yaml"},
      {"new", "scenario", "--numSG", "many", "-o", "x.yaml"},
      {"report"},
      {"report", "--db", "x.db", "--table", "4"},
      {"report", "--db", "x.db", "--format", "xml"},
      {"bench", "tuning", "--format", "xml"},
      {"bench", "solvers", "--format", "xml"},
      {"bench", "no-such-benchmark"},
      {"bench", "model", "circle.yaml", "--steps", "zero"},
      {"check"},
  };
  for (const auto& args : cases) {
    const Result r = Gesim(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.rc, 2) << joined << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << joined;
  }
  EXPECT_NE(Gesim({"run", "circle.yaml", "--bogus"}).err.find("'--bogus'"), std::string::npos);
  EXPECT_NE(Gesim({"run", "circle.yaml", "--mode", "fastest"})
                .err.find("modes: simple, normal, training, autotuning"),
            std::string::npos);
  EXPECT_NE(Gesim({"bench", "no-such-benchmark"}).err.find("no-such-benchmark"), std::string::npos);
}

TEST_F(CliTest, PlotNamesColumnsAndWritesSvgOrPng) {
  Write("circle.yaml", kCircle);
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "out"}).rc, 0);
  Result r = Gesim({"plot", "out", "--y", "nope", "-o", "x.svg"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("no column 'q:nope'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("q:B.x"), std::string::npos) << r.err;  // lists what there is
  r = Gesim({"plot", "out", "-o", "x.pdf"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("FILE.svg or FILE.png"), std::string::npos) << r.err;
  r = Gesim({"plot", "out", "--size", "big", "-o", "x.png"});
  EXPECT_EQ(r.rc, 2);
  r = Gesim({"plot", "out"});  // default: out/plot.svg, the outputs
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(Slurp(Path("out/plot.svg")).find("data-name=\"q:height\""), std::string::npos);
  r = Gesim({"plot", "out/trajectory.csv", "--y", "a:B.y", "-o", "acc.svg"});  // the CSV itself
  EXPECT_EQ(r.rc, 0) << r.err;

  r = Gesim({"plot", "out", "--y", "B.x", "--y", "height", "--size", "640x360", "-o", "c.png"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string png = Slurp(Path("c.png"));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 640);  // width
  EXPECT_EQ(be32(20), 360);  // height
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}

TEST_F(CliTest, BenchBackendsVersionHelp) {
  Write("circle.yaml", kCircle);
  Result r = Gesim({"bench", "model", "circle.yaml", "--steps", "10", "--repeat", "3", "--min-time",
                    "0.01", "--format", "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json bench = json::parse(r.out);
  EXPECT_EQ(bench["steps_per_pass"], 10);
  EXPECT_EQ(bench["repeats"].size(), 3u);
  const double median = bench["us_per_step"]["median"];
  EXPECT_GT(median, 0.0);
  EXPECT_LE(bench["us_per_step"]["min"].get<double>(), median);
  EXPECT_GE(bench["us_per_step"]["max"].get<double>(), median);
  EXPECT_NEAR(bench["steps_per_second"].get<double>(), 1e6 / median, 1e-6 * 1e6 / median);
  for (const auto& rep : bench["repeats"]) EXPECT_EQ(rep["steps"].get<int>() % 10, 0);
  EXPECT_EQ(bench["configuration"]["implicit_threads"], 1);
  EXPECT_TRUE(bench["machine"].contains("cpu"));
  // The loop `gesim run` executes, recording included: a row per step and one at t = 0 in every
  // pass (the warm-up's too), as wide as the trajectory `gesim run` writes.
  const json& loop = bench["loop"];
  EXPECT_EQ(loop["as"], "gesim run");
  EXPECT_TRUE(loop["recording"].get<bool>());
  EXPECT_TRUE(loop["statistics"].get<bool>());
  long passes = 1;
  for (const auto& rep : bench["repeats"]) passes += rep["passes"].get<long>();
  EXPECT_EQ(loop["rows_recorded"].get<long>(), passes * (10 + 1));
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "circle", "--progress", "none"}).rc, 0);
  EXPECT_EQ(loop["columns"].get<std::size_t>(),
            ReadCsv(Path("circle/trajectory.csv")).names.size());
  EXPECT_EQ(loop["routine_sample_interval"], 1);  // 10 steps: every step timed

  r = Gesim({"bench", "model", "circle.yaml", "--steps", "10", "--min-time", "0.01"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("| circle |"), std::string::npos) << r.out;

  r = Gesim({"backends", "--json"});
  ASSERT_EQ(r.rc, 0);
  const json backends = json::parse(r.out)["backends"];
  ASSERT_GE(backends.size(), 1u);
  EXPECT_EQ(backends[0]["name"], "dense-small");
  EXPECT_EQ(backends[0]["devices"][0], "cpu");

  r = Gesim({"--version"});
  ASSERT_EQ(r.rc, 0);
  EXPECT_EQ(r.out.rfind("gesim " GESIM_EXPECTED_VERSION "\n", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("dense-small"), std::string::npos);

  for (const char* command : {"new", "check", "run", "plot", "bench", "backends", "report"}) {
    r = Gesim({command, "--help"});
    EXPECT_EQ(r.rc, 0) << command;
    EXPECT_NE(r.out.find("usage: gesim " + std::string(command)), std::string::npos) << command;
  }
  r = Gesim({"new", "--list"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("stewart:"), std::string::npos);
  EXPECT_NE(r.out.find("four-bar:"), std::string::npos);
}

// The columns of two trajectories agree to `relative` of each column's largest magnitude.
void ExpectSameTrajectory(const Csv& a, const Csv& b, double relative) {
  ASSERT_EQ(a.names, b.names);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t c = 0; c < a.names.size(); ++c) {
    double scale = 0.0, diff = 0.0;
    for (std::size_t r = 0; r < a.rows.size(); ++r) {
      scale = std::max(scale, std::abs(a.rows[r][c]));
      diff = std::max(diff, std::abs(a.rows[r][c] - b.rows[r][c]));
    }
    EXPECT_LE(diff, relative * scale) << a.names[c];
  }
}

std::vector<std::string> SummaryBackends(const json& summary) {
  std::vector<std::string> out;
  const json& backends = summary["configuration"]["backends"];
  EXPECT_EQ(backends.size(), summary["groups"].size());
  for (std::size_t g = 0; g < backends.size(); ++g) {
    EXPECT_EQ(backends[g]["group"], summary["groups"][g]["name"]);
    out.push_back(backends[g]["backend"]);
  }
  return out;
}

TEST_F(CliTest, RunBackendChoiceIsUsedAndRecorded) {
  Result r = Gesim({"new", "stewart", "--t-end", "0.02", "-o", "stewart.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"run", "stewart.yaml", "--out", "dense", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json dense = json::parse(Slurp(Path("dense/summary.json")));
  EXPECT_EQ(SummaryBackends(dense), std::vector<std::string>(7, "dense-small"));

  r = Gesim(
      {"run", "stewart.yaml", "--out", "klu", "--backend", "sparse-klu", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json klu = json::parse(Slurp(Path("klu/summary.json")));
  EXPECT_EQ(klu["status"], "ok");
  EXPECT_EQ(SummaryBackends(klu), std::vector<std::string>(7, "sparse-klu"));
  ExpectSameTrajectory(ReadCsv(Path("klu/trajectory.csv")), ReadCsv(Path("dense/trajectory.csv")),
                       1e-12);

  // Per class: the platform is the one terminal group (level 0).
  r = Gesim({"run", "stewart.yaml", "--out", "mixed", "--progress", "none", "--backend",
             "terminal=sparse-klu,structural=dense-small"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json mixed = json::parse(Slurp(Path("mixed/summary.json")));
  std::vector<std::string> expected(7, "dense-small");
  for (std::size_t g = 0; g < 7; ++g) {
    if (mixed["groups"][g]["terminal"].get<bool>()) expected[g] = "sparse-klu";
  }
  ASSERT_EQ(std::count(expected.begin(), expected.end(), "sparse-klu"), 1);
  EXPECT_EQ(SummaryBackends(mixed), expected);

  // Per group by name, over a bare name for the rest.
  const std::string leg = dense["groups"][3]["name"];
  r = Gesim({"run", "stewart.yaml", "--out", "one", "--progress", "none", "--backend",
             leg + "=sparse-klu", "--backend", "dense-small"});
  ASSERT_EQ(r.rc, 0) << r.err;
  expected.assign(7, "dense-small");
  expected[3] = "sparse-klu";
  EXPECT_EQ(SummaryBackends(json::parse(Slurp(Path("one/summary.json")))), expected);
}

TEST_F(CliTest, UnknownBackendOrGroupExitsTwo) {
  Write("circle.yaml", kCircle);
  Result r = Gesim({"run", "circle.yaml", "--backend", "no-such-backend"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-backend"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dense-small"), std::string::npos) << r.err;  // the registered names
  EXPECT_NE(r.err.find("sparse-klu"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("out/circle/summary.json")));  // refused before running

  r = Gesim({"run", "circle.yaml", "--backend", "no-such-group=dense-small"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-group"), std::string::npos) << r.err;

  r = Gesim({"run", "circle.yaml", "--backend", "terminal=dense-small,terminal=sparse-klu"});
  EXPECT_EQ(r.rc, 2) << r.err;
}

TEST_F(CliTest, BackendsJsonAndVersionListBuiltAndMissing) {
  Result r = Gesim({"backends", "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json listing = json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& b : listing["backends"]) {
    const std::string name = b["name"];
    names.push_back(name);
    EXPECT_FALSE(b["library"].get<std::string>().empty()) << name;
    // A version has a digit: read from the library, not a placeholder.
    const std::string version = b["version"];
    EXPECT_TRUE(std::any_of(version.begin(), version.end(), ::isdigit)) << name << ": " << version;
    EXPECT_TRUE(b["kind"] == "dense" || b["kind"] == "sparse") << name;
    EXPECT_GE(b["devices"].size(), 1u) << name;
    EXPECT_TRUE(b["thread_control"].is_boolean()) << name;
    EXPECT_FALSE(b["description"].get<std::string>().empty()) << name;
  }
  EXPECT_NE(std::find(names.begin(), names.end(), "dense-small"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "sparse-klu"), names.end());
  for (const auto& b : listing["backends"]) {
    if (b["name"] == "sparse-klu") {
      EXPECT_EQ(b["kind"], "sparse");
      EXPECT_NE(b["version"].get<std::string>().find("KLU"), std::string::npos);
    }
    if (b["name"] == "dense-small") {
      EXPECT_EQ(b["kind"], "dense");
    }
  }

  const Result version = Gesim({"--version"});
  ASSERT_EQ(version.rc, 0) << version.err;
  const Result table = Gesim({"backends"});
  ASSERT_EQ(table.rc, 0) << table.err;
  for (const auto& name : names) {
    EXPECT_NE(version.out.find("\n  " + name + " "), std::string::npos) << name << version.out;
    EXPECT_NE(table.out.find(name), std::string::npos) << name;
  }
  // Known but not built: in the JSON, in --version and in the table, each with its reason; never
  // also among the built ones.
  const std::size_t absent = version.out.find("\nnot built:");
  ASSERT_NE(absent, std::string::npos) << version.out;
  if (listing["missing"].empty()) {
    EXPECT_NE(version.out.find("not built: none"), std::string::npos) << version.out;
  }
  for (const auto& m : listing["missing"]) {
    const std::string name = m["name"], reason = m["reason"];
    EXPECT_FALSE(reason.empty()) << name;
    EXPECT_EQ(std::find(names.begin(), names.end(), name), names.end()) << name;
    // Its own line: "  NAME  REASON".
    const std::size_t begin = version.out.find("\n  " + name + " ", absent);
    ASSERT_NE(begin, std::string::npos) << name << "\n" << version.out;
    const std::string line =
        version.out.substr(begin + 1, version.out.find('\n', begin + 1) - begin - 1);
    EXPECT_GE(line.size(), reason.size());
    EXPECT_EQ(line.substr(line.size() - reason.size()), reason) << line;
    EXPECT_NE(table.out.find(reason), std::string::npos) << name;
    // Choosing it says why it is absent.
    Write("circle.yaml", kCircle);
    const Result run = Gesim({"run", "circle.yaml", "--backend", name});
    EXPECT_EQ(run.rc, 2) << name;
    EXPECT_NE(run.err.find(reason), std::string::npos) << run.err;
  }
}

TEST_F(CliTest, NewWithoutOutputPrintsTheModel) {
  Result r = Gesim({"new", "four-bar", "--crank", "0.25"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const model::ReadResult read = model::ReadModelText(r.out, "stdout");
  ASSERT_TRUE(read.ok());
  const model::Constraint* crank = read.model.FindConstraint("crank_length");
  ASSERT_NE(crank, nullptr);
  EXPECT_DOUBLE_EQ(crank->length.value, 0.25);
}

TEST_F(CliTest, SimpleModeRunsAScenarioThroughTheExecutor) {
  Result r = Gesim({"new", "scenario", "--numSG", "3", "--dimT", "10", "--dimSG", "8", "--tEnd",
                    "0.005", "-o", "s.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"check", "s.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  // The terminal, then three structural groups after it: two levels.
  EXPECT_EQ(r.out.substr(0, r.out.find('\n') + 1),
            "s.yaml: coherent: synthetic scenario, 4 groups, DAG depth 2, 5 steps\n");
  r = Gesim({"run", "s.yaml", "--out", "out", "--threads", "2x1", "--backend", "sparse-klu",
             "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_FALSE(fs::exists(Path("out/trajectory.csv")));  // a scenario has no trajectory
  EXPECT_FALSE(fs::exists(Path("gesim.db")));            // simple mode stores only with --db
  const json summary = json::parse(Slurp(Path("out/summary.json")));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["model"]["synthetic"], true);
  EXPECT_EQ(summary["steps"], 5);
  EXPECT_EQ(summary["steps_completed"], 5);
  EXPECT_EQ(summary["scenario"]["numSG"], 3);
  ASSERT_EQ(summary["groups"].size(), 4u);
  EXPECT_EQ(summary["groups"][0]["size"], 10);
  EXPECT_EQ(summary["groups"][1]["size"], 8);
  EXPECT_EQ(summary["groups"][1]["predecessors"][0], "T");
  for (const auto& g : summary["groups"]) {
    EXPECT_EQ(g["backend"], "sparse-klu");
    // Per step, one internal iteration: each routine once (solve = factorisation + solve).
    for (const char* routine : {"assembly", "factorisation", "solve", "multiply", "add"}) {
      EXPECT_EQ(g["routines"][routine]["calls"], 5) << routine;
    }
  }
  EXPECT_EQ(summary["configuration"]["explicit_threads"], 2);
  EXPECT_EQ(summary["configuration"]["key"], "E=2 I=1 backend=sparse-klu gpus=0");
  EXPECT_GT(summary["timings"]["loop_s"].get<double>(), 0.0);

  // With --db the run is stored, and the report lists it.
  r = Gesim({"run", "s.yaml", "--out", "out2", "--db", "runs.db", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"report", "--db", "runs.db", "--table", "3", "--format", "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json rows = json::parse(r.out)["table3"]["rows"];
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["configuration"], "E=1 I=1 dense-small");  // the config section's
  EXPECT_EQ(rows[0]["steps"], 5);
}

TEST_F(CliTest, NormalTrainingAutotuningAndReport) {
  Result r = Gesim({"new", "scenario", "--numSG", "2", "--dimT", "8", "--dimSG", "6", "--tEnd",
                    "0.004", "-o", "s.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::vector<std::string> space = {"--threads", "1x1",         "--threads", "2x1",
                                          "--backend", "dense-small", "--backend", "sparse-klu"};
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.end(), space.begin(), space.end());
    return Gesim(args);
  };
  // normal: 2 x 2 configurations x 2 repetitions, in gesim.db beside the model.
  r = run({"run", "s.yaml", "--mode", "normal", "--repetitions", "2", "--progress", "jsonl"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("gesim.db")));
  const auto events = JsonLines(r.err);
  ASSERT_FALSE(events.empty());
  int stored = 0;
  for (const auto& e : events) stored += e["event"] == "run" && !e["skipped"].get<bool>();
  EXPECT_EQ(stored, 8);
  EXPECT_EQ(events.back()["event"], "done");
  EXPECT_NE(r.out.find("best: E="), std::string::npos) << r.out;
  // The same command again: everything is stored already.
  r = run({"run", "s.yaml", "--mode", "normal", "--repetitions", "2", "--progress", "jsonl"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(JsonLines(r.err).back()["ran"], 0);
  EXPECT_EQ(JsonLines(r.err).back()["skipped"], 8);

  r = run({"run", "s.yaml", "--mode", "training", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("6 jobs planned, 6 timed now"), std::string::npos) << r.out;
  // A second pass times the same six points again under their own keys; the first is kept.
  r = run({"run", "s.yaml", "--mode", "training", "--passes", "2", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("12 jobs planned, 6 timed now"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("6 stored already"), std::string::npos) << r.out;
  EXPECT_EQ(run({"run", "s.yaml", "--mode", "normal", "--passes", "2"}).rc, 2);
  r = run({"run", "s.yaml", "--mode", "autotuning", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("autotuned: E="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("predicted"), std::string::npos) << r.out;

  r = Gesim({"report", "--db", "gesim.db", "--format", "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json report = json::parse(r.out);
  // Table 2: one row per trained size and sparsity (8 and 6, 70 %), at one implicit thread.
  ASSERT_EQ(report["table2"]["rows"].size(), 2u);
  for (const auto& row : report["table2"]["rows"]) {
    EXPECT_EQ(row["threads"], 1);
    EXPECT_EQ(row["sparsity"], 70);
    EXPECT_EQ(row["compared"], 2);
  }
  // Table 3: the four configurations, ranked; the autotuned run counts too.
  const json& t3 = report["table3"]["rows"];
  ASSERT_EQ(t3.size(), 4u);
  int runs = 0;
  for (std::size_t k = 0; k < t3.size(); ++k) {
    EXPECT_EQ(t3[k]["rank"], static_cast<int>(k) + 1);
    runs += t3[k]["runs"].get<int>();
  }
  EXPECT_EQ(runs, 9);
  // Table 5: the autotuned run against the normal mode's optimum.
  const json& t5 = report["table5"]["rows"];
  ASSERT_EQ(t5.size(), 1u);
  EXPECT_GT(t5[0]["predicted_s"].get<double>(), 0.0);
  EXPECT_GT(t5[0]["measured_s"].get<double>(), 0.0);
  EXPECT_TRUE(t5[0]["deviation_pct"].is_number());
  EXPECT_TRUE(t5[0]["hit"] == "yes" || t5[0]["hit"] == "no");

  r = Gesim({"report", "--db", "gesim.db", "--table", "5", "--model", "no-such-model"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("(no data)"), std::string::npos) << r.out;
  r = Gesim(
      {"report", "--db", "gesim.db", "--table", "3", "--format", "csv", "--model", "scenario"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("table,model,hash,scenario,steps,configuration,", 0), 0u) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5);  // header + 4 rows
}

TEST_F(CliTest, AutotuningWithoutTrainingAndReportWithoutDatabase) {
  Result r = Gesim({"new", "scenario", "--numSG", "2", "--dimT", "6", "--dimSG", "6", "--tEnd",
                    "0.002", "-o", "s.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"run", "s.yaml", "--mode", "autotuning", "--db", "empty.db"});
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("--mode training"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("empty.db")));  // refused before anything was created
  r = Gesim({"report", "--db", "missing.db"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("missing.db: no such database"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("missing.db")));
}

TEST_F(CliTest, MechanismSweepsAndTheConfigSection) {
  Write("circle.yaml", std::string(kCircle) +
                           "scripts: {maxThreads: 1, backends: [dense-small, sparse-klu]}\n"
                           "config: {mode: normal, repetitions: 1, database: runs/c.db}\n");
  fs::create_directories(Path("runs"));
  // The config section chooses the mode, the repetitions and the database (beside the model).
  Result r = Gesim({"run", "circle.yaml", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("runs/c.db")));
  EXPECT_NE(r.out.find("normal mode: circle (2 runs"), std::string::npos) << r.out;
  // The command line overrides it: a simple run still writes the trajectory.
  r = Gesim({"run", "circle.yaml", "--mode", "simple", "--out", "out", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(ReadCsv(Path("out/trajectory.csv")).rows.size(), 21u);
  r = Gesim({"run", "circle.yaml", "--mode", "training", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"run", "circle.yaml", "--mode", "autotuning", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"report", "--db", "runs/c.db", "--table", "5", "--format", "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["table5"]["rows"].size(), 1u);
}

// A chain written without groups: `gesim check` lists the groups it finds, `gesim decompose`
// writes them out (canonical, the same on stdout and in -o), the result checks clean and runs
// to the same trajectory.
TEST_F(CliTest, DecomposeWritesTheAutomaticGroupsAndRunsTheSame) {
  Result r = Gesim({"new", "n-four-bar", "--n", "3", "--t-end", "0.05", "-o", "chain.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  model::Model bare = model::LoadModel(Path("chain.yaml").string());
  bare.groups.clear();
  bare.connections.clear();
  Write("bare.yaml", model::WriteModelText(bare));

  r = Gesim({"check", "bare.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  // The summary line, the estimate's line, then the groups.
  const std::string summary = "bare.yaml: coherent: 8 coordinates, 4 groups, DAG depth 4\n";
  ASSERT_EQ(r.out.rfind(summary, 0), 0u) << r.out;
  const std::size_t estimate_end = r.out.find('\n', summary.size());
  ASSERT_NE(estimate_end, std::string::npos) << r.out;
  EXPECT_EQ(r.out.substr(summary.size(), 20), "bare.yaml: estimate:") << r.out;
  EXPECT_EQ(r.out.substr(estimate_end + 1),
            "automatic groups: 4 in 4 levels (widths 1 x 4)\n"
            "  level 0: B0 (2 unknown coordinates)\n"
            "  level 1: B1 (2 unknown coordinates)\n"
            "  level 2: B2 (2 unknown coordinates)\n"
            "  level 3: B3 (2 unknown coordinates)\n");

  // A long chain: the widths in one run, the list cut after 100 groups.
  ASSERT_EQ(Gesim({"new", "n-four-bar", "--n", "120", "-o", "long.yaml"}).rc, 0);
  model::Model long_chain = model::LoadModel(Path("long.yaml").string());
  long_chain.groups.clear();
  long_chain.connections.clear();
  Write("long-bare.yaml", model::WriteModelText(long_chain));
  r = Gesim({"check", "long-bare.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("automatic groups: 121 in 121 levels (widths 1 x 121)\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  level 99: B99 (2 unknown coordinates)\n"
                       "  ... 21 more ('gesim decompose' writes them all)\n"),
            std::string::npos)
      << r.out;

  r = Gesim({"decompose", "bare.yaml", "-o", "groups.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string written = Slurp(Path("groups.yaml"));
  r = Gesim({"decompose", "bare.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, written);  // stdout and -o agree byte for byte
  const model::Model m = model::LoadModel(Path("groups.yaml").string());
  EXPECT_EQ(model::WriteModelText(m), written);  // canonical: a fixed point of the writer
  ASSERT_EQ(m.groups.size(), 4u);
  EXPECT_EQ(m.groups[0].name, "B0");
  EXPECT_EQ(m.groups[0].equations, (std::vector<std::string>{"crank_length", "crank_drive"}));
  EXPECT_EQ(m.groups[3].equations, (std::vector<std::string>{"rocker3", "coupler3"}));
  ASSERT_EQ(m.connections.size(), 3u);
  EXPECT_EQ(m.connections[2].from, "B2");
  EXPECT_EQ(m.connections[2].to, "B3");

  r = Gesim({"check", "groups.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  // Written groups: no list of automatic ones after the summary and the estimate.
  EXPECT_EQ(r.out.rfind("groups.yaml: coherent: 8 coordinates, 4 groups, DAG depth 4\n", 0), 0u);
  EXPECT_EQ(r.out.find("automatic groups"), std::string::npos) << r.out;
  ASSERT_EQ(Gesim({"run", "bare.yaml", "--out", "a"}).rc, 0);
  ASSERT_EQ(Gesim({"run", "groups.yaml", "--out", "b"}).rc, 0);
  const std::string a = Slurp(Path("a/trajectory.csv"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, Slurp(Path("b/trajectory.csv")));
}

TEST_F(CliTest, StructurallySingularModelIsIncoherentNamingTheElements) {
  Write("singular.yaml",
        "gesim: 1\n"
        "dimension: 2\n"
        "points:\n"
        "  - {name: A, fixed: [0, 0]}\n"
        "  - {name: B, at: [1, 0]}\n"
        "  - {name: C, at: [2, 0]}\n"
        "constraints:\n"
        "  - {name: AC, kind: distance, points: [A, C], length: 2}\n"
        "  - {name: BC, kind: distance, points: [B, C], length: 1}\n"
        "drivers:\n"
        "  - {name: Cx, kind: coordinate, point: C, axis: x, law: {type: constant, value: 2}}\n"
        "  - {name: Cx2, kind: coordinate, point: C, axis: x, law: {type: constant, value: 2}}\n");
  for (const char* command : {"check", "decompose"}) {
    SCOPED_TRACE(command);
    const Result r = Gesim({command, "singular.yaml"});
    EXPECT_EQ(r.rc, 3) << r.err;
    EXPECT_NE(r.err.find("singular.yaml:5: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("structurally singular"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("B (line 5)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("Cx2 (line 12)"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

// With no --backend and no config backend, each group gets the auto backend's choice: the
// leg-driven Stewart's one group of 102 coordinates is calibrated (and runs the motion of
// dense-small to the solver's tolerance), the pose-driven one's groups of 12 and 15 are small.
TEST_F(CliTest, RunChoosesEachGroupsBackendByDefaultAndSaysWhy) {
  Result r = Gesim({"new", "stewart", "--drive", "legs", "--t-end", "0.02", "-o", "legs.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"run", "legs.yaml", "--out", "auto", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("E=1 I=1, auto: 1 "), std::string::npos) << r.err;
  const json chosen = json::parse(Slurp(Path("auto/summary.json")));
  const json& entry = chosen["configuration"]["backends"][0];
  EXPECT_EQ(entry["choice"]["reason"], "calibrated") << entry.dump();
  EXPECT_NE(entry["backend"], "auto");
  EXPECT_TRUE(entry["choice"]["solve_us"].contains("dense-small")) << entry.dump();
  EXPECT_GT(entry["choice"]["calibration_s"].get<double>(), 0.0);

  r = Gesim(
      {"run", "legs.yaml", "--out", "dense", "--progress", "none", "--backend", "dense-small"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err.find("auto:"), std::string::npos) << r.err;  // nothing chosen, nothing said
  const json dense = json::parse(Slurp(Path("dense/summary.json")));
  EXPECT_FALSE(dense["configuration"]["backends"][0].contains("choice"));
  ExpectSameTrajectory(ReadCsv(Path("auto/trajectory.csv")), ReadCsv(Path("dense/trajectory.csv")),
                       1e-12);

  // gesim bench model reports the same choice.
  r = Gesim({"bench", "model", "legs.yaml", "--steps", "5", "--repeat", "1", "--min-time", "0",
             "--format", "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json bench = json::parse(r.out);
  EXPECT_EQ(bench["configuration"]["backends"][0]["choice"]["reason"], "calibrated") << r.out;

  r = Gesim({"new", "stewart", "--t-end", "0.02", "-o", "pose.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"run", "pose.yaml", "--out", "pose", "--progress", "none"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("auto: 7 dense-small"), std::string::npos) << r.err;
  const json pose = json::parse(Slurp(Path("pose/summary.json")));
  for (const auto& b : pose["configuration"]["backends"]) {
    EXPECT_EQ(b["backend"], "dense-small");
    EXPECT_EQ(b["choice"]["reason"], "small");
  }
}

}  // namespace
}  // namespace gesim
