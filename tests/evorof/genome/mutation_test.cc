#include "evorof/genome/mutation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "evorof/genome/initialization.h"
#include "evorof/genome/text_format.h"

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

namespace evorof {
namespace {

TEST(StructuralMutationTest, AddSubgenomeInsertsAZeroWeightNeuron) {
  Rng rng(4);
  Genome g = MinimalGenome(3, 1, rng, 1.0);
  ASSERT_TRUE(AddSubgenome(g, rng, 1.0, 0.5, {1, 2, 3, 4}));
  EXPECT_FALSE(FindProblem(g));
  EXPECT_EQ(g.next_id, 2);
  EXPECT_EQ(g.genes[0].arity, 5);
  const Gene& n = g.genes[1];
  EXPECT_EQ(n.kind, GeneKind::kNeuron);
  EXPECT_EQ(n.ref, 1);
  EXPECT_EQ(n.weight, 0.0);
  EXPECT_EQ(n.arity, 4);  // all three inputs (fraction 1) and the bias
  EXPECT_EQ(n.params, (std::array<double, 4>{1, 2, 3, 4}));
  EXPECT_EQ(g.genes[5].kind, GeneKind::kBias);
  // fraction 0: still one input, and the bias
  ASSERT_TRUE(AddSubgenome(g, rng, 0.0, 0.5));
  EXPECT_EQ(g.genes[1].ref, 2);
  EXPECT_EQ(g.genes[1].arity, 2);
}

TEST(StructuralMutationTest, JumpersNeedACandidate) {
  Rng rng(4);
  Genome g = MinimalGenome(2, 1, rng, 1.0);
  EXPECT_FALSE(AddForwardJumper(g, rng));  // one neuron: nothing to its right
  EXPECT_FALSE(AddRecurrentJumper(g, rng, false));
  ASSERT_TRUE(AddRecurrentJumper(g, rng, true));  // the self-loop
  EXPECT_EQ(g.genes[1].kind, GeneKind::kRecurrent);
  EXPECT_EQ(g.genes[1].ref, 0);
  EXPECT_EQ(g.genes[1].weight, 0.0);
  EXPECT_FALSE(AddRecurrentJumper(g, rng, true));  // already there
  // two outputs: output 0 may read output 1 forward, not the other way round
  Genome two = MinimalGenome(1, 2, rng, 1.0);
  ASSERT_TRUE(AddForwardJumper(two, rng));
  EXPECT_EQ(two.genes[1].kind, GeneKind::kForward);
  EXPECT_EQ(two.genes[1].ref, 1);
  EXPECT_FALSE(AddForwardJumper(two, rng));
  EXPECT_FALSE(FindProblem(two));
}

TEST(StructuralMutationTest, RemoveGeneKeepsAnInputAndRemovesDanglingJumpers) {
  Rng rng(4);
  Genome g = MinimalGenome(0, 1, rng, 1.0);
  EXPECT_FALSE(RemoveGene(g, rng));  // the bias is the only input
  // a hidden neuron read by a jumper: removing the neuron removes the jumper
  Genome h = ParseGenomeText(
                 "evorof-genome 1 ann\ninputs 1\noutputs 2\nneuron 0 0 1\n forward 2 1\n"
                 "neuron 1 0 2\n neuron 2 1 1\n  input 0 1\n recurrent 2 1\n",
                 "t")
                 .genome;
  bool removed_neuron = false;
  for (std::uint64_t seed = 0; seed < 20 && !removed_neuron; ++seed) {
    Genome k = h;
    Rng r(seed);
    ASSERT_TRUE(RemoveGene(k, r));
    EXPECT_FALSE(FindProblem(k));
    if (NeuronCount(k) == 2) {
      removed_neuron = true;
      // output 0 lost its only input: it got a zero bias; output 1 lost the jumper
      EXPECT_EQ(k.genes.size(), 4u);
      EXPECT_EQ(k.genes[1].kind, GeneKind::kBias);
      EXPECT_EQ(k.genes[1].weight, 0.0);
      EXPECT_EQ(k.genes[2].arity, 1);
    }
  }
  EXPECT_TRUE(removed_neuron);
}

TEST(InitializationTest, HiddenLayerAndEant) {
  Rng rng(9);
  const Genome h = HiddenLayerGenome(2, 3, 4, false, rng, 1.0);
  EXPECT_FALSE(FindProblem(h));
  EXPECT_EQ(NeuronCount(h), 7u);
  EXPECT_EQ(h.next_id, 7);
  // outputs 0 and 1 read the 4 hidden neurons by forward jumpers
  int forward = 0;
  for (const Gene& g : h.genes) forward += g.kind == GeneKind::kForward;
  EXPECT_EQ(forward, 8);
  const Genome d = HiddenLayerGenome(2, 1, 2, true, rng, 1.0);
  EXPECT_EQ(d.genes[0].arity, 2 + 2 + 1);

  StructuralMutationOptions s;
  s.add_recurrent_probability = 0.5;
  std::set<std::size_t> sizes;
  for (int k = 0; k < 20; ++k) {
    const Genome e = EantGenome(3, 2, 4, rng, 1.0, s);
    EXPECT_FALSE(FindProblem(e));
    EXPECT_GT(e.genes.size(), 10u);
    sizes.insert(e.genes.size());
    for (std::size_t i = 0; i < e.genes.size(); i = SubtreeEnd(e, i)) {
      for (std::size_t j = i + 1; j < SubtreeEnd(e, i); ++j) EXPECT_NE(e.genes[j].weight, 0.0);
    }
  }
  EXPECT_GT(sizes.size(), 3u);  // diverse
}

}  // namespace
}  // namespace evorof
