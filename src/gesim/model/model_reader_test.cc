#include "gesim/model/model_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Dump;
using fixture::FirstError;
using fixture::Repeat;

const char* const kFourBar = R"yaml(gesim: 1
name: four-bar
description: a planar four-bar
dimension: 2
parameters:
  - {name: L1, value: 1.0}
  - {name: L2, value: "2*L1"}
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [0, L1]}
  - name: C
    at: [L2, 1e-3]
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank, kind: distance, points: [A, B], length: L1}
drivers:
  - {name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 0, rate: 6.283185307179586}}
outputs:
  - {name: Cx, kind: coordinate, point: C, axis: y}
settings: {tEnd: 2, tIncr: 0.001, maxIterations: 7, onFailure: continue, trajectory: outputs}
)yaml";

TEST(ModelReaderTest, ReadsElementsValuesTextsAndLines) {
  ReadResult r = ReadModelText(kFourBar);
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  const Model& m = r.model;
  EXPECT_EQ(m.name, "four-bar");
  EXPECT_EQ(m.description, "a planar four-bar");
  EXPECT_EQ(m.dimension, 2);
  EXPECT_EQ(m.dimension_where.line, 4);
  ASSERT_EQ(m.parameters.size(), 2u);
  EXPECT_EQ(m.parameters[1].value.value, 2.0);
  EXPECT_EQ(m.parameters[1].value.text, "2*L1");
  EXPECT_EQ(m.parameters[0].value.text, "");  // a plain number keeps no text
  ASSERT_EQ(m.points.size(), 3u);
  EXPECT_TRUE(m.points[0].fixed);
  EXPECT_FALSE(m.points[1].fixed);
  EXPECT_EQ(m.points[1].at[1].value, 1.0);
  EXPECT_EQ(m.points[1].at[1].text, "L1");
  EXPECT_EQ(m.points[1].where.line, 10);
  EXPECT_EQ(m.points[2].where.line, 11);  // block style: the map starts at its first key
  EXPECT_EQ(m.points[2].at[0].value, 2.0);
  EXPECT_EQ(m.points[2].at[1].value, 1e-3);
  EXPECT_EQ(m.points[2].at[1].where.line, 12);
  ASSERT_EQ(m.constraints.size(), 1u);
  EXPECT_EQ(m.constraints[0].kind, Constraint::Kind::kDistance);
  EXPECT_EQ(m.constraints[0].points, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(m.constraints[0].where.line, 16);
  ASSERT_EQ(m.drivers.size(), 1u);
  const Driver& phi = m.drivers[0];
  EXPECT_EQ(phi.kind, Driver::Kind::kAngle);
  EXPECT_EQ(phi.a.vector, "ex");
  EXPECT_EQ(phi.b.from, "A");
  EXPECT_EQ(phi.b.to, "B");
  EXPECT_EQ(phi.law.type, MotionLaw::Type::kLinear);
  EXPECT_EQ(phi.law.rate.value, 2 * std::numbers::pi);  // exact: 17 digits round-trip
  ASSERT_EQ(m.outputs.size(), 1u);
  EXPECT_EQ(m.outputs[0].axis, 1);
  EXPECT_EQ(m.settings.t_end.value, 2.0);
  EXPECT_EQ(m.settings.max_iterations, 7);
  EXPECT_FALSE(m.settings.stop_on_failure);
  EXPECT_FALSE(m.settings.write_coordinates);
  EXPECT_EQ(m.settings.relative_tolerance.value, 1e-13);  // default
  EXPECT_EQ(m.settings.where.line, 21);
}

TEST(ModelReaderTest, MalformedYamlGivesTheParsersLineAndColumn) {
  ReadResult r = ReadModelText("gesim: 1\npoints:\n  - {name: A, fixed: [0, 0}\n");
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 3);
  EXPECT_GT(d.column, 0);
  EXPECT_NE(d.message.find("malformed YAML"), std::string::npos) << d.message;
}

TEST(ModelReaderTest, UnknownTopLevelSectionListsTheSections) {
  ReadResult r = ReadModelText("gesim: 1\nscenarios: {}\n");
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("unknown key 'scenarios'"), std::string::npos);
  EXPECT_NE(d.hint.find("parameters, points, vectors, constraints"), std::string::npos) << d.hint;
}

