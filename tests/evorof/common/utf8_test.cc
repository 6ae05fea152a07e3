#include "evorof/common/utf8.h"

#include <string>

#include <gtest/gtest.h>

namespace evorof {
namespace {

constexpr std::size_t kValid = std::string_view::npos;

TEST(Utf8Test, AcceptsAsciiAndEveryLengthOfSequence) {
  EXPECT_EQ(FirstInvalidUtf8(""), kValid);
  EXPECT_EQ(FirstInvalidUtf8("plain ascii\n"), kValid);
  EXPECT_EQ(FirstInvalidUtf8("\xC3\xA9"), kValid);          // U+00E9
  EXPECT_EQ(FirstInvalidUtf8("\xE2\x82\xAC"), kValid);      // U+20AC
  EXPECT_EQ(FirstInvalidUtf8("\xF0\x9F\x98\x80"), kValid);  // U+1F600
  EXPECT_EQ(FirstInvalidUtf8("\xF4\x8F\xBF\xBF"), kValid);  // U+10FFFF
}

TEST(Utf8Test, NamesTheFirstBadByte) {
  EXPECT_EQ(FirstInvalidUtf8("ab\xFF"), 2u);                // never in UTF-8
  EXPECT_EQ(FirstInvalidUtf8("a\x80"), 1u);                 // a lone continuation byte
  EXPECT_EQ(FirstInvalidUtf8("a\xC3"), 1u);                 // cut short
  EXPECT_EQ(FirstInvalidUtf8("\xC0\xAF"), 0u);              // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8("\xE0\x80\xAF"), 0u);          // overlong
  EXPECT_EQ(FirstInvalidUtf8("x\xED\xA0\x80"), 1u);         // a surrogate
  EXPECT_EQ(FirstInvalidUtf8("\xF4\x90\x80\x80"), 0u);      // above U+10FFFF
  EXPECT_EQ(FirstInvalidUtf8("ok \xC3\xA9 \xE2\x82"), 6u);  // valid, then cut short
}

}  // namespace
}  // namespace evorof
