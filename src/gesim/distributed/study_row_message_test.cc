#include "gesim/distributed/study_row_message.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <string>

#include "gesim/core/error.h"

namespace gesim::distributed {
namespace {

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

output::StudyRow Assembled() {
  output::StudyRow row;
  row.variant = 41;
  row.values = {0.1, -0.0, std::numeric_limits<double>::denorm_min(), 1e308};
  row.assembled = true;
  row.max_residual = 3.0e-15;
  row.outputs = {{-1.5, 2.25, 0.1 + 0.2}, {output::kNotAvailable, 0.0, -0.0}};
  return row;
}

TEST(StudyRowMessageTest, AnAssembledRowComesBackBitForBit) {
  const output::StudyRow row = Assembled();
  const output::StudyRow back = DecodeStudyRow(EncodeStudyRow(row));
  EXPECT_EQ(back.variant, 41);
  ASSERT_EQ(back.values.size(), row.values.size());
  for (std::size_t i = 0; i < row.values.size(); ++i) {
    EXPECT_EQ(Bits(back.values[i]), Bits(row.values[i])) << i;
  }
  EXPECT_TRUE(back.assembled);
  EXPECT_EQ(back.step, -1);
  EXPECT_EQ(Bits(back.time), Bits(row.time));  // the NaN of "not available"
  EXPECT_EQ(Bits(back.max_residual), Bits(3.0e-15));
  ASSERT_EQ(back.outputs.size(), 2u);
  EXPECT_EQ(Bits(back.outputs[0].final), Bits(0.1 + 0.2));
  EXPECT_EQ(Bits(back.outputs[1].min), Bits(output::kNotAvailable));
  EXPECT_EQ(Bits(back.outputs[1].final), Bits(-0.0));
}

TEST(StudyRowMessageTest, AFailedRowKeepsItsTextsWithCommasQuotesLineBreaksAndNul) {
  output::StudyRow row;
  row.variant = 7;
  row.values = {0.055};
  row.group = "rod";
  row.time = 0.09;
  row.step = 18;
  row.kind = "no-convergence";
  row.reason = std::string("residual 1e-3, \"rod\"\nafter 50 iterations\0tail", 44);
  row.max_residual = 1e-3;
  const output::StudyRow back = DecodeStudyRow(EncodeStudyRow(row));
  EXPECT_FALSE(back.assembled);
  EXPECT_EQ(back.group, "rod");
  EXPECT_EQ(Bits(back.time), Bits(0.09));
  EXPECT_EQ(back.step, 18);
  EXPECT_EQ(back.kind, "no-convergence");
  EXPECT_EQ(back.reason, row.reason);
  EXPECT_EQ(back.reason.size(), 44u);
  EXPECT_TRUE(back.outputs.empty());
}

TEST(StudyRowMessageTest, TheLayoutIsTheDocumentedOne) {
  output::StudyRow row;
  row.variant = 258;  // 0x102
  row.values = {1.0};
  const std::string bytes = EncodeStudyRow(row);
  // magic 4, variant 4, n 4 + 8, flag 1, group 4, time 8, step 4, kind 4, reason 4, residual 8,
  // m 4.
  ASSERT_EQ(bytes.size(), 4u + 4 + 12 + 1 + 4 + 8 + 4 + 4 + 4 + 8 + 4);
  EXPECT_EQ(bytes.substr(0, 4), "GSR1");
  EXPECT_EQ(bytes.substr(4, 4), std::string("\x02\x01\x00\x00", 4));  // little-endian
  EXPECT_EQ(bytes.substr(8, 4), std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(bytes.substr(12, 8), std::string("\x00\x00\x00\x00\x00\x00\xf0\x3f", 8));  // 1.0
}

TEST(StudyRowMessageTest, ACorruptMessageIsRefusedNotMisread) {
  const std::string good = EncodeStudyRow(Assembled());
  for (std::size_t cut = 0; cut < good.size(); ++cut) {
    EXPECT_THROW(DecodeStudyRow(good.substr(0, cut)), Error) << cut;
  }
  EXPECT_THROW(DecodeStudyRow(good + "x"), Error);
  std::string magic = good;
  magic[3] = '2';
  EXPECT_THROW(DecodeStudyRow(magic), Error);
  std::string flag = good;
  flag[4 + 4 + 4 + 4 * 8] = 2;  // the assembled byte after four values
  EXPECT_THROW(DecodeStudyRow(flag), Error);
  std::string count = good;
  count[8] = '\xff';  // 255 values where 4 are
  try {
    DecodeStudyRow(count);
    ADD_FAILURE() << "a count beyond the message was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("study row message: a count of 255 overruns"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gesim::distributed