TEST(ModelReaderTest, OverridesReplaceParametersBeforeEvaluation) {
  ReadResult r = ReadModelText(kFourBar, "t.yaml", {{"L1", 0.25}});
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.parameters[0].value.value, 0.25);
  EXPECT_EQ(r.model.parameters[0].value.text, "");
  EXPECT_EQ(r.model.parameters[1].value.value, 0.5);  // L2 = 2*L1 sees the override
  EXPECT_EQ(r.model.constraints[0].length.value, 0.25);
  r = ReadModelText(kFourBar, "t.yaml", {{"L9", 1.0}});
  Diagnostic d = FirstError(r);
  EXPECT_EQ(d.element, "L9");
  EXPECT_NE(d.message.find("no parameter 'L9'"), std::string::npos);
  EXPECT_NE(d.hint.find("L1, L2"), std::string::npos);
}

TEST(ModelReaderTest, FormatVersionIsRequiredAndChecked) {
  Diagnostic d = FirstError(ReadModelText("name: x\n"));
  EXPECT_EQ(d.line, 1);
  EXPECT_NE(d.message.find("format version is missing"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 2\n"));
  EXPECT_EQ(d.line, 1);
  EXPECT_NE(d.message.find("unsupported format version 2"), std::string::npos);
  d = FirstError(ReadModelText("- a\n- b\n"));
  EXPECT_NE(d.message.find("must be a YAML map"), std::string::npos);
}

TEST(ModelReaderTest, DiagnosticsComeInFileOrder) {
  ReadResult r = ReadModelText(
      "gesim: 1\nsettings: {tEnd: x}\npoints:\n  - {name: A, fixed: [0, 0, 0], colour: red}\n");
  ASSERT_EQ(r.diagnostics.size(), 2u) << Dump(r.diagnostics);
  EXPECT_EQ(r.diagnostics[0].line, 2);
  EXPECT_EQ(r.diagnostics[1].line, 4);
}

TEST(ModelReaderTest, EmptySectionsMeanTheDefaults) {
  ReadResult r = ReadModelText("gesim: 1\nscenario: {}\nscripts:\nconfig: {}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  ASSERT_TRUE(r.model.scenario.has_value());
  const Scenario defaults;
  EXPECT_EQ(r.model.scenario->num_sg, defaults.num_sg);
  EXPECT_EQ(r.model.scenario->routines, defaults.routines);
  EXPECT_EQ(r.model.scenario->where.line, 2);
  EXPECT_TRUE(r.model.has_scripts);
  EXPECT_TRUE(r.model.has_config);
  EXPECT_EQ(r.model.scripts.gpus, std::vector<int>{0});
  EXPECT_EQ(r.model.config.mode, "simple");
  // Without the sections: no scenario, and the flags say the file did not have them.
  r = ReadModelText(kFourBar);
  EXPECT_FALSE(r.model.is_synthetic());
  EXPECT_FALSE(r.model.has_scripts);
  EXPECT_FALSE(r.model.has_config);
}

// Bytes that are not UTF-8 in a name passed the check and broke the run's JSON (issue 16): the
// reader refuses them at their line and column, whatever string holds them.
TEST(ModelReaderTest, TextThatIsNotUtf8IsRefusedAtItsLineAndColumn) {
  struct Case {
    std::string text;
    int line, column;
  };
  const std::vector<Case> cases = {
      {"gesim: 1\nname: four\xFF"
       "bar\n",
       2, 11},
      {"gesim: 1\ndescription: \"caf\xC3\xA9 \xC3(\"\n", 2, 20},
      {"gesim: 1\ngroups:\n  - {name: g\xC0\xAF, unknowns: [], equations: []}\n", 3, 13},
      {"gesim: 1\noutputs:\n  - {name: \xED\xA0\x80, kind: coordinate, point: A, axis: x}\n", 3,
       12},
      {"# a comment \xFE\ngesim: 1\n", 1, 13},
      {"\xFF\xFEg\0", 1, 1},  // UTF-16 with its byte-order mark
  };
  for (const Case& c : cases) {
    const Diagnostic d = FirstError(ReadModelText(c.text));
    EXPECT_EQ(d.line, c.line) << c.text;
    EXPECT_EQ(d.column, c.column) << c.text;
    EXPECT_NE(d.message.find("is not UTF-8 text"), std::string::npos) << d.message;
    EXPECT_NE(d.hint.find("save the file as UTF-8"), std::string::npos) << d.hint;
  }
  // UTF-8 names, and a UTF-8 byte-order mark, read as before.
  ReadResult r = ReadModelText("\xEF\xBB\xBFgesim: 1\nname: Gelenkviereck-\xC3\xBC\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.name, "Gelenkviereck-\xC3\xBC");
}

// The counts are of items, whatever they hold: plain numbers keep the test fast (a list of
// 100 000 maps takes seconds to parse).
TEST(ModelReaderTest, SectionsOverTheElementLimitAreRefused) {
  const auto items = [](std::size_t n) {
    return "gesim: 1\ndimension: 2\nconnections: [" + Repeat("0, ", n - 1) + "0]\n";
  };
  const ReadResult over = ReadModelText(items(kMaxElementsPerSection + 1));
  Diagnostic d = FirstError(over);
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("'connections' has 100001 items, more than the limit of 100000"),
            std::string::npos)
      << d.message;
  EXPECT_EQ(over.diagnostics.size(), 1u);
  // At the limit the items are read (and each is found not to be a map).
  const ReadResult at = ReadModelText(items(kMaxElementsPerSection));
  EXPECT_EQ(at.diagnostics.size(), kMaxElementsPerSection);
  EXPECT_NE(FirstError(at).message.find("must be a map"), std::string::npos);
}

// yaml-cpp spends about 0.5 KB a value: 4 MB of "0," took 0.9 GB and 10 s before the limit.
TEST(ModelReaderTest, FilesOverTheValueLimitAreRefusedBeforeTheyAreBuilt) {
  const std::string many =
      "gesim: 1\nname: x\nparameters: [" + Repeat("0,", kMaxYamlValues) + "0]\n";
  Diagnostic d = FirstError(ReadModelText(many));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("more than 1000000 YAML values"), std::string::npos) << d.message;
  // A few lines of nested aliases (the "billion laughs") stand for 9^9 values.
  std::string laughs = "gesim: 1\na0: &a0 [" + Repeat("0, ", 8) + "0]\n";
  for (int i = 1; i <= 8; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + Repeat(prev + ", ", 8) +
              prev + "]\n";
  }
  d = FirstError(ReadModelText(laughs));
  EXPECT_NE(d.message.find("more than 1000000 YAML values"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("an alias counting as what it names"), std::string::npos);
  // One alias to a short law is fine.
  ReadResult r = ReadModelText(
      "gesim: 1\nparameters:\n  - {name: a, value: &v 2}\n  - {name: b, value: *v}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.parameters[1].value.value, 2.0);
}

TEST(ModelReaderTest, TextOverTheSizeLimitIsRefusedUnparsed) {
  const std::string big = "gesim: 1\n#" + std::string(kMaxModelFileBytes, 'x') + "\n";
  const Diagnostic d = FirstError(ReadModelText(big));
  EXPECT_NE(d.message.find("larger than the limit of 64 MiB"), std::string::npos) << d.message;
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gesim_model_reader_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ModelFileTest, LoadModelReadsAFile) {
  Model m = LoadModel(Write("ok.yaml", kFourBar));
  EXPECT_EQ(m.name, "four-bar");
  EXPECT_TRUE(ReadModelFile(Write("ok2.yaml", kFourBar)).ok());
}

TEST_F(ModelFileTest, LoadModelThrowsModelErrorWithFileLineAndElement) {
  const std::string path =
      Write("bad.yaml",
            "gesim: 1\nconstraints:\n  - {name: crank, kind: distance, points: [A, B], "
            "lenght: 1}\n");
  try {
    LoadModel(path);
    FAIL() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.element(), "crank");
    EXPECT_NE(std::string(e.what()).find(path + ":3: error: 'crank': unknown key 'lenght'"),
              std::string::npos)
        << e.what();
  }
}

// /dev/zero was read forever, a FIFO opened twice could block (issue 16): files that are not
// regular are refused without reading, a regular one is read at most one byte past the limit.
TEST_F(ModelFileTest, OnlyRegularFilesAreReadAndOnlyUpToTheLimit) {
  for (const char* device : {"/dev/zero", "/dev/null"}) {
    try {
      ReadModelFileText(device);
      FAIL() << device << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
    }
  }
  const std::string fifo = (dir_ / "pipe.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(ReadModelFileText(fifo), InputError);  // at once: no writer is waited for
  ReadResult r = ReadModelFile(fifo);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_NE(r.diagnostics[0].message.find("pipe.yaml: is not a regular file"), std::string::npos);
  EXPECT_THROW(ReadModelFileText(dir_.string()), InputError);

  const std::string link = (dir_ / "link.yaml").string();
  std::filesystem::create_symlink(Write("real.yaml", "gesim: 1\nname: linked\n"), link);
  EXPECT_EQ(LoadModel(link).name, "linked");

  const std::string big = (dir_ / "big.yaml").string();
  {
    std::ofstream out(big, std::ios::binary);
    out << "gesim: 1\n#";
    const std::string chunk(1 << 20, 'x');
    for (std::size_t i = 0; i <= (kMaxModelFileBytes >> 20); ++i) out << chunk;
  }
  EXPECT_EQ(ReadModelFileText(big).size(), kMaxModelFileBytes + 1);
  try {
    LoadModel(big);
    FAIL() << "a file over the limit was loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the limit of 64 MiB"), std::string::npos)
        << e.what();
  }
}

TEST_F(ModelFileTest, UnreadableFileIsAnInputErrorOrOneDiagnostic) {
  const std::string missing = (dir_ / "missing.yaml").string();
  EXPECT_THROW(LoadModel(missing), InputError);
  ReadResult r = ReadModelFile(missing);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].line, 0);
  EXPECT_NE(r.diagnostics[0].message.find("missing.yaml"), std::string::npos);
}

}  // namespace
}  // namespace gesim::model

