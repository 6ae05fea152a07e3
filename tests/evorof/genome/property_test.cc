// Property tests: thousands of seeded random operator sequences keep every
// genome valid, forward links acyclic, and the stack machine equal to a
// naive recursive evaluator.

#include <gtest/gtest.h>

#include <cmath>

#include "evorof/genome/crossover.h"
#include "evorof/genome/initialization.h"
#include "evorof/genome/mutation.h"
#include "evorof/genome/text_format.h"
#include "evorof/network/rate_network.h"
#include "evorof/network/spiking_network.h"
#include "tests/evorof/genome/reference_network.h"

namespace evorof {
namespace {

Genome RandomInitial(Rng& rng, int inputs, int outputs) {
  StructuralMutationOptions s;
  s.add_recurrent_probability = 0.2;
  switch (rng.Below(3)) {
    case 0:
      return MinimalGenome(inputs, outputs, rng, 2.0);
    case 1:
      return HiddenLayerGenome(inputs, outputs, 1 + static_cast<int>(rng.Below(4)),
                               rng.Bernoulli(0.5), rng, 2.0);
    default:
      return EantGenome(inputs, outputs, static_cast<int>(rng.Below(6)), rng, 2.0, s);
  }
}

// one random operator; returns its name
const char* RandomOperator(Genome& g, const Genome& mate, Rng& rng) {
  WeightMutationOptions w;
  w.probability = 0.5;
  switch (rng.Below(7)) {
    case 0:
      MutateWeights(g, rng, w);
      return "weights";
    case 1:
      AddForwardJumper(g, rng);
      return "forward";
    case 2:
      AddRecurrentJumper(g, rng, rng.Bernoulli(0.5));
      return "recurrent";
    case 3:
      AddSubgenome(g, rng, 0.5, 1.0);
      return "subgenome";
    case 4:
      RemoveGene(g, rng);
      return "remove";
    case 5:
      g = CrossoverGenomes(g, mate, rng, rng.Uniform());
      return "crossover";
    default:
      g = CrossoverGenomes(mate, g, rng, rng.Uniform());
      return "crossover-reversed";
  }
}

std::vector<double> RandomInputs(Rng& rng, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = rng.Uniform(-1.0, 1.0);
  return x;
}

void ExpectSameAsReference(const Genome& g, Rng& rng) {
  const Activation act{ActivationKind::kTanh, 1.0};
  const Activation out{ActivationKind::kSigmoid, 4.924273};
  RateNetwork net;
  net.Build(g, act, out);
  testing::ReferenceNetwork ref(g, act, out);
  std::vector<double> y(static_cast<std::size_t>(g.outputs));
  for (int t = 0; t < 3; ++t) {
    const std::vector<double> x = RandomInputs(rng, g.inputs);
    net.Step(x, y);
    const std::vector<double> expected = ref.Step(x);
    ASSERT_EQ(y, expected) << WriteGenomeText("ann", {}, g);
  }
}

// the same genome as a spiking network: finite, non-negative rates, deterministic
void ExpectSpikingRuns(Genome g, Rng& rng) {
  for (Gene& gene : g.genes)
    if (gene.kind == GeneKind::kNeuron) IzhikevichPreset("FS", gene.params);
  SpikingOptions o;
  o.input_encoding = rng.Bernoulli(0.5) ? InputEncoding::kRate : InputEncoding::kCurrent;
  SpikingNetwork a, b;
  a.Build(g, o);
  b.Build(g, o);
  std::vector<double> ya(static_cast<std::size_t>(g.outputs)), yb(ya.size());
  for (int t = 0; t < 3; ++t) {
    const std::vector<double> x = RandomInputs(rng, g.inputs);
    a.Step(x, ya);
    b.Step(x, yb);
    ASSERT_EQ(ya, yb);
    for (double y : ya) ASSERT_TRUE(std::isfinite(y) && y >= 0.0);
  }
}

TEST(GenomePropertyTest, RandomOperatorSequencesKeepGenomesValid) {
  constexpr int kSequences = 1500;
  constexpr int kSteps = 40;
  std::size_t max_size = 0;
  int structural_changes = 0;
  for (int s = 0; s < kSequences; ++s) {
    Rng rng(DeriveSeed(2024, {static_cast<std::uint64_t>(s)}));
    const int inputs = static_cast<int>(rng.Below(5));
    const int outputs = 1 + static_cast<int>(rng.Below(3));
    Genome g = RandomInitial(rng, inputs, outputs);
    Genome mate = RandomInitial(rng, inputs, outputs);
    ASSERT_FALSE(FindProblem(g));
    for (int step = 0; step < kSteps; ++step) {
      const std::size_t before = g.genes.size();
      const char* op = RandomOperator(g, mate, rng);
      if (g.genes.size() != before) ++structural_changes;
      auto problem = FindProblem(g);
      ASSERT_FALSE(problem) << "sequence " << s << " step " << step << " " << op << ": gene "
                            << problem->gene << ": " << problem->message;
      ASSERT_TRUE(testing::ForwardLinksAcyclic(g)) << "sequence " << s << " step " << step;
      // the mate evolves too, so crossover meets diverged structures
      RandomOperator(mate, g, rng);
      ASSERT_FALSE(FindProblem(mate));
    }
    max_size = std::max(max_size, g.genes.size());
    if (s % 10 == 0) ExpectSameAsReference(g, rng);
    if (s % 10 == 5) ExpectSpikingRuns(g, rng);
    // what is written reads back as the same genome
    if (s % 50 == 0) {
      ASSERT_EQ(ParseGenomeText(WriteGenomeText("ann", {}, g), "p").genome, g);
    }
  }
  // the sequences did exercise structure
  EXPECT_GT(max_size, 30u);
  EXPECT_GT(structural_changes, kSequences * kSteps / 3);
}

TEST(GenomePropertyTest, StructuralAdditionsDoNotChangeBehaviour) {
  int checked = 0;
  for (int s = 0; s < 500; ++s) {
    Rng rng(DeriveSeed(77, {static_cast<std::uint64_t>(s)}));
    const int inputs = 1 + static_cast<int>(rng.Below(4));
    Genome g = RandomInitial(rng, inputs, 1 + static_cast<int>(rng.Below(2)));
    for (int k = 0; k < 5; ++k) AddRecurrentJumper(g, rng, true);
    Genome h = g;
    bool changed = false;
    switch (rng.Below(3)) {
      case 0:
        changed = AddSubgenome(h, rng, 0.5, 1.0);
        break;
      case 1:
        changed = AddForwardJumper(h, rng);
        break;
      default:
        changed = AddRecurrentJumper(h, rng, true);
        break;
    }
    if (!changed) continue;
    ++checked;
    const Activation act{ActivationKind::kSigmoid, 4.924273};
    RateNetwork a, b;
    a.Build(g, act, act);
    b.Build(h, act, act);
    std::vector<double> ya(static_cast<std::size_t>(g.outputs)), yb(ya.size());
    for (int t = 0; t < 5; ++t) {
      const std::vector<double> x = RandomInputs(rng, inputs);
      a.Step(x, ya);
      b.Step(x, yb);
      ASSERT_EQ(ya, yb) << "seed " << s;
    }
  }
  EXPECT_GT(checked, 250);
}

}  // namespace
}  // namespace evorof
