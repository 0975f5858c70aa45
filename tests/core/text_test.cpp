#include "fala/core/text.h"

#include <gtest/gtest.h>

namespace fala::text {
namespace {

TEST(Utf8, RoundTripsMultibyte) {
  const std::string s = "pʃaʎɐ̃ X";
  auto cps = decodeUtf8(s);
  ASSERT_TRUE(cps.has_value());
  EXPECT_EQ(cps->size(), 8u);  // p ʃ a ʎ ɐ ◌̃ space X
  EXPECT_EQ(encodeUtf8(*cps), s);
}

TEST(Utf8, RejectsInvalidBytesWithOffset) {
  size_t at = 99;
  EXPECT_FALSE(decodeUtf8(std::string("ab\xC3", 3), &at).has_value());  // truncated sequence
  EXPECT_EQ(at, 2u);
  EXPECT_FALSE(decodeUtf8("\xC0\xAF").has_value());      // overlong '/'
  EXPECT_FALSE(decodeUtf8("\xED\xA0\x80").has_value());  // UTF-16 surrogate
}

TEST(EditDistance, CountsCodePointsNotBytes) {
  EXPECT_EQ(editDistance("ʃa", "sa"), 1u);  // ʃ is 2 bytes but one edit
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(editDistance("", "abc"), 3u);
}

TEST(CloseMatches, BestFirstWithinDistance) {
  const std::vector<std::string> c = {"ʃ", "s", "ʎ", "tʃ", "x"};
  const auto m = closeMatches("sh", c, 3, 1);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.front(), "s");
}

TEST(Split, Whitespace) {
  const auto parts = splitWhitespace("  a\tbc \r\n d ");
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[1], "bc");
  EXPECT_EQ(trim("\t x y \r\n"), "x y");
}

TEST(Split, LinesKeepNumberingAndCarriageReturns) {
  EXPECT_EQ(splitLines("a\nb"), (std::vector<std::string_view>{"a", "b"}));
  EXPECT_EQ(splitLines("a\nb\n"), (std::vector<std::string_view>{"a", "b", ""}));
  EXPECT_EQ(splitLines("a\r\n\nc"), (std::vector<std::string_view>{"a\r", "", "c"}));  // line 3 is "c"
  EXPECT_EQ(splitLines(""), (std::vector<std::string_view>{""}));
}

}  // namespace
}  // namespace fala::text