namespace gesim::model {
namespace {

// A context model: a 2D mechanism with one parameter.
Model ElementContext() {
  ReadResult r = ReadModelText(
      "gesim: 1\ndimension: 2\nparameters:\n  - {name: L, value: 0.5}\npoints:\n"
      "  - {name: A, fixed: [0, 0]}\n");
  EXPECT_TRUE(r.ok());
  return r.model;
}

TEST(ReadElementText, ReadsOneItemWithTheContextsDimensionAndParameters) {
  const Model context = ElementContext();
  ReadResult r = ReadElementText(context, "points", "{name: B, at: [2*L, L]}");
  ASSERT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : r.diagnostics[0].message);
  ASSERT_EQ(r.model.points.size(), 1u);
  EXPECT_EQ(r.model.points[0].name, "B");
  EXPECT_EQ(r.model.points[0].at[0].value, 1.0);
  EXPECT_EQ(r.model.points[0].at[0].text, "2*L");
  EXPECT_TRUE(r.model.parameters.empty());  // the item alone

  r = ReadElementText(context, "parameters", "{name: M, value: L + 1}");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.model.parameters.size(), 1u);
  EXPECT_EQ(r.model.parameters[0].value.value, 1.5);

  // A 3D point in the 2D model: the file's coordinate count rule.
  EXPECT_FALSE(ReadElementText(context, "points", "{name: C, at: [0, 0, 1]}").ok());
  EXPECT_THROW(ReadElementText(context, "settings", "{tEnd: 1}"), Error);
}

