#include "gesim/model/model_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "gesim/core/atomic_file.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Dump;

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
            "settings: {tEnd: 2, tIncr: 0.001, absoluteTolerance: 0, relativeTolerance: "
            "1e-13, residualTolerance: 0, maxIterations: 25, onFailure: stop, trajectory: "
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

// A synthetic model with every key of scenario, scripts and config away from its default.
const char* const kSynthetic = R"yaml(gesim: 1
name: synthetic
parameters:
  - {name: unused, value: 2}
scenario:
  numSG: 3
  dimT: 100
  dimSG: 4000
  sparsity: 0
  nIntIter: 2
  pattern: block
  routines: [add, solve, multiply, solve]
  seed: 4294967295
groups:
  - {name: T, size: 20}
  - {name: "leg 1", sparsity: 99}
  - {name: leg2, size: 7, sparsity: 1}
connections:
  - {from: T, to: "leg 1"}
  - {from: "leg 1", to: leg2}
settings: {tEnd: 0.2, tIncr: 0.05, onFailure: continue}
scripts: {maxThreads: 16, threads: ["1x1", "16x1", "4x4"], gpus: [0, 1, 2], backends: [dense-small, "terminal=dense-blis,structural=dense-small", ""]}
config: {mode: autotuning, repetitions: 7, database: "runs/results 1.db", explicitThreads: 3, implicitThreads: 5, backend: "terminal=dense-blis,structural=dense-small", gpus: 2, gpuInterface: host-solve}
)yaml";

TEST(ModelWriterTest, ScenarioScriptsAndConfigRoundTrip) {
  const Model first = Read(kSynthetic);
  const std::string once = WriteModelText(first);
  const Model second = Read(once);
  EXPECT_TRUE(SameModel(first, second)) << once;
  EXPECT_EQ(WriteModelText(second), once);
  EXPECT_EQ(second.scenario->seed, 4294967295u);
  EXPECT_EQ(second.scenario->routines,
            (std::vector<std::string>{"add", "solve", "multiply", "solve"}));
  EXPECT_EQ(second.config.database, "runs/results 1.db");
  EXPECT_EQ(second.scripts.backends.back(), "");
  // The canonical form: one line per section, groups with only what they say, no dimension.
  EXPECT_NE(once.find("\nscenario: {numSG: 3, dimT: 100, dimSG: 4000, sparsity: 0, nIntIter: 2, "
                      "pattern: block, routines: [add, solve, multiply, solve], seed: "
                      "4294967295}\n"),
            std::string::npos)
      << once;
  EXPECT_NE(once.find("\n  - {name: T, size: 20}\n  - {name: \"leg 1\", sparsity: 99}\n"
                      "  - {name: leg2, size: 7, sparsity: 1}\n"),
            std::string::npos)
      << once;
  EXPECT_NE(once.find("\nscripts: {maxThreads: 16, threads: [\"1x1\", \"16x1\", \"4x4\"], gpus: "
                      "[0, 1, 2], backends: [dense-small, "
                      "\"terminal=dense-blis,structural=dense-small\", \"\"]}\n"),
            std::string::npos)
      << once;
  EXPECT_NE(once.find("\nconfig: {mode: autotuning, repetitions: 7, database: \"runs/results "
                      "1.db\", explicitThreads: 3, implicitThreads: 5, backend: "
                      "\"terminal=dense-blis,structural=dense-small\", gpus: 2, gpuInterface: "
                      "host-solve}\n"),
            std::string::npos)
      << once;
  EXPECT_EQ(once.find("dimension"), std::string::npos) << once;
}

