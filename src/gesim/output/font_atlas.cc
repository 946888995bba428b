#include "gesim/output/font_atlas.h"

#include <array>
#include <cstddef>

namespace gesim::output {

namespace {

struct AtlasGlyph {
  int advance, left, top;
  unsigned width, height;
  std::size_t offset;
};

#include "gesim/output/font_atlas_data.inc"

constexpr int kFirst = 32;
constexpr int kCount = 95;

std::array<Glyph, kCount> Expand(const AtlasGlyph* atlas, const char* coverage) {
  std::array<Glyph, kCount> out;
  for (int i = 0; i < kCount; ++i) {
    const AtlasGlyph& a = atlas[i];
    out[static_cast<std::size_t>(i)] = {
        a.advance,          a.left, a.top, static_cast<int>(a.width), static_cast<int>(a.height),
        coverage + a.offset};
  }
  return out;
}

}  // namespace

double Glyph::At(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return 0.0;
  const char c = coverage[y * width + x];
  const int v = c >= 'a' ? c - 'a' + 10 : c - '0';
  return v / 15.0;
}

const Glyph& Font::glyph(char c) const {
  const int i = static_cast<unsigned char>(c) - kFirst;
  return glyphs_[i >= 0 && i < kCount ? i : '?' - kFirst];
}

int Font::TextWidth(std::string_view text) const {
  int width = 0;
  for (char c : text) width += glyph(c).advance;
  return width;
}

const Font& SansFont(double pixel_size) {
  static const std::array<Glyph, kCount> glyphs12 = Expand(kGlyphs12, kCoverage12);
  static const std::array<Glyph, kCount> glyphs16 = Expand(kGlyphs16, kCoverage16);
  static const Font font12(12, kAscender12, kDescender12, glyphs12.data());
  static const Font font16(16, kAscender16, kDescender16, glyphs16.data());
  return pixel_size < 14.0 ? font12 : font16;
}

}  // namespace gesim::output