// The same item gives the same message and hint as in a file.
TEST(ReadElementText, ABadItemGetsTheMessageOfTheFile) {
  const Model context = ElementContext();
  const std::string items[][2] = {
      {"constraints", "{name: AB, kind: distance, points: [A, B], lenght: 1}"},
      {"drivers", "{name: d, kind: coordinate, point: A, axis: w, law: {type: linear}}"},
      {"points", "{name: B, at: [0, 1], fixed: [0, 1]}"},
      {"parameters", "{name: pi, value: 3}"},
      {"outputs", "{name: o, kind: nonsense}"},
      {"points", "{name: B, at: [0, q]}"},
  };
  for (const auto& [section, item] : items) {
    // The file with the item in its section (points and parameters already have one).
    std::string text = "gesim: 1\ndimension: 2\nparameters:\n  - {name: L, value: 0.5}\n";
    if (section == "parameters") text += "  - " + item + "\n";
    text += "points:\n  - {name: A, fixed: [0, 0]}\n";
    if (section == "points") text += "  - " + item + "\n";
    if (section != "parameters" && section != "points") text += section + ":\n  - " + item + "\n";
    const ReadResult in_file = ReadModelText(text);
    const ReadResult alone = ReadElementText(context, section, item);
    ASSERT_FALSE(in_file.ok()) << item;
    ASSERT_FALSE(alone.ok()) << item;
    EXPECT_EQ(alone.diagnostics[0].message, in_file.diagnostics[0].message) << item;
    EXPECT_EQ(alone.diagnostics[0].hint, in_file.diagnostics[0].hint) << item;
    EXPECT_EQ(alone.diagnostics[0].line, 1) << item;
  }
  // Text that is not YAML: the file's malformed-YAML message.
  const ReadResult malformed = ReadElementText(context, "points", "{name: B, at: [0, 1}");
  ASSERT_FALSE(malformed.ok());
  EXPECT_NE(malformed.diagnostics[0].message.find("malformed YAML"), std::string::npos);
}

}  // namespace
}  // namespace gesim::model
