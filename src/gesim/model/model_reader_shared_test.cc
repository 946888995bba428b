// The sections of both kinds of model (model_reader_shared.cc): parameters, groups, scripts,
// config.
#include <gtest/gtest.h>

#include <string>

#include "gesim/model/model_reader.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Dump;
using fixture::FirstError;

TEST(ModelReaderTest, ParametersMayUseEarlierParametersOnly) {
  ReadResult r = ReadModelText(
      "gesim: 1\nparameters:\n  - {name: a, value: 2}\n  - {name: b, value: \"a^2 + 1\"}\n"
      "  - {name: c, value: \"b*a\"}\n");
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_EQ(r.model.parameters[2].value.value, 10.0);
  Diagnostic d = FirstError(ReadModelText(
      "gesim: 1\nparameters:\n  - {name: b, value: \"2*a\"}\n  - {name: a, value: 1}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.hint.find("evaluated in order"), std::string::npos) << d.hint;
}

TEST(ModelReaderTest, ReservedParameterNamesAreRejected) {
  Diagnostic d = FirstError(ReadModelText("gesim: 1\nparameters:\n  - {name: pi, value: 3}\n"));
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("reserved"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nparameters:\n  - {name: \"my length\", value: 3}\n"));
  EXPECT_NE(d.message.find("word usable in expressions"), std::string::npos);
}

TEST(ModelReaderTest, ThreadsAreExIStringsAndNothingElse) {
  auto threads = [](const std::string& list) {
    return ReadModelText("gesim: 1\nscripts:\n  threads: " + list + "\n");
  };
  Diagnostic d = FirstError(threads("[[2, 1]]"));
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.element, "scripts");
  EXPECT_NE(d.message.find("must be the text \"ExI\", not the list [2, 1]"), std::string::npos)
      << d.message;
  EXPECT_NE(d.hint.find("write \"2x1\" instead"), std::string::npos) << d.hint;
  for (const char* bad : {"[\"2*1\"]", "[\"2X1\"]", "[\"x1\"]", "[\"2x\"]", "[\"2x1x1\"]",
                          "[\"-1x2\"]", "[\" 2x1\"]", "[2]", "[\"99999999999x1\"]"}) {
    d = FirstError(threads(bad));
    EXPECT_EQ(d.line, 3) << bad;
    EXPECT_NE(d.message.find("an entry of 'threads' must be \"ExI\""), std::string::npos)
        << bad << ": " << d.message;
  }
  d = FirstError(threads("\"2x1\""));
  EXPECT_NE(d.message.find("'threads' must be a list, not '2x1'"), std::string::npos) << d.message;
  ReadResult r = threads("[]");  // empty: every pair up to maxThreads
  ASSERT_TRUE(r.ok()) << Dump(r.diagnostics);
  EXPECT_TRUE(r.model.scripts.threads.empty());
  d = FirstError(ReadModelText("gesim: 1\nscripts: {gpus: [0, one]}\n"));
  EXPECT_NE(d.message.find("an entry of 'gpus' must be a whole number, not 'one'"),
            std::string::npos)
      << d.message;
  d = FirstError(ReadModelText("gesim: 1\nscripts: {backend: [dense-small]}\n"));
  EXPECT_NE(d.message.find("unknown key 'backend' in scripts"), std::string::npos);
  EXPECT_NE(d.hint.find("maxThreads, threads, gpus, backends"), std::string::npos);
}

TEST(ModelReaderTest, ConfigKeysAreCheckedWithTheirLines) {
  Diagnostic d = FirstError(ReadModelText("gesim: 1\nconfig:\n  mode: simple\n  threads: 2\n"));
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.element, "config");
  EXPECT_NE(d.message.find("unknown key 'threads' in config"), std::string::npos);
  EXPECT_NE(d.hint.find("explicitThreads, implicitThreads"), std::string::npos) << d.hint;
  d = FirstError(ReadModelText("gesim: 1\nconfig:\n  mode: simple\n  repetitions: three\n"));
  EXPECT_EQ(d.line, 4);
  EXPECT_NE(d.message.find("'repetitions' must be a whole number"), std::string::npos);
  d = FirstError(ReadModelText("gesim: 1\nconfig: {backend: [a, b]}\n"));
  EXPECT_NE(d.message.find("'backend' must be a backend choice, not a list"), std::string::npos)
      << d.message;
  d = FirstError(ReadModelText("gesim: 1\nconfig: simple\n"));
  EXPECT_NE(d.message.find("'config' must be a map"), std::string::npos);
}

TEST(ModelReaderTest, GroupsAutoAsksForTheAutomaticDecomposition) {
  const std::string text =
      "gesim: 1\ndimension: 2\npoints:\n  - {name: A, fixed: [0, 0]}\n"
      "groups: auto\n";
  ReadResult r = ReadModelText(text);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.model.auto_groups);
  EXPECT_TRUE(r.model.groups.empty());
  EXPECT_EQ(r.model.auto_groups_where.line, 5);
  ReadResult absent = ReadModelText("gesim: 1\ndimension: 2\n");
  ASSERT_TRUE(absent.ok());
  EXPECT_FALSE(absent.model.auto_groups);
}

TEST(ModelReaderTest, GroupsAnotherWordIsAnErrorThatOffersAuto) {
  ReadResult r = ReadModelText("gesim: 1\ndimension: 2\ngroups: automatic\n");
  const Diagnostic d = FirstError(r);
  EXPECT_EQ(d.line, 3);
  EXPECT_NE(d.message.find("a list of groups or 'auto', not 'automatic'"), std::string::npos)
      << d.message;
  EXPECT_NE(d.hint.find("groups: auto"), std::string::npos) << d.hint;
}

}  // namespace
}  // namespace gesim::model
