#include "evorof/genome/genome.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace evorof {
namespace {

Gene N(int id, int arity, double w = 0.0) {
  Gene g;
  g.kind = GeneKind::kNeuron;
  g.ref = id;
  g.arity = arity;
  g.weight = w;
  return g;
}
Gene L(GeneKind kind, int ref, double w = 1.0) {
  Gene g;
  g.kind = kind;
  g.ref = ref;
  g.weight = w;
  return g;
}
Gene In(int i, double w = 1.0) { return L(GeneKind::kInput, i, w); }
Gene Bias(double w = 1.0) { return L(GeneKind::kBias, 0, w); }
Gene Fwd(int id, double w = 1.0) { return L(GeneKind::kForward, id, w); }
Gene Rec(int id, double w = 1.0) { return L(GeneKind::kRecurrent, id, w); }

// two outputs; output 0 reads hidden neuron 2 (inside output 1) by a forward jumper
Genome Example() {
  Genome g;
  g.inputs = 2;
  g.outputs = 2;
  g.next_id = 3;
  g.genes = {N(0, 2), Fwd(2), In(0), N(1, 3), N(2, 2, 0.5), In(0), In(1), Rec(0), Bias()};
  return g;
}

std::string Problem(const Genome& g) {
  auto p = FindProblem(g);
  return p ? std::to_string(p->gene) + ": " + p->message : "";
}

TEST(GenomeTest, ValidExampleAndStructureHelpers) {
  const Genome g = Example();
  EXPECT_EQ(Problem(g), "");
  EXPECT_EQ(SubtreeEnd(g, 0), 3u);
  EXPECT_EQ(SubtreeEnd(g, 3), 9u);
  EXPECT_EQ(SubtreeEnd(g, 4), 7u);
  EXPECT_EQ(SubtreeEnd(g, 7), 8u);
  const std::vector<int> parent = ParentIndices(g);
  EXPECT_EQ(parent, (std::vector<int>{-1, 0, 0, -1, 3, 4, 4, 3, 3}));
  EXPECT_EQ(NeuronCount(g), 3u);
  EXPECT_NO_THROW(RequireValid(g, "test"));
}

TEST(GenomeTest, IncompleteGenomesAreRejected) {
  Genome g = Example();
  g.genes.pop_back();
  EXPECT_EQ(Problem(g), "8: neuron 1 lacks 1 of its 3 inputs");
  g = Example();
  g.genes.resize(3);
  EXPECT_EQ(Problem(g), "3: only 1 of 2 output neurons");
  g = Example();
  g.genes.push_back(In(1));
  EXPECT_EQ(Problem(g),
            "9: a input gene outside any neuron (every top-level gene is an output neuron)");
  g = Example();
  g.outputs = 1;
  EXPECT_EQ(Problem(g), "3: more output neurons than the 1 outputs");
  g = Example();
  g.genes[4].arity = 0;
  g.genes.erase(g.genes.begin() + 5, g.genes.begin() + 7);
  g.genes[3].arity = 3;
  EXPECT_EQ(Problem(g), "4: a neuron needs at least one input");
}

TEST(GenomeTest, OpenGenomesAreRejected) {
  Genome g = Example();
  g.genes[6].ref = 2;
  EXPECT_EQ(Problem(g), "6: input index 2 outside [0, 2)");
  g = Example();
  g.genes[4].ref = 0;
  EXPECT_EQ(Problem(g), "4: neuron id 0 used twice");
  g = Example();
  g.genes[4].ref = 3;
  EXPECT_EQ(Problem(g), "4: neuron id 3 outside [0, next_id 3)");
  g = Example();
  g.next_id = 5;
  g.genes[7].ref = 4;
  EXPECT_EQ(Problem(g), "7: recurrent jumper names neuron 4, which does not exist");
  g = Example();
  g.genes[2].weight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Problem(g), "2: weight is not a finite number");
  EXPECT_THROW(RequireValid(g, "test"), std::logic_error);
}

TEST(GenomeTest, ForwardJumpersMustPointRight) {
  Genome g = Example();
  // a forward jumper in output 1 to neuron 0 (to its left) would close a cycle
  g.genes[7] = Fwd(0);
  EXPECT_EQ(Problem(g),
            "7: forward jumper to neuron 0, which is not to its right (forward links must not form "
            "a cycle)");
  // a neuron's forward jumper to itself is a cycle too
  g = Example();
  g.genes[7] = Fwd(1);
  EXPECT_NE(Problem(g), "");
  // the same link as a recurrent jumper is fine
  g.genes[7] = Rec(1);
  EXPECT_EQ(Problem(g), "");
}

TEST(GenomeTest, DuplicateLinksIntoOneNeuronAreRejected) {
  Genome g = Example();
  g.genes[6].ref = 0;
  EXPECT_EQ(Problem(g), "6: duplicate input link into neuron 2");
  g = Example();
  g.genes[7] = Bias();
  EXPECT_EQ(Problem(g), "8: duplicate bias link into neuron 1");
  // the same input into two different neurons is fine
  g = Example();
  EXPECT_EQ(g.genes[2].ref, g.genes[5].ref);
  EXPECT_EQ(Problem(g), "");
}

}  // namespace
}  // namespace evorof
