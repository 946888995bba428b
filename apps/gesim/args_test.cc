#include "args.h"

#include <gtest/gtest.h>

#include "gesim/core/error.h"
#include "usage_error.h"

namespace gesim::cli {
namespace {

ArgParser RunParser() {
  ArgParser parser("gesim run", "FILE", "Runs.");
  parser.Option("out", 0, "DIR", "output folder")
      .Option("set", 0, "KEY=VALUE", "override", true)
      .Option("output", 'o', "FILE", "file")
      .Flag("json", 0, "json output")
      .Positionals(1, 1, "FILE");
  return parser;
}

std::string UsageMessage(const ArgParser& parser, const std::vector<std::string>& args) {
  try {
    parser.Parse(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(ArgsTest, LongShortAndEqualsForms) {
  const Args a = RunParser().Parse(
      {"m.yaml", "--out", "dir", "--set=tEnd=2", "--set", "L1=0.3", "-o", "x.svg", "--json"});
  EXPECT_EQ(a.positional, std::vector<std::string>{"m.yaml"});
  EXPECT_EQ(a.Value("out"), "dir");
  EXPECT_EQ(a.Values("set"), (std::vector<std::string>{"tEnd=2", "L1=0.3"}));
  EXPECT_EQ(a.Value("output"), "x.svg");
  EXPECT_TRUE(a.Has("json"));
  EXPECT_FALSE(a.Has("missing"));
  EXPECT_EQ(a.Value("missing", "fallback"), "fallback");
  EXPECT_FALSE(a.help);
}

TEST(ArgsTest, DoubleDashEndsOptionsAndNegativeNumbersArePositional) {
  ArgParser parser("gesim x", "", "");
  parser.Positionals(0, 3, "ARGS");
  const Args a = parser.Parse({"-1.5", "--", "--not-an-option"});
  EXPECT_EQ(a.positional, (std::vector<std::string>{"-1.5", "--not-an-option"}));
}

TEST(ArgsTest, HelpSkipsThePositionalCheck) {
  const Args a = RunParser().Parse({"--help"});
  EXPECT_TRUE(a.help);
  const std::string help = RunParser().Help();
  EXPECT_NE(help.find("usage: gesim run FILE"), std::string::npos);
  EXPECT_NE(help.find("--set KEY=VALUE"), std::string::npos);
  EXPECT_NE(help.find("(repeatable)"), std::string::npos);
  EXPECT_NE(help.find("-o, --output FILE"), std::string::npos);
}

TEST(ArgsTest, ErrorsNameTheCommandAndOption) {
  const ArgParser p = RunParser();
  EXPECT_EQ(UsageMessage(p, {"m.yaml", "--outt", "d"}),
            "gesim run: unknown option '--outt' (did you mean '--out'?); see 'gesim run --help'");
  EXPECT_NE(UsageMessage(p, {"m.yaml", "--out"}).find("--out needs a value (DIR)"),
            std::string::npos);
  EXPECT_NE(UsageMessage(p, {"m.yaml", "--out", "a", "--out", "b"}).find("--out given twice"),
            std::string::npos);
  EXPECT_NE(UsageMessage(p, {"m.yaml", "--json=yes"}).find("--json takes no value"),
            std::string::npos);
  EXPECT_NE(UsageMessage(p, {}).find("missing FILE"), std::string::npos);
  EXPECT_NE(UsageMessage(p, {"a.yaml", "b.yaml"}).find("unexpected argument 'b.yaml'"),
            std::string::npos);
  EXPECT_NE(UsageMessage(p, {"a.yaml", "-x"}).find("unknown option '-x'"), std::string::npos);
}

TEST(ArgsTest, ExtraOptionsCollectParameterPairs) {
  ArgParser parser("gesim new", "NAME", "");
  parser.Option("output", 'o', "FILE", "").Positionals(0, 1, "NAME").ExtraOptions("params");
  const Args a = parser.Parse(
      {"stewart", "--base-radius", "1.2", "--height=-0.5", "--x", "-3", "-o", "s.yaml"});
  ASSERT_EQ(a.extra.size(), 3u);
  EXPECT_EQ(a.extra[0], (std::pair<std::string, std::string>{"base-radius", "1.2"}));
  EXPECT_EQ(a.extra[1], (std::pair<std::string, std::string>{"height", "-0.5"}));
  EXPECT_EQ(a.extra[2], (std::pair<std::string, std::string>{"x", "-3"}));
  EXPECT_EQ(a.Value("output"), "s.yaml");
  EXPECT_NE(UsageMessage(parser, {"stewart", "--legs"}).find("--legs needs a value"),
            std::string::npos);
}

TEST(ArgsTest, StrictNumbers) {
  EXPECT_EQ(ParseInt("--steps", "250", 1), 250);
  EXPECT_THROW(ParseInt("--steps", "25x", 1), UsageError);
  EXPECT_THROW(ParseInt("--steps", "", 1), UsageError);
  EXPECT_THROW(ParseInt("--steps", "0", 1), UsageError);
  EXPECT_DOUBLE_EQ(ParseDouble("--set tEnd", "1e-3"), 1e-3);
  EXPECT_THROW(ParseDouble("--set tEnd", "1e-3s"), UsageError);
  EXPECT_THROW(ParseDouble("--set tEnd", "inf"), UsageError);
  EXPECT_EQ(ParseIntList("--sizes", "12,36,400", 1), (std::vector<int>{12, 36, 400}));
  EXPECT_THROW(ParseIntList("--sizes", "12,,36", 1), UsageError);  // an empty item
  EXPECT_THROW(ParseIntList("--sizes", "", 1), UsageError);
  EXPECT_THROW(ParseIntList("--sparsity", "50,7O", 0), UsageError);  // a letter O
  EXPECT_THROW(ParseIntList("--sizes", "12,0", 1), UsageError);      // below the minimum
}

}  // namespace
}  // namespace gesim::cli