TEST(ModelWriterTest, SameModelSeesEveryScenarioScriptsAndConfigField) {
  const Model base = Read(kSynthetic);
  std::vector<void (*)(Model&)> edits = {
      [](Model& m) { m.scenario.reset(); },
      [](Model& m) { m.scenario->num_sg = 4; },
      [](Model& m) { m.scenario->dim_t = 101; },
      [](Model& m) { m.scenario->dim_sg = 3999; },
      [](Model& m) { m.scenario->sparsity = 1; },
      [](Model& m) { m.scenario->n_int_iter = 1; },
      [](Model& m) { m.scenario->pattern = Scenario::Pattern::kRandom; },
      [](Model& m) { m.scenario->routines.pop_back(); },
      [](Model& m) { m.scenario->seed = 0; },
      [](Model& m) { m.groups[0].size = 21; },
      [](Model& m) { m.groups[1].sparsity = -1; },
      [](Model& m) { m.scripts.max_threads = 0; },
      [](Model& m) {
        m.scripts.threads[1] = {1, 16};
      },
      [](Model& m) { m.scripts.gpus = {0}; },
      [](Model& m) { m.scripts.backends.clear(); },
      [](Model& m) { m.config.mode = "normal"; },
      [](Model& m) { m.config.repetitions = 3; },
      [](Model& m) { m.config.database.clear(); },
      [](Model& m) { m.config.explicit_threads = 1; },
      [](Model& m) { m.config.implicit_threads = 1; },
      [](Model& m) { m.config.backend = "dense-small"; },
      [](Model& m) { m.config.gpus = 0; },
      [](Model& m) { m.config.gpu_interface = "device"; },
  };
  for (size_t i = 0; i < edits.size(); ++i) {
    Model changed = base;
    edits[i](changed);
    EXPECT_FALSE(SameModel(base, changed)) << "edit " << i;
    // And the writer keeps the change: it survives a save and a load.
    EXPECT_TRUE(SameModel(changed, Read(WriteModelText(changed)))) << "edit " << i;
  }
  // Where things were written is not part of the model.
  Model moved = base;
  moved.scenario->key_where.clear();
  moved.config.where.line = 99;
  EXPECT_TRUE(SameModel(base, moved));
}

