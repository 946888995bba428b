#include "gesim/output/plot_font.h"

#include <gtest/gtest.h>

#include <string>

namespace gesim::output {
namespace {

TEST(PlotFontTest, WidthsAreProportionalAndScaleWithSize) {
  EXPECT_EQ(PlotTextWidth("", 12), 0.0);
  EXPECT_GT(PlotTextWidth("W", 12), PlotTextWidth("i", 12));
  // Tabular digits: tick labels of equal length line up.
  for (char c = '1'; c <= '9'; ++c) {
    EXPECT_DOUBLE_EQ(PlotTextWidth(std::string(1, c), 12), PlotTextWidth("0", 12)) << c;
  }
  const double at12 = PlotTextWidth("leg1_length", 12), at16 = PlotTextWidth("leg1_length", 16);
  EXPECT_GT(at12, 40.0);  // 11 characters of a 12 px font, not a placeholder
  EXPECT_NEAR(at16 / at12, 16.0 / 12.0, 0.12);
  // Advances add up (up to the hinting's whole pixels per glyph).
  EXPECT_NEAR(PlotTextWidth("leg1", 12) + PlotTextWidth("_length", 12), at12, 1.0);
}

TEST(PlotFontTest, InvalidUtf8BecomesQuestionMarks) {
  EXPECT_EQ(PlotText("q:B.x"), "q:B.x");
  EXPECT_EQ(PlotText("caf\xc3\xa9"), "caf\xc3\xa9");        // é, valid
  EXPECT_EQ(PlotText("\xe2\x82\xac 5"), "\xe2\x82\xac 5");  // €, three bytes
  EXPECT_EQ(PlotText("caf\xe9"), "caf?");                   // Latin-1 é
  EXPECT_EQ(PlotText("\xc0\xaf"), "??");                    // overlong '/'
  EXPECT_EQ(PlotText("\xed\xa0\x80"), "???");               // a surrogate
  EXPECT_EQ(PlotText("a\xe2\x82"), "a??");                  // cut short
  EXPECT_EQ(PlotText("\xf4\x90\x80\x80"), "????");          // past U+10FFFF
  EXPECT_DOUBLE_EQ(PlotTextWidth("x\xff", 12), PlotTextWidth("x?", 12));
}

}  // namespace
}  // namespace gesim::output
