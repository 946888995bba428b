#include "gesim/output/png_writer.h"

#include <gtest/gtest.h>

#include "gesim/core/error.h"
#include "gesim/output/png_testing.h"

namespace gesim::output {
namespace {

TEST(PngWriterTest, RoundTripsThePixels) {
  std::vector<std::uint8_t> rgb;
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      rgb.push_back(static_cast<std::uint8_t>(x * 30));
      rgb.push_back(static_cast<std::uint8_t>(y * 50));
      rgb.push_back(static_cast<std::uint8_t>((x + y) % 2 == 0 ? 255 : 0));
    }
  }
  const std::string png = EncodePng(7, 5, rgb);
  const auto decoded = testing::DecodePng(png);
  ASSERT_EQ(decoded.error, "");
  EXPECT_EQ(decoded.width, 7);
  EXPECT_EQ(decoded.height, 5);
  EXPECT_EQ(decoded.rgb, rgb);
  EXPECT_EQ(decoded.chunks, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
}

TEST(PngWriterTest, KnownCrcOfTheEndChunk) {
  // Every PNG ends with the same 12 bytes: IEND has no data and CRC 0xae426082.
  const std::string png = EncodePng(1, 1, std::vector<std::uint8_t>{1, 2, 3});
  EXPECT_EQ(png.substr(png.size() - 12), std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12));
  EXPECT_EQ(testing::BitwiseCrc32("IEND"), 0xae426082u);
}

TEST(PngWriterTest, WrongSizeIsAnError) {
  EXPECT_THROW(EncodePng(2, 2, std::vector<std::uint8_t>(11)), Error);
  EXPECT_THROW(EncodePng(0, 2, std::vector<std::uint8_t>{}), Error);
}

}  // namespace
}  // namespace gesim::output
