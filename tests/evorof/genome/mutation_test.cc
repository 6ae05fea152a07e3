#include "evorof/genome/mutation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "evorof/genome/initialization.h"

namespace evorof {
namespace {

TEST(InitializationTest, MinimalLinksEveryInputAndTheBiasToEveryOutput) {
  Rng rng(1);
  const Genome g = MinimalGenome(3, 2, rng, 0.5);
  EXPECT_FALSE(FindProblem(g));
  ASSERT_EQ(g.genes.size(), 10u);
  EXPECT_EQ(g.next_id, 2);
  for (int o = 0; o < 2; ++o) {
    const Gene& neuron = g.genes[static_cast<std::size_t>(5 * o)];
    EXPECT_EQ(neuron.kind, GeneKind::kNeuron);
    EXPECT_EQ(neuron.ref, o);
    EXPECT_EQ(neuron.arity, 4);
    for (int i = 0; i < 3; ++i) {
      const Gene& in = g.genes[static_cast<std::size_t>(5 * o + 1 + i)];
      EXPECT_EQ(in.kind, GeneKind::kInput);
      EXPECT_EQ(in.ref, i);
      EXPECT_LE(std::abs(in.weight), 0.5);
    }
    EXPECT_EQ(g.genes[static_cast<std::size_t>(5 * o + 4)].kind, GeneKind::kBias);
  }
}

TEST(WeightMutationTest, PerturbsOnlyLinkWeightsDeterministically) {
  Rng init(3);
  const Genome original = MinimalGenome(4, 2, init, 1.0);
  WeightMutationOptions options;
  options.probability = 1.0;
  options.replace_probability = 0.0;
  options.sigma = 0.1;
  Genome a = original, b = original;
  Rng ra(11), rb(11);
  MutateWeights(a, ra, options);
  MutateWeights(b, rb, options);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(FindProblem(a));
  for (std::size_t i = 0; i < a.genes.size(); ++i) {
    const bool output_neuron = a.genes[i].kind == GeneKind::kNeuron;
    if (output_neuron) {
      EXPECT_EQ(a.genes[i].weight, original.genes[i].weight);
    } else {
      EXPECT_NE(a.genes[i].weight, original.genes[i].weight);
      EXPECT_LT(std::abs(a.genes[i].weight - original.genes[i].weight), 0.6);  // 6 sigma
    }
  }
}

TEST(WeightMutationTest, ProbabilityZeroChangesNothingAndLimitClamps) {
  Rng init(3);
  const Genome original = MinimalGenome(4, 1, init, 1.0);
  WeightMutationOptions options;
  options.probability = 0.0;
  Genome a = original;
  Rng rng(5);
  MutateWeights(a, rng, options);
  EXPECT_EQ(a, original);
  options.probability = 1.0;
  options.replace_probability = 0.0;
  options.sigma = 100.0;
  options.limit = 2.0;
  MutateWeights(a, rng, options);
  for (const Gene& g : a.genes) EXPECT_LE(std::abs(g.weight), 2.0);
}

TEST(WeightMutationTest, GaussianPerturbationHasTheConfiguredSigma) {
  Rng init(3);
  Genome g = MinimalGenome(99, 1, init, 0.0);
  WeightMutationOptions options;
  options.probability = 1.0;
  options.replace_probability = 0.0;
  options.sigma = 0.5;
  options.limit = 1e9;
  Rng rng(8);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int round = 0; round < 100; ++round) {
    Genome m = g;
    MutateWeights(m, rng, options);
    for (std::size_t i = 1; i < m.genes.size(); ++i, ++n) {
      sum += m.genes[i].weight;
      sum2 += m.genes[i].weight * m.genes[i].weight;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.02);  // 10,000 samples: standard error 0.005
  EXPECT_NEAR(sd, 0.5, 0.02);
}

}  // namespace
}  // namespace evorof
