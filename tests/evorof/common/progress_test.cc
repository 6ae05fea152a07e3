#include "evorof/common/progress.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace evorof {
namespace {

TEST(ProgressTest, DurationsAreWholeSecondsMinutesOrHours) {
  EXPECT_EQ(FormatDuration(0.4), "0s");
  EXPECT_EQ(FormatDuration(-3.0), "0s");
  EXPECT_EQ(FormatDuration(59.4), "59s");
  EXPECT_EQ(FormatDuration(65.0), "1m05s");
  EXPECT_EQ(FormatDuration(3600.0 * 2 + 7 * 60 + 30), "2h07m");
}

TEST(ProgressTest, TheEtaIsTheTimeLeftAtThePaceSoFar) {
  // 3 of 10 done in 30 s: 7 left take 70 s
  EXPECT_EQ(Eta(30.0, 3.0, 7.0), "ETA 1m10s");
  // a share of the work: 25 % in 10 s leaves 30 s
  EXPECT_EQ(Eta(10.0, 0.25, 0.75), "ETA 30s");
  // nothing done yet, nothing left, or no time measured: no ETA
  EXPECT_EQ(Eta(30.0, 0.0, 7.0), "");
  EXPECT_EQ(Eta(30.0, 3.0, 0.0), "");
  EXPECT_EQ(Eta(std::numeric_limits<double>::quiet_NaN(), 3.0, 7.0), "");
}

}  // namespace
}  // namespace evorof
