#include "evorof/common/error.h"

#include <gtest/gtest.h>

namespace evorof {
namespace {

TEST(ErrorTest, FormatsFileLineAndElement) {
  Error e(SourceLocation{"xor.toml", 12, "stop.max_evaluations"}, "must be positive");
  EXPECT_STREQ(e.what(), "xor.toml:12: stop.max_evaluations: must be positive");
  EXPECT_EQ(e.where().line, 12);
}

TEST(ErrorTest, LeavesOutUnknownParts) {
  EXPECT_EQ(FormatError({"a.txt", 0, ""}, "missing"), "a.txt: missing");
  EXPECT_EQ(FormatError({"", 3, ""}, "bad"), "line 3: bad");
  EXPECT_EQ(FormatError({"", 0, "gene"}, "bad"), "gene: bad");
  EXPECT_EQ(FormatError({}, "plain"), "plain");
}

TEST(ErrorTest, ControlCharactersOfAUsersTextAreShownNotPrinted) {
  EXPECT_EQ(FormatError({"a.toml", 4, std::string("stop.weird\0key", 14)}, "unknown key"),
            "a.toml:4: stop.weird\\x00key: unknown key");
  EXPECT_EQ(FormatError({"", 0, ""}, "line 'a\tb\x1B[31m'"), "line 'a\\x09b\\x1B[31m'");
  EXPECT_EQ(FormatError({"", 0, ""}, "10\u2078 \u00b1 1"), "10\u2078 \u00b1 1");  // UTF-8 stays
}

// a file name with a newline or an escape sequence stays one line, however the message is made
TEST(ErrorTest, FileNamesAreShownNotPrinted) {
  EXPECT_EQ(FormatError({"a\nb\x1B[2J.toml", 2, ""}, "bad"), "a\\x0Ab\\x1B[2J.toml:2: bad");
  EXPECT_STREQ(Error("cannot write out\n.csv: No space left on device").what(),
               "cannot write out\\x0A.csv: No space left on device");
  // shown once: a message made of another's is not escaped again
  EXPECT_STREQ(Error(Error(SourceLocation{"a\tb", 0, ""}, "bad").what()).what(), "a\\x09b: bad");
}

}  // namespace
}  // namespace evorof
