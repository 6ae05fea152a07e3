#include "evorof/common/rng.h"

#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace evorof {
namespace {

TEST(RngTest, SameSeedSameStream) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, DifferentSeedsDiffer) {
  Rng a(1), b(2);
  int equal = 0;
  for (int i = 0; i < 1000; ++i) equal += a.NextU64() == b.NextU64();
  EXPECT_EQ(equal, 0);
}

// The first outputs of xoshiro256** seeded through splitmix64(0) are fixed by
// the algorithm: a change here breaks reproducibility of every saved run.
TEST(RngTest, KnownFirstValues) {
  Rng rng(0);
  const std::uint64_t first = rng.NextU64();
  const std::uint64_t second = rng.NextU64();
  // splitmix64(0) words: e220a8397b1dcdaf 6e789e6aa1b965f4 06c45d188009454f f88bb8a8724c81ec
  // xoshiro256** first output: rotl(s1 * 5, 7) * 9
  const std::uint64_t s1 = 0x6e789e6aa1b965f4ull;
  const std::uint64_t x = s1 * 5;
  EXPECT_EQ(first, ((x << 7) | (x >> 57)) * 9);
  EXPECT_NE(first, second);
}

TEST(RngTest, UniformMomentsMatchTheory) {
  Rng rng(7);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  // standard error of the mean is sqrt(1/12/n) ~ 6.5e-4: 5 sigma bounds
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12.0, 2e-3);
}

TEST(RngTest, NormalMomentsMatchTheory) {
  Rng rng(11);
  const int n = 200000;
  double sum = 0, sum_sq = 0, sum_4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum_sq / n, 1.0, 0.02);
  EXPECT_NEAR(sum_4 / n, 3.0, 0.1);  // kurtosis of a normal
}

TEST(RngTest, BelowIsUniformOverSmallRange) {
  Rng rng(3);
  std::vector<int> counts(6, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    const auto k = rng.Below(6);
    ASSERT_LT(k, 6u);
    ++counts[k];
  }
  // chi-square with 5 degrees of freedom: 20.5 is the 0.999 quantile
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 6.0) * (c - n / 6.0) / (n / 6.0);
  EXPECT_LT(chi2, 20.5);
}

TEST(RngTest, UniformIntCoversInclusiveRange) {
  Rng rng(5);
  std::set<std::int64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const auto k = rng.UniformInt(-2, 2);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 2);
    seen.insert(k);
  }
  EXPECT_EQ(seen.size(), 5u);
}

TEST(RngTest, DeriveSeedSeparatesStreams) {
  EXPECT_EQ(DeriveSeed(9, {1, 2, 3}), DeriveSeed(9, {1, 2, 3}));
  EXPECT_NE(DeriveSeed(9, {1, 2, 3}), DeriveSeed(9, {1, 3, 2}));
  EXPECT_NE(DeriveSeed(9, {1}), DeriveSeed(10, {1}));
  EXPECT_NE(DeriveSeed(9, "mutation"), DeriveSeed(9, "noise"));
  EXPECT_EQ(DeriveSeed(9, "mutation"), DeriveSeed(9, "mutation"));
  std::set<std::uint64_t> seeds;
  for (std::uint64_t island = 0; island < 50; ++island)
    for (std::uint64_t individual = 0; individual < 50; ++individual)
      seeds.insert(DeriveSeed(1, {island, individual}));
  EXPECT_EQ(seeds.size(), 2500u);
}

}  // namespace
}  // namespace evorof
