#include "gesim/output/font_atlas.h"

#include <gtest/gtest.h>

#include <string>

namespace gesim::output {
namespace {

TEST(FontAtlasTest, EveryPrintableGlyphHasSaneMetrics) {
  for (double size : {12.0, 16.0}) {
    const Font& font = SansFont(size);
    EXPECT_EQ(font.size(), static_cast<int>(size));
    for (char c = ' '; c <= '~'; ++c) {
      const Glyph& g = font.glyph(c);
      EXPECT_GT(g.advance, 0) << c;
      EXPECT_LE(g.top, font.ascender() + 1) << c;
      EXPECT_LE(g.height - g.top, font.descender() + 1) << c;
      if (c != ' ') {
        EXPECT_GT(g.width * g.height, 0) << c;
        double ink = 0.0;
        for (int y = 0; y < g.height; ++y) {
          for (int x = 0; x < g.width; ++x) ink += g.At(x, y);
        }
        EXPECT_GT(ink, 0.5) << c;  // something is drawn
      }
    }
  }
}

TEST(FontAtlasTest, ShapesAreRecognisable) {
  const Font& font = SansFont(12);
  // 'l' is a vertical bar: full coverage somewhere in each row; '-' is one short row.
  const Glyph& l = font.glyph('l');
  EXPECT_GE(l.height, 8);
  for (int y = 0; y < l.height; ++y) {
    double row = 0.0;
    for (int x = 0; x < l.width; ++x) row += l.At(x, y);
    EXPECT_GT(row, 0.5) << y;
  }
  const Glyph& dash = font.glyph('-');
  EXPECT_LE(dash.height, 2);
  EXPECT_GT(dash.width, dash.height);
  // Proportional: W is wider than i, digits share one advance (tables line up).
  EXPECT_GT(font.glyph('W').advance, font.glyph('i').advance);
  for (char c = '0'; c <= '9'; ++c) EXPECT_EQ(font.glyph(c).advance, font.glyph('0').advance);
  EXPECT_GT(SansFont(16).TextWidth("leg1_length"), font.TextWidth("leg1_length"));
}

TEST(FontAtlasTest, OutsideAsciiIsAQuestionMark) {
  const Font& font = SansFont(12);
  EXPECT_EQ(&font.glyph('\xe9'), &font.glyph('?'));
  EXPECT_EQ(&font.glyph('\n'), &font.glyph('?'));
  EXPECT_EQ(font.TextWidth("ab"), font.glyph('a').advance + font.glyph('b').advance);
  EXPECT_EQ(font.glyph('A').At(-1, 0), 0.0);
}

}  // namespace
}  // namespace gesim::output
