#include "gesim/model/utf8.h"

#include <gtest/gtest.h>

#include <string>

namespace gesim::model {
namespace {

TEST(Utf8Test, WellFormedTextIsValid) {
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_TRUE(IsValidUtf8("four-bar"));
  EXPECT_TRUE(IsValidUtf8("Gelenkviereck \xC3\xBC"));  // ü
  EXPECT_TRUE(IsValidUtf8("\xE2\x82\xAC"));            // €
  EXPECT_TRUE(IsValidUtf8("\xF0\x9F\x98\x80"));        // U+1F600
  EXPECT_TRUE(IsValidUtf8("\xF4\x8F\xBF\xBF"));        // U+10FFFF, the last
  EXPECT_TRUE(IsValidUtf8("\xEF\xBB\xBFgesim: 1"));    // a byte-order mark
  EXPECT_TRUE(IsValidUtf8(std::string("a\0b", 3)));    // NUL is a character
}

TEST(Utf8Test, TheFirstBadByteIsFound) {
  EXPECT_EQ(FirstInvalidUtf8("ab\xFF"
                             "cd"),
            2u);
  EXPECT_EQ(FirstInvalidUtf8("\x80"), 0u);              // a lone continuation byte
  EXPECT_EQ(FirstInvalidUtf8("ok \xC3"), 3u);           // cut short at the end
  EXPECT_EQ(FirstInvalidUtf8("\xC3(x"), 0u);            // a continuation byte missing
  EXPECT_EQ(FirstInvalidUtf8("\xC0\xAF"), 0u);          // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8("\xE0\x80\xAF"), 0u);      // overlong, three bytes
  EXPECT_EQ(FirstInvalidUtf8("\xF0\x80\x80\xAF"), 0u);  // overlong, four bytes
  EXPECT_EQ(FirstInvalidUtf8("x\xED\xA0\x80"), 1u);     // a UTF-16 surrogate
  EXPECT_EQ(FirstInvalidUtf8("\xF4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8("\xF5\x80\x80\x80"), 0u);
  EXPECT_EQ(FirstInvalidUtf8("\xE2\x82"), 0u);      // € cut short
  EXPECT_EQ(FirstInvalidUtf8("\xC3\xBC\xFE"), 2u);  // after a good character
  EXPECT_EQ(FirstInvalidUtf8("\xFF\xFEg\0"), 0u);   // a UTF-16 byte-order mark
}

}  // namespace
}  // namespace gesim::model
