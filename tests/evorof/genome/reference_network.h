#pragma once
// A naive, recursive evaluator of CGE genomes, independent of the stack
// machine in evorof/network: the oracle the tests compare against.

#include <functional>
#include <map>
#include <vector>

#include "evorof/genome/genome.h"

namespace evorof::testing {

/// Neuron outputs by id; evaluation by recursion over the subtrees.
class ReferenceNetwork {
 public:
  explicit ReferenceNetwork(const Genome& genome, std::function<double(double)> hidden,
                            std::function<double(double)> output)
      : genome_(genome), hidden_(std::move(hidden)), output_(std::move(output)) {
    std::size_t i = 0;
    while (i < genome_.genes.size()) {
      top_.push_back(i);
      i = SubtreeEnd(genome_, i);
    }
    for (std::size_t k = 0; k < genome_.genes.size(); ++k)
      if (genome_.genes[k].kind == GeneKind::kNeuron) index_[genome_.genes[k].ref] = k;
  }

  std::vector<double> Step(const std::vector<double>& inputs) {
    inputs_ = &inputs;
    current_.clear();
    std::vector<double> out;
    for (std::size_t t : top_) out.push_back(Neuron(t));
    previous_ = current_;
    // neurons reachable only through recurrent jumpers do not exist: every
    // neuron is inside some output tree, so current_ now has all of them
    return out;
  }

 private:
  double Neuron(std::size_t index) {
    const Gene& n = genome_.genes[index];
    if (auto it = current_.find(n.ref); it != current_.end()) return it->second;
    double sum = 0.0;
    std::size_t child = index + 1;
    for (int a = 0; a < n.arity; ++a) {
      const Gene& g = genome_.genes[child];
      switch (g.kind) {
        case GeneKind::kInput:
          sum += (*inputs_)[static_cast<std::size_t>(g.ref)] * g.weight;
          break;
        case GeneKind::kBias:
          sum += g.weight;
          break;
        case GeneKind::kForward:
          sum += Neuron(index_.at(g.ref)) * g.weight;
          break;
        case GeneKind::kRecurrent: {
          auto it = previous_.find(g.ref);
          sum += (it == previous_.end() ? 0.0 : it->second) * g.weight;
          break;
        }
        case GeneKind::kNeuron:
          sum += Neuron(child) * g.weight;
          break;
      }
      child = SubtreeEnd(genome_, child);
    }
    const bool top = std::find(top_.begin(), top_.end(), index) != top_.end();
    const double out = top ? output_(sum) : hidden_(sum);
    current_[n.ref] = out;
    return out;
  }

  Genome genome_;
  std::function<double(double)> hidden_, output_;
  std::vector<std::size_t> top_;
  std::map<int, std::size_t> index_;
  std::map<int, double> current_, previous_;
  const std::vector<double>* inputs_ = nullptr;
};

/// True when the graph of forward links (subtree inputs and forward
/// jumpers) has no cycle: checked by depth-first search, independently of
/// the position rule of FindProblem.
inline bool ForwardLinksAcyclic(const Genome& genome) {
  std::map<int, std::vector<int>> inputs;  // neuron id -> ids it reads in the same step
  const std::vector<int> parent = ParentIndices(genome);
  for (std::size_t i = 0; i < genome.genes.size(); ++i) {
    if (parent[i] < 0) continue;
    const Gene& g = genome.genes[i];
    const int owner = genome.genes[static_cast<std::size_t>(parent[i])].ref;
    if (g.kind == GeneKind::kNeuron || g.kind == GeneKind::kForward) inputs[owner].push_back(g.ref);
  }
  std::map<int, int> state;  // 1 on the path, 2 done
  std::function<bool(int)> visit = [&](int id) {
    if (state[id] == 1) return false;
    if (state[id] == 2) return true;
    state[id] = 1;
    for (int next : inputs[id])
      if (!visit(next)) return false;
    state[id] = 2;
    return true;
  };
  for (const Gene& g : genome.genes)
    if (g.kind == GeneKind::kNeuron && !visit(g.ref)) return false;
  return true;
}

}  // namespace evorof::testing
