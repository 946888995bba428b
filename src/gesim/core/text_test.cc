#include "gesim/core/text.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace gesim {
namespace {

TEST(Join, PutsTheSeparatorBetweenItemsOnly) {
  EXPECT_EQ(Join({}), "");
  EXPECT_EQ(Join({"a"}), "a");
  EXPECT_EQ(Join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(Join({"gpu", "cpu"}, ","), "gpu,cpu");
  // An empty item still gets its separators: the item count survives.
  EXPECT_EQ(Join({"", "b", ""}, "|"), "|b|");
}

// Reads one CSV field as RFC 4180 does: the inverse CsvField must have.
std::string ReadField(const std::string& text) {
  if (text.empty() || text.front() != '"') return text;
  std::string out;
  for (std::size_t i = 1; i + 1 < text.size(); ++i) {
    out += text[i];
    if (text[i] == '"') ++i;  // a doubled quote stands for one
  }
  return out;
}

TEST(CsvField, QuotesExactlyTheFieldsThatNeedItAndRoundTrips) {
  EXPECT_EQ(CsvField("plain text"), "plain text");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField("carriage\rreturn"), "\"carriage\rreturn\"");
  for (const std::string field : {"x", "a,b", "\"", "\"\"", "q\"uo,te\r\n", ",", "line\r"}) {
    EXPECT_EQ(ReadField(CsvField(field)), field) << field;
  }
}

}  // namespace
}  // namespace gesim
