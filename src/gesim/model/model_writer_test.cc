#include "gesim/model/model_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "gesim/core/atomic_file.h"
#include "gesim/model/model_reader.h"

namespace gesim::model {
namespace {

std::string Dump(const Diagnostics& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.Format("t.yaml") + "\n";
  return out;
}

Model Read(const std::string& text) {
  ReadResult r = ReadModelText(text);
  EXPECT_TRUE(r.ok()) << Dump(r.diagnostics) << "\n" << text;
  return r.model;
}

// Every element kind and every motion law type (3D, so that every kind is allowed).
const char* const kEverything = R"yaml(gesim: 1
name: "every: kind"
description: "line one\nline \"two\"\ttabbed"
dimension: 3
parameters:
  - {name: L1, value: 0.1}
  - {name: L2, value: "2*L1 + 1/3"}
  - {name: yes_, value: -1e-300}
points:
  - {name: A, fixed: [0, 0, 0]}
  - {name: B, at: [0, L1, "sqrt(2)"]}
  - {name: P, at: [1, 2, 3]}
  - {name: Q, at: [1.0000000000000002, 2, 3]}
vectors:
  - {name: ex, fixed: [1, 0, 0]}
  - {name: ez, fixed: [0, 0, 1]}
  - {name: u, at: [1, 0, 0]}
  - {name: v, at: [0, 1, 0]}
  - {name: w, at: [0, 0, 1]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: L1}
  - {name: u_unit, kind: unit, vector: u}
  - {name: perp, kind: dot, a: u, b: [A, B], value: 0}
  - {name: right, kind: dot, a: u, b: v, angle: "pi/2"}
  - {name: Bdef, kind: linear, target: B, base: P, terms: [[L1, u], [-2.5, v], [0.5, [P, Q]]]}
  - {name: wdef, kind: linear, target: w, terms: [[1, u]]}
  - {name: s1, kind: spherical, points: [P, Q]}
  - {name: r1, kind: revolute, points: [P, Q], vectors: [u, v]}
  - {name: j1, kind: universal, points: [P, Q], vectors: [u, v]}
  - {name: c1, kind: cylindrical, points: [P, Q], vectors: [u, v], normals: [v, w]}
  - {name: p1, kind: prismatic, points: [P, Q], vectors: [u, u], normals: [v, w], lock: [v, w]}
drivers:
  - {name: phi, kind: angle, a: ex, b: [A, B], axis: ez, law: {type: linear, value: 0, rate: 6.283185307179586}}
  - {name: zP, kind: coordinate, point: P, axis: z, law: {type: harmonic, offset: 1, amplitude: 0.1, frequency: 2, phase: "pi/7"}}
  - {name: leg, kind: distance, points: [A, Q], law: {type: polynomial, coefficients: [1, 0, 0.1]}}
  - {name: tab, kind: coordinate, point: u, axis: x, law: {type: table, t: [0, 0.5, 1], values: [0, 1, 0.3]}}
  - {name: att, kind: orientation, vectors: [u, v, w], roll: {type: constant, value: 0}, pitch: {type: constant, value: "L1"}, yaw: {type: linear, value: 0, rate: 1}}
groups:
  - {name: g1, unknowns: [B], equations: [crank, phi]}
  - {name: g2, unknowns: [P, Q], equations: [s1]}
connections:
  - {from: g1, to: g2}
outputs:
  - {name: ang, kind: angle, a: ex, b: [A, B]}
  - {name: Bx, kind: coordinate, point: B, axis: x}
  - {name: len, kind: distance, points: [A, B]}
settings: {tEnd: 3, tIncr: 0.001, absoluteTolerance: 1e-12, relativeTolerance: 1e-11, residualTolerance: 1e-10, maxIterations: 30, onFailure: continue, trajectory: outputs}
)yaml";

TEST(ModelWriterTest, RoundTripOfEveryElementKindIsTheSameModel) {
  const Model first = Read(kEverything);
  const std::string saved = WriteModelText(first);
  const Model second = Read(saved);
  EXPECT_TRUE(SameModel(first, second)) << saved;
  // A few values that only survive with enough digits, checked against the literal.
  EXPECT_EQ(second.parameters[1].value.value, 2 * 0.1 + 1.0 / 3.0);
  EXPECT_EQ(second.points[3].at[0].value, 1.0000000000000002);
  EXPECT_EQ(second.parameters[2].value.value, -1e-300);
  EXPECT_EQ(second.description, "line one\nline \"two\"\ttabbed");
  EXPECT_EQ(second.name, "every: kind");
  EXPECT_EQ(second.constraints[3].value.text, "cos(pi/2)");
  EXPECT_EQ(second.drivers.size(), 5u);
}

TEST(ModelWriterTest, SavingThenReadingGivesTheSameTextTwice) {
  const std::string once = WriteModelText(Read(kEverything));
  const std::string twice = WriteModelText(Read(once));
  EXPECT_EQ(once, twice);
}

TEST(ModelWriterTest, WritesOneFlowMapPerElementAndKeepsExpressions) {
  const std::string text = WriteModelText(Read(kEverything));
  EXPECT_NE(text.find("\n  - {name: crank, kind: distance, points: [A, B], length: L1}\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n  - {name: L2, value: \"2*L1 + 1/3\"}\n"), std::string::npos) << text;
  EXPECT_NE(text.find("{name: B, at: [0, L1, \"sqrt(2)\"]}"), std::string::npos) << text;
  EXPECT_NE(text.find("law: {type: linear, value: 0, rate: 6.283185307179586}}"), std::string::npos)
      << text;
  EXPECT_NE(text.find("terms: [[L1, u], [-2.5, v], [0.5, [P, Q]]]"), std::string::npos) << text;
}

TEST(ModelWriterTest, ModelBuiltInCodeIsWrittenExactly) {
  Model m;
  m.name = "tiny";
  m.dimension = 2;
  m.points.push_back({"A", {0.0, 0.1}, true, {}});
  m.points.push_back({"B", {1.0 / 3.0, 1e-12}, false, {}});
  Constraint c;
  c.name = "c";
  c.points = {"A", "B"};
  c.length = 1.5;
  m.constraints.push_back(c);
  m.settings.t_end = 2.0;
  EXPECT_EQ(WriteModelText(m),
            "gesim: 1\n"
            "name: tiny\n"
            "dimension: 2\n"
            "points:\n"
            "  - {name: A, fixed: [0, 0.1]}\n"
            "  - {name: B, at: [0.3333333333333333, 1e-12]}\n"
            "constraints:\n"
            "  - {name: c, kind: distance, points: [A, B], length: 1.5}\n"
            "settings: {tEnd: 2, tIncr: 0.001, absoluteTolerance: 1e-12, relativeTolerance: "
            "1e-12, residualTolerance: 1e-10, maxIterations: 25, onFailure: stop, trajectory: "
            "coordinates}\n");
}

TEST(ModelWriterTest, NamesThatYamlWouldMisreadAreQuoted) {
  Model m;
  m.points.push_back({"yes", {0.0, 0.0, 0.0}, true, {}});
  m.points.push_back({"12", {0.0, 0.0, 0.0}, true, {}});
  m.points.push_back({"a b, [c]", {0.0, 0.0, 0.0}, true, {}});
  m.points.push_back({"null", {-0.0, std::numeric_limits<double>::denorm_min(), 1e300}, true, {}});
  const Model back = Read(WriteModelText(m));
  EXPECT_TRUE(SameModel(m, back)) << WriteModelText(m);
  EXPECT_EQ(back.points[3].name, "null");
  EXPECT_EQ(back.points[3].at[1].value, std::numeric_limits<double>::denorm_min());
}

TEST(ModelWriterTest, NonFiniteNumbersRoundTrip) {
  Model m;
  m.points.push_back(
      {"A",
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()},
       true,
       {}});
  const std::string text = WriteModelText(m);
  EXPECT_NE(text.find("[.inf, -.inf, .nan]"), std::string::npos) << text;
  EXPECT_TRUE(SameModel(m, Read(text)));
}

TEST(ModelWriterTest, SaveModelWritesAFileThatLoadsBack) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gesim_model_writer_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "m.yaml").string();
  const Model m = Read(kEverything);
  SaveModel(m, path);
  EXPECT_EQ(ReadFile(path), WriteModelText(m));
  EXPECT_TRUE(SameModel(m, LoadModel(path)));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gesim::model
