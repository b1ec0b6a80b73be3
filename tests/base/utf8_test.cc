#include "base/utf8.h"

#include <gtest/gtest.h>

namespace uavrecon::base {
namespace {

TEST(TruncateUtf8Test, ShortTextIsKeptAndLongTextCutBetweenCharacters) {
  EXPECT_EQ(TruncateUtf8("abc", 5), "abc");
  EXPECT_EQ(TruncateUtf8("abcdef", 3), "abc");
  const std::string text = "a\xC3\xA9\xE2\x82\xAC";  // "a", e-acute (2 bytes), euro sign (3 bytes)
  EXPECT_EQ(TruncateUtf8(text, 2), "a");             // would split the e-acute
  EXPECT_EQ(TruncateUtf8(text, 3), "a\xC3\xA9");
  EXPECT_EQ(TruncateUtf8(text, 5), "a\xC3\xA9");  // would split the euro sign
  EXPECT_EQ(TruncateUtf8(text, 0), "");
}

}  // namespace
}  // namespace uavrecon::base
