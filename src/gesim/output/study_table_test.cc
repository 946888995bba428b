#include "gesim/output/study_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gesim/core/error.h"

namespace gesim::output {
namespace {

StudyTable TwoRows() {
  StudyTable t;
  t.quantities = {"l", "tEnd"};
  t.outputs = {"piston", "angle"};
  StudyRow ok;
  ok.variant = 0;
  ok.values = {0.1, 1.0 / 3.0};
  ok.assembled = true;
  ok.max_residual = 1.25e-17;
  ok.outputs = {{-0.1, 0.3, 0.2999999999999999}, {1e-300, 2.5, -7}};
  StudyRow bad;
  bad.variant = 1;
  bad.values = {0.05, 2};
  bad.group = "rod";
  bad.time = 0.135;
  bad.step = 27;
  bad.kind = "no-convergence";
  bad.reason = "group 'rod' at t = 0.135, \"residual\" 4e-5\nsecond line";
  bad.max_residual = 3e-17;
  t.rows = {ok, bad};
  return t;
}

TEST(StudyTable, CsvRoundTripsEveryNumberToTheBitAndEveryText) {
  const StudyTable t = TwoRows();
  const std::string csv = FormatStudyCsv(t);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "variant,l,tEnd,status,group,time,step,kind,reason,max_residual,piston:min,"
            "piston:max,piston:final,angle:min,angle:max,angle:final");
  const StudyTable back = ParseStudyCsv(csv, "study.csv");
  EXPECT_EQ(back.quantities, t.quantities);
  EXPECT_EQ(back.outputs, t.outputs);
  ASSERT_EQ(back.rows.size(), 2u);
  const StudyRow& a = back.rows[0];
  EXPECT_TRUE(a.assembled);
  EXPECT_EQ(a.values, t.rows[0].values);
  EXPECT_EQ(a.max_residual, 1.25e-17);
  ASSERT_EQ(a.outputs.size(), 2u);
  EXPECT_EQ(a.outputs[0].final, 0.2999999999999999);
  EXPECT_EQ(a.outputs[1].min, 1e-300);
  EXPECT_TRUE(std::isnan(a.time));
  EXPECT_EQ(a.step, -1);
  const StudyRow& b = back.rows[1];
  EXPECT_FALSE(b.assembled);
  EXPECT_EQ(b.reason, t.rows[1].reason);  // comma, quotes and a line break survive
  EXPECT_EQ(b.group, "rod");
  EXPECT_EQ(b.time, 0.135);
  EXPECT_EQ(b.step, 27);
  EXPECT_TRUE(b.outputs.empty());
  EXPECT_EQ(FormatStudyCsv(back), csv);
}

TEST(StudyTable, RefusesOtherFilesNamingTheLine) {
  EXPECT_THROW(ParseStudyCsv("t,q:x\n0,1\n", "traj.csv"), InputError);
  std::string csv = FormatStudyCsv(TwoRows());
  csv += "2,0.1\n";
  try {
    ParseStudyCsv(csv, "study.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("study.csv:5:"), std::string::npos) << e.what();
  }
  std::string wrong = FormatStudyCsv(TwoRows());
  wrong.replace(wrong.find(",assembled,"), 11, ",maybe,");
  EXPECT_THROW(ParseStudyCsv(wrong, "study.csv"), InputError);
}

TEST(StudyTable, RefusesVariantAndStepNumbersOutsideAnInt) {
  // One failed row: "3,0.05,failed,rod,0.135,STEP,..." (variant 3, step 27).
  StudyTable t;
  t.quantities = {"l"};
  StudyRow bad;
  bad.variant = 3;
  bad.values = {0.05};
  bad.group = "rod";
  bad.time = 0.135;
  bad.step = 27;
  bad.kind = "no-convergence";
  bad.reason = "r";
  t.rows = {bad};
  const std::string csv = FormatStudyCsv(t);
  const std::size_t row = csv.find('\n') + 1;
  ASSERT_EQ(csv.compare(row, 2, "3,"), 0) << csv;
  const std::size_t step = csv.find(",27,", row);
  ASSERT_NE(step, std::string::npos) << csv;
  const auto with_variant = [&](const std::string& v) {
    return csv.substr(0, row) + v + csv.substr(row + 1);
  };
  const auto with_step = [&](const std::string& v) {
    return csv.substr(0, step + 1) + v + csv.substr(step + 3);
  };
  EXPECT_EQ(ParseStudyCsv(with_variant("2147483647"), "study.csv").rows[0].variant, 2147483647);
  EXPECT_EQ(ParseStudyCsv(with_step("2147483647"), "study.csv").rows[0].step, 2147483647);
  EXPECT_EQ(ParseStudyCsv(with_step("-1"), "study.csv").rows[0].step, -1);
  EXPECT_EQ(ParseStudyCsv(with_step(""), "study.csv").rows[0].step, -1);
  for (const std::string v : {"2147483648", "1e300", "-1", "inf", "nan", "2.5"}) {
    EXPECT_THROW(ParseStudyCsv(with_variant(v), "study.csv"), InputError) << v;
  }
  for (const std::string v : {"2147483648", "1e300", "-2", "-1e300", "inf", "nan", "2.5"}) {
    try {
      ParseStudyCsv(with_step(v), "study.csv");
      ADD_FAILURE() << v;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("study.csv:2: not a study table: bad step"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace gesim::output
