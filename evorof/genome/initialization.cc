#include "evorof/genome/initialization.h"

#include <vector>

namespace evorof {
namespace {

Gene Link(GeneKind kind, int ref, double weight) {
  Gene g;
  g.kind = kind;
  g.ref = ref;
  g.weight = weight;
  return g;
}

Gene Neuron(int id, int arity, double weight, const std::array<double, kNeuronParameters>& params) {
  Gene g = Link(GeneKind::kNeuron, id, weight);
  g.arity = arity;
  g.params = params;
  return g;
}

}  // namespace

Genome MinimalGenome(int inputs, int outputs, Rng& rng, double initial_range,
                     const std::array<double, kNeuronParameters>& params) {
  Genome genome;
  genome.inputs = inputs;
  genome.outputs = outputs;
  genome.next_id = outputs;
  for (int o = 0; o < outputs; ++o) {
    genome.genes.push_back(Neuron(o, inputs + 1, 0.0, params));
    for (int i = 0; i < inputs; ++i)
      genome.genes.push_back(Link(GeneKind::kInput, i, rng.Uniform(-initial_range, initial_range)));
    genome.genes.push_back(Link(GeneKind::kBias, 0, rng.Uniform(-initial_range, initial_range)));
  }
  return genome;
}

Genome HiddenLayerGenome(int inputs, int outputs, int hidden, bool direct, Rng& rng,
                         double initial_range,
                         const std::array<double, kNeuronParameters>& params) {
  Genome genome;
  genome.inputs = inputs;
  genome.outputs = outputs;
  genome.next_id = outputs + hidden;
  auto weight = [&] { return rng.Uniform(-initial_range, initial_range); };
  const int direct_inputs = direct ? inputs : 0;
  for (int o = 0; o < outputs; ++o) {
    genome.genes.push_back(Neuron(o, hidden + direct_inputs + 1, 0.0, params));
    const bool last = o == outputs - 1;
    for (int h = 0; h < hidden; ++h) {
      const int id = outputs + h;
      if (!last) {
        genome.genes.push_back(Link(GeneKind::kForward, id, weight()));
        continue;
      }
      genome.genes.push_back(Neuron(id, inputs + 1, weight(), params));
      for (int i = 0; i < inputs; ++i) genome.genes.push_back(Link(GeneKind::kInput, i, weight()));
      genome.genes.push_back(Link(GeneKind::kBias, 0, weight()));
    }
    for (int i = 0; i < direct_inputs; ++i)
      genome.genes.push_back(Link(GeneKind::kInput, i, weight()));
    genome.genes.push_back(Link(GeneKind::kBias, 0, weight()));
  }
  return genome;
}

Genome EantGenome(int inputs, int outputs, int mutations, Rng& rng, double initial_range,
                  const StructuralMutationOptions& options,
                  const std::array<double, kNeuronParameters>& params) {
  Genome genome = MinimalGenome(inputs, outputs, rng, initial_range, params);
  std::vector<int> operators;
  if (options.add_subgenome_probability > 0) operators.push_back(0);
  if (options.add_forward_probability > 0) operators.push_back(1);
  if (options.add_recurrent_probability > 0) operators.push_back(2);
  if (operators.empty()) return genome;
  for (int m = 0; m < mutations; ++m) {
    switch (operators[rng.Below(operators.size())]) {
      case 0:
        AddSubgenome(genome, rng, options.subgenome_input_fraction, initial_range, params);
        break;
      case 1:
        AddForwardJumper(genome, rng);
        break;
      default:
        AddRecurrentJumper(genome, rng, options.recurrent_self);
        break;
    }
  }
  // links that the operators started at zero get random weights: there is
  // no behaviour to keep yet, and the population gains diversity
  std::vector<bool> top(genome.genes.size(), false);
  for (std::size_t i = 0; i < genome.genes.size(); i = SubtreeEnd(genome, i)) top[i] = true;
  for (std::size_t i = 0; i < genome.genes.size(); ++i)
    if (!top[i] && genome.genes[i].weight == 0.0)
      genome.genes[i].weight = rng.Uniform(-initial_range, initial_range);
  return genome;
}

}  // namespace evorof
