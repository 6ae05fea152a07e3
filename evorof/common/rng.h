#pragma once
// The one random-number type of the project.
//
// Every random stream is an Rng seeded explicitly from the experiment seed
// through DeriveSeed; there is no global generator and no time-based seeding.
// All sampling is written here (not std::*_distribution, whose results differ
// between standard libraries) so that the same seed gives bit-identical
// results on every machine.

#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <vector>

namespace evorof {

/// Derives an independent child seed from `seed` and a sequence of tags
/// (e.g. island, generation, individual). Same inputs, same output.
std::uint64_t DeriveSeed(std::uint64_t seed, std::initializer_list<std::uint64_t> tags);

/// Derives a child seed from `seed` and a purpose name ("mutation", "ir-noise", ...).
std::uint64_t DeriveSeed(std::uint64_t seed, std::string_view purpose);

/// xoshiro256** generator, seeded through splitmix64.
class Rng {
 public:
  using result_type = std::uint64_t;

  explicit Rng(std::uint64_t seed);

  /// Next raw 64-bit value.
  std::uint64_t NextU64();
  std::uint64_t operator()() { return NextU64(); }
  static constexpr std::uint64_t min() { return 0; }
  static constexpr std::uint64_t max() { return ~std::uint64_t{0}; }

  /// Uniform double in [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform double in [lo, hi).
  double Uniform(double lo, double hi);
  /// Uniform integer in [0, n); n must be > 0. Unbiased.
  std::uint64_t Below(std::uint64_t n);
  /// Uniform integer in [lo, hi] (inclusive); requires lo <= hi.
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  /// Standard normal sample (Marsaglia polar method).
  double Normal();
  /// Normal sample with the given mean and standard deviation.
  double Normal(double mean, double stddev);
  /// True with probability p.
  bool Bernoulli(double p);

 private:
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace evorof
