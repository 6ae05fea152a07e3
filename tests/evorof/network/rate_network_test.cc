#include "evorof/network/rate_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "evorof/genome/text_format.h"

namespace evorof {
namespace {

Genome Parse(const std::string& body, int inputs, int outputs) {
  return ParseGenomeText("evorof-genome 1 ann\ninputs " + std::to_string(inputs) + "\noutputs " +
                             std::to_string(outputs) + "\n" + body,
                         "test")
      .genome;
}

double Sigmoid(double x, double s = 4.924273) { return 1.0 / (1.0 + std::exp(-s * x)); }

TEST(ActivationTest, Functions) {
  EXPECT_DOUBLE_EQ((Activation{ActivationKind::kSigmoid, 1.0})(0.3), 1.0 / (1.0 + std::exp(-0.3)));
  EXPECT_DOUBLE_EQ((Activation{ActivationKind::kSigmoid, 4.924273})(0.0), 0.5);
  EXPECT_DOUBLE_EQ((Activation{ActivationKind::kTanh, 2.0})(0.3), std::tanh(0.6));
  EXPECT_DOUBLE_EQ((Activation{ActivationKind::kLinear, 1.5})(-2.0), -3.0);
  EXPECT_EQ((Activation{ActivationKind::kStep, 1.0})(0.0), 0.0);
  EXPECT_EQ((Activation{ActivationKind::kStep, 1.0})(1e-9), 1.0);
  ActivationKind k;
  EXPECT_TRUE(ParseActivation("tanh", k));
  EXPECT_EQ(k, ActivationKind::kTanh);
  EXPECT_FALSE(ParseActivation("relu", k));
}

TEST(RateNetworkTest, PerceptronComputesWeightedSum) {
  const Genome g = Parse("neuron 0 0 3\n input 0 0.5\n input 1 -2\n bias 0.25\n", 2, 1);
  RateNetwork net;
  net.Build(g, Activation{}, Activation{ActivationKind::kLinear, 1.0});
  std::vector<double> in = {1.0, 0.5}, out(1);
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], 0.5 - 1.0 + 0.25);
}

// a hand-made XOR network: hidden h = step(x0 + x1 - 1.5) (AND), out = step(x0 + x1 - 2 h - 0.5)
TEST(RateNetworkTest, HandMadeXorWithHiddenNeuron) {
  const Genome g = Parse(
      "neuron 0 0 4\n neuron 1 -2 3\n  input 0 1\n  input 1 1\n  bias -1.5\n input 0 1\n"
      " input 1 1\n bias -0.5\n",
      2, 1);
  RateNetwork net;
  net.Build(g, Activation{ActivationKind::kStep, 1.0}, Activation{ActivationKind::kStep, 1.0});
  std::vector<double> out(1);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      std::vector<double> in = {double(a), double(b)};
      net.Step(in, out);
      EXPECT_EQ(out[0], double(a ^ b)) << a << b;
    }
  EXPECT_EQ(net.neurons(), 2u);
}

TEST(RateNetworkTest, ForwardJumperReadsTheCurrentStep) {
  // output 0 reads hidden neuron 2 of output 1 in the same step
  const Genome g =
      Parse("neuron 0 0 1\n forward 2 3\nneuron 1 0 1\n neuron 2 1 1\n  input 0 1\n", 1, 2);
  RateNetwork net;
  const Activation linear{ActivationKind::kLinear, 1.0};
  net.Build(g, linear, linear);
  std::vector<double> in = {2.0}, out(2);
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], 6.0);
  EXPECT_DOUBLE_EQ(out[1], 2.0);
  in[0] = -1.0;
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], -3.0);
}

TEST(RateNetworkTest, RecurrentJumperReadsThePreviousStep) {
  // out(t) = x(t) + 0.5 out(t-1): a leaky integrator
  const Genome g = Parse("neuron 0 0 2\n input 0 1\n recurrent 0 0.5\n", 1, 1);
  RateNetwork net;
  const Activation linear{ActivationKind::kLinear, 1.0};
  net.Build(g, linear, linear);
  std::vector<double> in = {1.0}, out(1);
  double expected = 0.0;
  for (int t = 0; t < 10; ++t) {
    net.Step(in, out);
    expected = 1.0 + 0.5 * expected;
    EXPECT_DOUBLE_EQ(out[0], expected);
  }
  net.Reset();
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], 1.0);
}

TEST(RateNetworkTest, RecurrentJumperToANeuronEvaluatedLater) {
  // output 0 reads output 1 of the previous step; output 1 = x
  const Genome g = Parse("neuron 0 0 1\n recurrent 1 1\nneuron 1 0 1\n input 0 1\n", 1, 2);
  RateNetwork net;
  const Activation linear{ActivationKind::kLinear, 1.0};
  net.Build(g, linear, linear);
  std::vector<double> out(2);
  std::vector<double> in = {3.0};
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], 0.0);
  in[0] = 5.0;
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], 3.0);
  EXPECT_DOUBLE_EQ(out[1], 5.0);
}

TEST(RateNetworkTest, HiddenAndOutputActivationsDifferAndWeightsUpdate) {
  Genome g = Parse("neuron 0 0 1\n neuron 1 2 1\n  input 0 1\n", 1, 1);
  RateNetwork net;
  net.Build(g, Activation{}, Activation{ActivationKind::kLinear, 1.0});
  std::vector<double> in = {0.1}, out(1);
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], 2.0 * Sigmoid(0.1));
  g.genes[1].weight = -1.0;
  net.UpdateWeights(g);
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], -Sigmoid(0.1));
  std::vector<double> wrong(2);
  EXPECT_THROW(net.Step(wrong, out), std::invalid_argument);
}

}  // namespace
}  // namespace evorof
