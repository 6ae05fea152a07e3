#include "evorof/genome/crossover.h"

#include <gtest/gtest.h>

#include <set>

#include "evorof/genome/initialization.h"
#include "evorof/genome/mutation.h"
#include "evorof/genome/text_format.h"

namespace evorof {
namespace {

Genome Parse(const std::string& body) {
  return ParseGenomeText("evorof-genome 1 ann\n" + body, "t").genome;
}

// the structure: kinds, refs and arities without weights
std::vector<std::tuple<GeneKind, int, int>> Structure(const Genome& g) {
  std::vector<std::tuple<GeneKind, int, int>> s;
  for (const Gene& gene : g.genes) s.emplace_back(gene.kind, gene.ref, gene.arity);
  return s;
}

TEST(CrossoverTest, MatchingGenesTakeEitherParentsWeight) {
  const Genome a = Parse("inputs 2\noutputs 1\nneuron 0 0 3\n input 0 1\n input 1 2\n bias 3\n");
  const Genome b = Parse("inputs 2\noutputs 1\nneuron 0 0 3\n bias -3\n input 1 -2\n input 0 -1\n");
  int from_a = 0, from_b = 0;
  for (int s = 0; s < 200; ++s) {
    Rng rng(static_cast<std::uint64_t>(s));
    const Genome child = CrossoverGenomes(a, b, rng, 1.0);
    ASSERT_EQ(Structure(child), Structure(a));  // aligned by identifier, not by position
    for (std::size_t i = 1; i < child.genes.size(); ++i) {
      const double w = child.genes[i].weight;
      ASSERT_TRUE(w == a.genes[i].weight || w == -a.genes[i].weight);
      (w > 0 ? from_a : from_b)++;
    }
  }
  // about half each (600 draws: 3 sigma = 37)
  EXPECT_NEAR(from_a, 300, 45);
  EXPECT_NEAR(from_b, 300, 45);
}

TEST(CrossoverTest, KeepsTheFitterStructureAndOptionallyTheOthersParts) {
  // a has hidden neuron 1, b has hidden neuron 2 and a forward jumper to it
  const Genome a = Parse(
      "inputs 2\noutputs 1\nnext_id 2\nneuron 0 0 3\n neuron 1 1 2\n  input 0 1\n  bias 1\n"
      " input 0 1\n bias 1\n");
  const Genome b = Parse(
      "inputs 2\noutputs 1\nnext_id 3\nneuron 0 0 4\n forward 2 1\n input 0 1\n bias 1\n"
      " neuron 2 1 1\n  input 1 1\n");
  Rng rng(5);
  const Genome only_fitter = CrossoverGenomes(a, b, rng, 0.0);
  EXPECT_EQ(Structure(only_fitter), Structure(a));
  EXPECT_EQ(only_fitter.next_id, 3);
  const Genome both = CrossoverGenomes(a, b, rng, 1.0);
  EXPECT_FALSE(FindProblem(both));
  // the child has both hidden neurons; the jumper from b (placed after a's
  // inputs, with neuron 2 to its right) survives
  EXPECT_EQ(NeuronCount(both), 3u);
  EXPECT_EQ(WriteGenomeText("ann", {}, both),
            "evorof-genome 1 ann\ninputs 2\noutputs 1\nnext_id 3\n"
            "neuron 0 0 5\n  neuron 1 1 2\n    input 0 1\n    bias 1\n  input 0 1\n  bias 1\n"
            "  forward 2 1\n  neuron 2 1 1\n    input 1 1\n");
}

TEST(CrossoverTest, DanglingJumpersAreDropped) {
  // b's jumper names b's neuron 1, which collides with a's neuron 1 elsewhere:
  // b's neuron 1 is left out, the jumper into output 1 now points left and goes
  const Genome a = Parse(
      "inputs 1\noutputs 2\nneuron 0 0 2\n neuron 1 1 1\n  input 0 1\n bias 1\n"
      "neuron 5 0 1\n input 0 1\n");
  const Genome b = Parse(
      "inputs 1\noutputs 2\nneuron 0 0 1\n bias 1\nneuron 5 0 2\n forward 1 1\n"
      " neuron 1 1 1\n  input 0 2\n");
  Rng rng(1);
  const Genome child = CrossoverGenomes(a, b, rng, 1.0);
  EXPECT_FALSE(FindProblem(child)) << WriteGenomeText("ann", {}, child);
  EXPECT_EQ(NeuronCount(child), 3u);
  for (const Gene& g : child.genes) EXPECT_NE(g.kind, GeneKind::kForward);
}

TEST(CrossoverTest, IdenticalParentsGiveTheParent) {
  Rng rng(3);
  StructuralMutationOptions s;
  s.add_recurrent_probability = 0.3;
  Genome g = EantGenome(3, 2, 10, rng, 1.0, s);
  for (double p : {0.0, 1.0}) EXPECT_EQ(CrossoverGenomes(g, g, rng, p), g);
}

TEST(CrossoverTest, ShapesMustAgree) {
  Rng rng(3);
  const Genome a = MinimalGenome(2, 1, rng, 1.0);
  const Genome b = MinimalGenome(3, 1, rng, 1.0);
  EXPECT_THROW(CrossoverGenomes(a, b, rng, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace evorof
