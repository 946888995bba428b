#include "gesim/tuning/table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::tuning {
namespace {

Table Sample() {
  Table t;
  t.name = "table9";
  t.title = "Table 9: a test";
  t.columns = {"configuration", "seconds", "runs", "note"};
  t.rows = {{"E=2 I=1 dense-blis", "0.0125", "3", "a, \"quoted\" | piped"},
            {"E=1 I=1 sparse-klu", "1e-05", "1", ""}};
  t.notes = {"seconds of the step loop"};
  return t;
}

TEST(Table, MarkdownHasTheTitleAHeaderARuleAndEscapedPipes) {
  const std::string md = FormatTables({Sample()}, TableFormat::kMarkdown);
  EXPECT_EQ(md.rfind("### Table 9: a test\n\n| configuration | seconds | runs | note |\n"
                     "|---|---|---|---|\n",
                     0),
            0u)
      << md;
  EXPECT_NE(md.find("| E=2 I=1 dense-blis | 0.0125 | 3 | a, \"quoted\" \\| piped |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("\nseconds of the step loop\n"), std::string::npos);
  Table empty = Sample();
  empty.rows.clear();
  EXPECT_NE(FormatTables({empty}, TableFormat::kMarkdown).find("(no data)"), std::string::npos);
}

TEST(Table, MarkdownTableAlignsTheColumnsAsked) {
  Table t = Sample();
  t.align = {ColumnAlign::kLeft, ColumnAlign::kRight, ColumnAlign::kRight};  // "note": left
  const std::string md = FormatMarkdownTable(t);
  EXPECT_EQ(md.rfind("| configuration | seconds | runs | note |\n|---|---:|---:|---|\n", 0), 0u)
      << md;
  // The table alone is what FormatTables puts under its heading.
  t.align.clear();
  EXPECT_NE(FormatTables({t}, TableFormat::kMarkdown).find(FormatMarkdownTable(t)),
            std::string::npos);
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 2 + static_cast<long>(t.rows.size()));
}

TEST(Table, CsvQuotesCellsWithCommasOrQuotes) {
  const std::string csv = FormatTables({Sample()}, TableFormat::kCsv);
  EXPECT_EQ(csv,
            "table,configuration,seconds,runs,note\n"
            "table9,E=2 I=1 dense-blis,0.0125,3,\"a, \"\"quoted\"\" | piped\"\n"
            "table9,E=1 I=1 sparse-klu,1e-05,1,\n");
  // A carriage return is quoted too, or a spreadsheet ends the row there.
  Table cr = Sample();
  cr.rows = {{"a\rb", "1", "2", "x"}};
  EXPECT_NE(FormatTables({cr}, TableFormat::kCsv).find("table9,\"a\rb\",1,2,x\n"),
            std::string::npos);
}

TEST(Table, JsonWritesNumbersAsNumbers) {
  const auto j = nlohmann::json::parse(FormatTables({Sample()}, TableFormat::kJson));
  const auto& rows = j["table9"]["rows"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["configuration"], "E=2 I=1 dense-blis");
  EXPECT_DOUBLE_EQ(rows[0]["seconds"].get<double>(), 0.0125);
  EXPECT_TRUE(rows[0]["runs"].is_number_integer());
  EXPECT_EQ(rows[0]["runs"], 3);
  EXPECT_DOUBLE_EQ(rows[1]["seconds"].get<double>(), 1e-5);
  EXPECT_TRUE(rows[1]["note"].is_null());
  EXPECT_EQ(j["table9"]["title"], "Table 9: a test");
  EXPECT_EQ(j["table9"]["notes"][0], "seconds of the step loop");
}

TEST(Table, FormatsAndParsing) {
  EXPECT_EQ(ParseTableFormat("md"), TableFormat::kMarkdown);
  EXPECT_EQ(ParseTableFormat("csv"), TableFormat::kCsv);
  EXPECT_EQ(ParseTableFormat("json"), TableFormat::kJson);
  EXPECT_THROW(ParseTableFormat("xml"), ArgumentError);
  EXPECT_EQ(FormatSeconds(0.000123456), "0.0001235");
  EXPECT_EQ(FormatPercent(12.345), "12.3");
  EXPECT_EQ(FormatSeconds(std::nan("")), "");
}

}  // namespace
}  // namespace gesim::tuning
