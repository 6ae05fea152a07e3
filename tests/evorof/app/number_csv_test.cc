// ParseNumberCsv: the input CSV of `evorof replay` (evorof/app/commands.h).

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evorof/app/commands.h"
#include "evorof/common/error.h"

namespace evorof {
namespace {

std::string ErrorOf(const std::string& text, int columns) {
  try {
    ParseNumberCsv(text, "in.csv", columns);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(NumberCsv, HeaderBlankLinesAndCarriageReturns) {
  const auto rows = ParseNumberCsv("x0,x1\r\n0, 1\n\n  \n1.5,-2\r\n", "in.csv", 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(rows[1], (std::vector<double>{1.5, -2.0}));
  EXPECT_TRUE(ParseNumberCsv("", "in.csv", 3).empty());
}

TEST(NumberCsv, BadRowsNameTheLine) {
  EXPECT_NE(ErrorOf("0,1\n1,0,1\n", 2).find("in.csv:2"), std::string::npos);
  EXPECT_NE(ErrorOf("0,1\n1,0,1\n", 2).find("expected 2 values, got 3"), std::string::npos);
  EXPECT_NE(ErrorOf("0,nan\n", 2).find("finite numbers"), std::string::npos);
  EXPECT_NE(ErrorOf("nan,inf\n", 2).find("in.csv:1"), std::string::npos);  // not a header
  EXPECT_NE(ErrorOf("0,1,\n", 2).find("in.csv:1"), std::string::npos);     // an empty cell
  EXPECT_NE(ErrorOf("x0,x1\ny0,y1\n", 2).find("in.csv:2"), std::string::npos);
}

}  // namespace
}  // namespace evorof
