#include "evorof/genome/mutation.h"

#include <algorithm>

namespace evorof {
namespace {

// indices of the top-level (output) neurons
std::vector<bool> TopLevel(const Genome& genome) {
  std::vector<bool> top(genome.genes.size(), false);
  for (std::size_t i = 0; i < genome.genes.size(); i = SubtreeEnd(genome, i)) top[i] = true;
  return top;
}

std::vector<std::size_t> NeuronIndices(const Genome& genome) {
  std::vector<std::size_t> neurons;
  for (std::size_t i = 0; i < genome.genes.size(); ++i)
    if (genome.genes[i].kind == GeneKind::kNeuron) neurons.push_back(i);
  return neurons;
}

// the direct inputs of the neuron at `index`, as gene indices
std::vector<std::size_t> DirectInputs(const Genome& genome, std::size_t index) {
  std::vector<std::size_t> children;
  std::size_t i = index + 1;
  for (int a = 0; a < genome.genes[index].arity; ++a) {
    children.push_back(i);
    i = SubtreeEnd(genome, i);
  }
  return children;
}

bool HasLink(const Genome& genome, std::size_t neuron, GeneKind kind, int ref) {
  for (std::size_t c : DirectInputs(genome, neuron)) {
    const Gene& g = genome.genes[c];
    if (g.kind == kind && g.ref == ref) return true;
  }
  return false;
}

void InsertInput(Genome& genome, std::size_t neuron, const std::vector<Gene>& subtree) {
  genome.genes.insert(genome.genes.begin() + static_cast<std::ptrdiff_t>(neuron) + 1,
                      subtree.begin(), subtree.end());
  ++genome.genes[neuron].arity;
}

constexpr int kTries = 8;

}  // namespace

void MutateWeights(Genome& genome, Rng& rng, const WeightMutationOptions& options) {
  const std::vector<bool> top = TopLevel(genome);
  for (std::size_t i = 0; i < genome.genes.size(); ++i) {
    if (top[i] || !rng.Bernoulli(options.probability)) continue;
    double& w = genome.genes[i].weight;
    if (rng.Bernoulli(options.replace_probability)) {
      w = rng.Uniform(-options.initial_range, options.initial_range);
    } else {
      w += options.sigma * rng.Normal();
    }
    w = std::clamp(w, -options.limit, options.limit);
  }
}

bool AddForwardJumper(Genome& genome, Rng& rng) {
  const std::vector<std::size_t> neurons = NeuronIndices(genome);
  for (int t = 0; t < kTries; ++t) {
    const std::size_t target = neurons[rng.Below(neurons.size())];
    // sources: neurons to the right, not already linked into the target
    std::vector<int> direct;
    for (std::size_t c : DirectInputs(genome, target)) {
      const Gene& g = genome.genes[c];
      if (g.kind == GeneKind::kNeuron || g.kind == GeneKind::kForward) direct.push_back(g.ref);
    }
    std::vector<int> sources;
    for (std::size_t n : neurons) {
      const int id = genome.genes[n].ref;
      if (n > target && std::find(direct.begin(), direct.end(), id) == direct.end())
        sources.push_back(id);
    }
    if (sources.empty()) continue;
    Gene jumper;
    jumper.kind = GeneKind::kForward;
    jumper.ref = sources[rng.Below(sources.size())];
    InsertInput(genome, target, {jumper});
    return true;
  }
  return false;
}

bool AddRecurrentJumper(Genome& genome, Rng& rng, bool allow_self) {
  const std::vector<std::size_t> neurons = NeuronIndices(genome);
  for (int t = 0; t < kTries; ++t) {
    const std::size_t target = neurons[rng.Below(neurons.size())];
    std::vector<int> sources;
    for (std::size_t n : neurons) {
      const int id = genome.genes[n].ref;
      if (!allow_self && n == target) continue;
      if (!HasLink(genome, target, GeneKind::kRecurrent, id)) sources.push_back(id);
    }
    if (sources.empty()) continue;
    Gene jumper;
    jumper.kind = GeneKind::kRecurrent;
    jumper.ref = sources[rng.Below(sources.size())];
    InsertInput(genome, target, {jumper});
    return true;
  }
  return false;
}

bool AddSubgenome(Genome& genome, Rng& rng, double input_fraction, double initial_range,
                  const std::array<double, kNeuronParameters>& params) {
  const std::vector<std::size_t> neurons = NeuronIndices(genome);
  if (neurons.empty()) return false;
  const std::size_t parent = neurons[rng.Below(neurons.size())];
  std::vector<Gene> subtree(1);
  subtree[0].kind = GeneKind::kNeuron;
  subtree[0].ref = genome.next_id;
  subtree[0].weight = 0.0;
  subtree[0].params = params;
  for (int i = 0; i < genome.inputs; ++i) {
    if (!rng.Bernoulli(input_fraction)) continue;
    Gene input;
    input.kind = GeneKind::kInput;
    input.ref = i;
    input.weight = rng.Uniform(-initial_range, initial_range);
    subtree.push_back(input);
  }
  if (subtree.size() == 1 && genome.inputs > 0) {
    Gene input;
    input.kind = GeneKind::kInput;
    input.ref = static_cast<int>(rng.Below(static_cast<std::uint64_t>(genome.inputs)));
    input.weight = rng.Uniform(-initial_range, initial_range);
    subtree.push_back(input);
  }
  Gene bias;
  bias.kind = GeneKind::kBias;
  bias.weight = rng.Uniform(-initial_range, initial_range);
  subtree.push_back(bias);
  subtree[0].arity = static_cast<int>(subtree.size()) - 1;
  ++genome.next_id;
  InsertInput(genome, parent, subtree);
  return true;
}

bool RemoveGene(Genome& genome, Rng& rng) {
  std::vector<int> parent = ParentIndices(genome);
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < genome.genes.size(); ++i)
    if (parent[i] >= 0 && genome.genes[static_cast<std::size_t>(parent[i])].arity >= 2)
      candidates.push_back(i);
  if (candidates.empty()) return false;
  const std::size_t index = candidates[rng.Below(candidates.size())];
  const std::size_t end = SubtreeEnd(genome, index);
  std::vector<int> removed;
  for (std::size_t i = index; i < end; ++i)
    if (genome.genes[i].kind == GeneKind::kNeuron) removed.push_back(genome.genes[i].ref);
  --genome.genes[static_cast<std::size_t>(parent[index])].arity;
  genome.genes.erase(genome.genes.begin() + static_cast<std::ptrdiff_t>(index),
                     genome.genes.begin() + static_cast<std::ptrdiff_t>(end));
  // jumpers that named a removed neuron go too (a neuron left without
  // inputs gets a zero-weight bias instead)
  for (bool again = !removed.empty(); again;) {
    again = false;
    parent = ParentIndices(genome);
    for (std::size_t i = 0; i < genome.genes.size(); ++i) {
      Gene& g = genome.genes[i];
      const bool jumper = g.kind == GeneKind::kForward || g.kind == GeneKind::kRecurrent;
      if (!jumper || std::find(removed.begin(), removed.end(), g.ref) == removed.end()) continue;
      Gene& owner = genome.genes[static_cast<std::size_t>(parent[i])];
      if (owner.arity >= 2) {
        --owner.arity;
        genome.genes.erase(genome.genes.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        g = Gene{};
      }
      again = true;
      break;
    }
  }
  return true;
}

int MutateStructure(Genome& genome, Rng& rng, const StructuralMutationOptions& options,
                    double initial_range, const std::array<double, kNeuronParameters>& params) {
  int applied = 0;
  if (rng.Bernoulli(options.add_subgenome_probability))
    applied += AddSubgenome(genome, rng, options.subgenome_input_fraction, initial_range, params);
  if (rng.Bernoulli(options.add_forward_probability)) applied += AddForwardJumper(genome, rng);
  if (rng.Bernoulli(options.add_recurrent_probability))
    applied += AddRecurrentJumper(genome, rng, options.recurrent_self);
  if (rng.Bernoulli(options.remove_gene_probability)) applied += RemoveGene(genome, rng);
  return applied;
}

void MutateNeuronParameters(Genome& genome, Rng& rng, const ParameterMutationOptions& options) {
  for (Gene& g : genome.genes) {
    if (g.kind != GeneKind::kNeuron) continue;
    for (int p = 0; p < kNeuronParameters; ++p) {
      if (options.sigma[p] <= 0.0 || !rng.Bernoulli(options.probability)) continue;
      double& value = g.params[static_cast<std::size_t>(p)];
      value = std::clamp(value + options.sigma[p] * rng.Normal(), options.min[p], options.max[p]);
    }
  }
}

}  // namespace evorof
