#include "gesim/model/structure_report.h"

#include <gtest/gtest.h>

namespace gesim::model {
namespace {

TEST(StructureReport, MakeDiagnosticTakesEachFieldFromItsArgument) {
  const Diagnostic d = MakeDiagnostic({12, 4}, "crank", "length must be positive", "give > 0");
  EXPECT_EQ(d.line, 12);
  EXPECT_EQ(d.column, 4);
  EXPECT_EQ(d.element, "crank");
  EXPECT_EQ(d.message, "length must be positive");
  EXPECT_EQ(d.hint, "give > 0");
  EXPECT_EQ(d.severity, Diagnostic::Severity::kError);
  EXPECT_EQ(d.Format("m.yaml"), "m.yaml:12:4: error: 'crank': length must be positive; give > 0");
  EXPECT_EQ(MakeDiagnostic({}, "", "m", "h", Diagnostic::Severity::kWarning).severity,
            Diagnostic::Severity::kWarning);
}

TEST(StructureReport, InRangeReportsAtTheKeyElseAtTheSection) {
  StructureReport report;
  const KeyLocations keys = {{"dimT", {7, 3}}};
  const Location section{5, 1};
  EXPECT_TRUE(report.InRange(12, 1, 20, keys, section, "scenario", "dimT", "hint"));
  EXPECT_TRUE(report.InRange(1000, 1, -1, keys, section, "scenario", "dimT", "hint"));
  EXPECT_FALSE(report.InRange(0, 1, 20, keys, section, "scenario", "dimT", "give one"));
  EXPECT_FALSE(report.InRange(-2, 0, -1, keys, section, "scenario", "numSG", "give none"));
  const Diagnostics d = report.Finish();
  ASSERT_EQ(d.size(), 2u);
  // File order: the section's line (5) before the key's (7).
  EXPECT_EQ(d[0].message, "numSG must be at least 0, not -2");
  EXPECT_EQ(d[0].line, 5);
  EXPECT_EQ(d[1].message, "dimT must be from 1 to 20, not 0");
  EXPECT_EQ(d[1].line, 7);
  EXPECT_EQ(d[1].column, 3);
  EXPECT_EQ(d[1].element, "scenario");
  EXPECT_EQ(d[1].hint, "give one");
  EXPECT_EQ(d[1].severity, Diagnostic::Severity::kError);
}

TEST(StructureReport, FinishKeepsTheOrderOfFindingsOnOneLine) {
  StructureReport report;
  report.Add({3, 1}, "b", "second on line 3", "");
  report.Add({}, "", "built in code", "");
  report.Add({3, 9}, "c", "third on line 3", "", Diagnostic::Severity::kWarning);
  const Diagnostics d = report.Finish();
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].message, "built in code");
  EXPECT_EQ(d[1].message, "second on line 3");
  EXPECT_EQ(d[2].message, "third on line 3");
  EXPECT_EQ(d[2].severity, Diagnostic::Severity::kWarning);
}

TEST(StructureReport, AtAndBlank) {
  const KeyLocations keys = {{"gpus", {4, 2}}, {"mode", {0, 0}}};
  EXPECT_EQ(StructureReport::At(keys, "gpus", {1, 1}).line, 4);
  EXPECT_EQ(StructureReport::At(keys, "mode", {1, 1}).line, 1);  // no line: the fallback
  EXPECT_EQ(StructureReport::At(keys, "absent", {2, 1}).line, 2);
  EXPECT_TRUE(StructureReport::Blank(""));
  EXPECT_TRUE(StructureReport::Blank(" \t\n"));
  EXPECT_FALSE(StructureReport::Blank(" dense-small "));
}

}  // namespace
}  // namespace gesim::model