TEST(ModelWriterTest, ScriptsAndConfigAreSavedWhenWrittenOrSet) {
  Model m;
  m.name = "m";
  std::string text = WriteModelText(m);
  EXPECT_EQ(text.find("scripts:"), std::string::npos) << text;
  EXPECT_EQ(text.find("config:"), std::string::npos) << text;
  EXPECT_EQ(text.find("scenario:"), std::string::npos) << text;
  // The file had them, with the defaults: they stay.
  m.has_scripts = true;
  m.has_config = true;
  text = WriteModelText(m);
  EXPECT_NE(text.find("\nscripts: {maxThreads: 0, threads: [], gpus: [0], backends: []}\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nconfig: {mode: simple, repetitions: 3, explicitThreads: 1, "
                      "implicitThreads: 1, gpus: 0, gpuInterface: device}\n"),
            std::string::npos)
      << text;
  Model back = Read(text);
  EXPECT_TRUE(back.has_scripts && back.has_config);
  // Set in code without the flags: saved because they differ from the defaults.
  Model code;
  code.scripts.threads = {{2, 1}};
  code.config.repetitions = 9;
  text = WriteModelText(code);
  EXPECT_NE(text.find("threads: [\"2x1\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("repetitions: 9"), std::string::npos) << text;
  EXPECT_TRUE(SameModel(code, Read(text)));
  // A mechanism model keeps its dimension and its groups' lists even when empty.
  Model mech;
  Group g;
  g.name = "g";
  mech.groups.push_back(g);
  text = WriteModelText(mech);
  EXPECT_NE(text.find("dimension: 3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("{name: g, unknowns: [], equations: []}"), std::string::npos) << text;
  // A synthetic model with the default scenario still says it is one.
  Model synthetic;
  synthetic.scenario.emplace();
  EXPECT_TRUE(Read(WriteModelText(synthetic)).is_synthetic());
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

namespace gesim::model {
namespace {

// The trajectory's settings round-trip, and are written only when not the defaults (files that
// do not use them are saved as before).
TEST(ModelWriterTest, TrajectorySettingsRoundTripAndDefaultsAreNotWritten) {
  Model m = Read(kEverything);
  EXPECT_EQ(WriteModelText(m).find("trajectoryEvery"), std::string::npos);
  EXPECT_EQ(WriteModelText(m).find("trajectoryLevels"), std::string::npos);
  EXPECT_EQ(WriteModelText(m).find("trajectoryFormat"), std::string::npos);
  m.settings.trajectory_every = 25;
  m.settings.trajectory_levels = {true, false, true};
  m.settings.trajectory_format = "hdf5";
  const std::string text = WriteModelText(m);
  EXPECT_NE(text.find("trajectoryEvery: 25, trajectoryLevels: [q, a], trajectoryFormat: hdf5}"),
            std::string::npos)
      << text;
  const Model back = Read(text);
  EXPECT_EQ(back.settings.trajectory_every, 25);
  EXPECT_EQ(back.settings.trajectory_levels, (TrajectoryLevels{true, false, true}));
  EXPECT_EQ(back.settings.trajectory_format, "hdf5");
  EXPECT_TRUE(SameModel(m, back));
  EXPECT_EQ(WriteModelText(back), text);
}

TEST(ModelWriterTest, TrajectoryLevelsParseAndFormat) {
  EXPECT_EQ(ParseTrajectoryLevels("q,v,a"), (TrajectoryLevels{}));
  EXPECT_EQ(ParseTrajectoryLevels(" v "), (TrajectoryLevels{false, true, false}));
  EXPECT_EQ(ParseTrajectoryLevels("a,q"), (TrajectoryLevels{true, false, true}));
  EXPECT_FALSE(ParseTrajectoryLevels(""));
  EXPECT_FALSE(ParseTrajectoryLevels("q,"));
  EXPECT_FALSE(ParseTrajectoryLevels("q,q"));
  EXPECT_FALSE(ParseTrajectoryLevels("x"));
  for (const char* text : {"q", "v", "a", "q,v", "q,a", "v,a", "q,v,a"}) {
    EXPECT_EQ(FormatTrajectoryLevels(*ParseTrajectoryLevels(text)), text);
  }
}

TEST(ModelWriterTest, BadTrajectorySettingsAreErrorsNamingTheKey) {
  for (const char* bad :
       {"trajectoryEvery: 0", "trajectoryEvery: 1.5", "trajectoryLevels: [q, q]",
        "trajectoryLevels: []", "trajectoryLevels: \"p\"", "trajectoryFormat: npz"}) {
    const std::string text = std::string("gesim: 1\nsettings: {") + bad + "}\n";
    const ReadResult r = ReadModelText(text);
    EXPECT_FALSE(r.ok()) << bad;
    const std::string key = std::string(bad).substr(0, std::string(bad).find(':'));
    EXPECT_NE(Dump(r.diagnostics).find(key), std::string::npos) << Dump(r.diagnostics);
  }
  const ReadResult text_form = ReadModelText("gesim: 1\nsettings: {trajectoryLevels: \"q,v\"}\n");
  EXPECT_TRUE(text_form.ok()) << Dump(text_form.diagnostics);
  EXPECT_EQ(text_form.model.settings.trajectory_levels, (TrajectoryLevels{true, true, false}));
}

TEST(ModelWriterTest, GroupsAutoRoundTrips) {
  const std::string text =
      "gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n"
      "groups: auto\n";
  const Model m = Read(text);
  ASSERT_TRUE(m.auto_groups);
  const std::string written = WriteModelText(m);
  EXPECT_NE(written.find("\ngroups: auto\n"), std::string::npos) << written;
  const Model again = Read(written);
  EXPECT_TRUE(again.auto_groups);
  EXPECT_EQ(WriteModelText(again), written);
  // Without it, nothing about groups is written.
  Model none = m;
  none.auto_groups = false;
  EXPECT_EQ(WriteModelText(none).find("groups"), std::string::npos);
}

}  // namespace
}  // namespace gesim::model
