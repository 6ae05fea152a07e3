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

}  // namespace
}  // namespace evorof
