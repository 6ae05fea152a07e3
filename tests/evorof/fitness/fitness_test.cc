#include "evorof/fitness/fitness.h"

#include <limits>

#include <gtest/gtest.h>

#include "evorof/common/error.h"

namespace evorof {
namespace {

TEST(FitnessTest, NamesAndFormulas) {
  EpisodeRecord r;
  r.errors = {0.1, 0.2, 0.3, 0.4};
  EXPECT_NEAR(FitnessByName("xor_neat")(r), 9.0, 1e-12);
  EXPECT_NEAR(FitnessByName("sum_squared_error")(r), 4 - 0.3, 1e-12);
  r.steps = 50;
  r.max_steps = 1000;
  r.damping_sum = 2.0;
  EXPECT_DOUBLE_EQ(FitnessByName("gruau_damping")(r), 0.005);  // t <= 100: no damping term
  r.steps = 1000;
  EXPECT_DOUBLE_EQ(FitnessByName("gruau_damping")(r), 0.1 + 0.9 * 0.75 / 2.0);
  EXPECT_DOUBLE_EQ(FitnessByName("balance_fraction")(r), 1.0);
  r.reported = -3.5;
  EXPECT_DOUBLE_EQ(FitnessByName("reported")(r), -3.5);
  EXPECT_THROW(FitnessByName("fastest"), Error);
  EXPECT_GE(FitnessRegistry::Instance().Names().size(), 6u);
}

TEST(FitnessTest, UnknownNameListsTheKnownOnes) {
  try {
    FitnessByName("fastest");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gruau_damping"), std::string::npos) << e.what();
  }
}

TEST(FitnessTest, FunctionsAreRegisteredByNameAndMetricsAreFitnesses) {
  FitnessRegistry::Instance().Register("twice_reported",
                                       [](const EpisodeRecord& r) { return 2 * r.reported; });
  EpisodeRecord r;
  r.reported = 1.25;
  r.metrics = {{"speed_m_per_s", 0.5}, {"collisions", 3}};
  EXPECT_DOUBLE_EQ(FitnessByName("twice_reported")(r), 2.5);
  EXPECT_TRUE(FitnessRegistry::Instance().Has("twice_reported"));
  EXPECT_DOUBLE_EQ(FitnessByName("metric:speed_m_per_s")(r), 0.5);
  EXPECT_DOUBLE_EQ(FitnessByName("metric:collisions")(r), 3.0);
  // a record without the metric is worth nothing
  EXPECT_EQ(FitnessByName("metric:absent")(r), -std::numeric_limits<double>::infinity());
  EXPECT_THROW(FitnessByName("metric:"), Error);
}

}  // namespace
}  // namespace evorof
