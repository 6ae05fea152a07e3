#include "evorof/genome/genome.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace evorof {

const char* GeneKindName(GeneKind kind) {
  switch (kind) {
    case GeneKind::kNeuron:
      return "neuron";
    case GeneKind::kInput:
      return "input";
    case GeneKind::kBias:
      return "bias";
    case GeneKind::kForward:
      return "forward";
    case GeneKind::kRecurrent:
      return "recurrent";
  }
  return "?";
}

std::uint64_t LinkKey(const Gene& gene) {
  return (static_cast<std::uint64_t>(gene.kind) << 32) |
         static_cast<std::uint32_t>(gene.kind == GeneKind::kBias ? 0 : gene.ref);
}

std::size_t SubtreeEnd(const Genome& genome, std::size_t index) {
  std::size_t open = 1;
  std::size_t i = index;
  while (open > 0 && i < genome.genes.size()) {
    const Gene& gene = genome.genes[i];
    open += gene.kind == GeneKind::kNeuron ? static_cast<std::size_t>(gene.arity) : 0;
    --open;
    ++i;
  }
  return i;
}

std::vector<int> ParentIndices(const Genome& genome) {
  std::vector<int> parent(genome.genes.size(), -1);
  // (neuron index, inputs still to come)
  std::vector<std::pair<int, int>> open;
  for (std::size_t i = 0; i < genome.genes.size(); ++i) {
    if (!open.empty()) {
      parent[i] = open.back().first;
      --open.back().second;
    }
    const Gene& gene = genome.genes[i];
    if (gene.kind == GeneKind::kNeuron && gene.arity > 0)
      open.emplace_back(static_cast<int>(i), gene.arity);
    while (!open.empty() && open.back().second == 0) open.pop_back();
  }
  return parent;
}

std::size_t NeuronCount(const Genome& genome) {
  return static_cast<std::size_t>(
      std::count_if(genome.genes.begin(), genome.genes.end(),
                    [](const Gene& g) { return g.kind == GeneKind::kNeuron; }));
}

std::optional<GenomeProblem> FindProblem(const Genome& genome) {
  const std::vector<Gene>& genes = genome.genes;
  auto problem = [](std::size_t gene, std::string message) {
    return std::optional<GenomeProblem>(GenomeProblem{gene, std::move(message)});
  };
  if (genome.inputs < 0 || genome.outputs < 1)
    return problem(0, "a genome needs inputs >= 0 and outputs >= 1");
  if (genome.next_id > kMaxNeuronId)
    return problem(0, "next_id " + std::to_string(genome.next_id) + " is above the limit " +
                          std::to_string(kMaxNeuronId));

  // completeness: exactly `outputs` neuron trees
  std::vector<std::pair<std::size_t, int>> open;
  int trees = 0;
  std::vector<int> parent(genes.size(), -1);
  for (std::size_t i = 0; i < genes.size(); ++i) {
    const Gene& gene = genes[i];
    if (open.empty()) {
      if (gene.kind != GeneKind::kNeuron)
        return problem(i,
                       std::string("a ") + GeneKindName(gene.kind) +
                           " gene outside any neuron (every top-level gene is an output neuron)");
      if (++trees > genome.outputs)
        return problem(
            i, "more output neurons than the " + std::to_string(genome.outputs) + " outputs");
    } else {
      parent[i] = static_cast<int>(open.back().first);
      --open.back().second;
    }
    if (gene.kind == GeneKind::kNeuron) {
      if (gene.arity < 1) return problem(i, "a neuron needs at least one input");
      open.emplace_back(i, gene.arity);
    } else if (gene.arity != 0) {
      return problem(i, "only neurons have inputs");
    }
    while (!open.empty() && open.back().second == 0) open.pop_back();
  }
  if (!open.empty()) {
    const Gene& neuron = genes[open.back().first];
    return problem(genes.size(), "neuron " + std::to_string(neuron.ref) + " lacks " +
                                     std::to_string(open.back().second) + " of its " +
                                     std::to_string(neuron.arity) + " inputs");
  }
  if (trees < genome.outputs)
    return problem(genes.size(), "only " + std::to_string(trees) + " of " +
                                     std::to_string(genome.outputs) + " output neurons");

  // closedness: unique neuron ids, their positions
  std::vector<int> position(static_cast<std::size_t>(std::max(genome.next_id, 0)), -1);
  for (std::size_t i = 0; i < genes.size(); ++i) {
    const Gene& gene = genes[i];
    if (!std::isfinite(gene.weight)) return problem(i, "weight is not a finite number");
    if (gene.kind != GeneKind::kNeuron) continue;
    for (double p : gene.params)
      if (!std::isfinite(p)) return problem(i, "neuron parameter is not a finite number");
    if (gene.ref < 0 || gene.ref >= genome.next_id)
      return problem(i, "neuron id " + std::to_string(gene.ref) + " outside [0, next_id " +
                            std::to_string(genome.next_id) + ")");
    if (position[static_cast<std::size_t>(gene.ref)] >= 0)
      return problem(i, "neuron id " + std::to_string(gene.ref) + " used twice");
    position[static_cast<std::size_t>(gene.ref)] = static_cast<int>(i);
  }
  std::vector<std::pair<int, std::uint64_t>> links;
  for (std::size_t i = 0; i < genes.size(); ++i) {
    const Gene& gene = genes[i];
    switch (gene.kind) {
      case GeneKind::kNeuron:
        continue;
      case GeneKind::kInput:
        if (gene.ref < 0 || gene.ref >= genome.inputs)
          return problem(i, "input index " + std::to_string(gene.ref) + " outside [0, " +
                                std::to_string(genome.inputs) + ")");
        break;
      case GeneKind::kBias:
        if (gene.ref != 0) return problem(i, "a bias gene has no index");
        break;
      case GeneKind::kForward:
      case GeneKind::kRecurrent: {
        const bool exists = gene.ref >= 0 && gene.ref < genome.next_id &&
                            position[static_cast<std::size_t>(gene.ref)] >= 0;
        if (!exists)
          return problem(i, std::string(GeneKindName(gene.kind)) + " jumper names neuron " +
                                std::to_string(gene.ref) + ", which does not exist");
        if (gene.kind == GeneKind::kForward &&
            position[static_cast<std::size_t>(gene.ref)] <= static_cast<int>(i))
          return problem(i, "forward jumper to neuron " + std::to_string(gene.ref) +
                                ", which is not to its right (forward links must not form a "
                                "cycle)");
        break;
      }
    }
    links.emplace_back(parent[i], LinkKey(gene));
  }
  // no duplicate link into one neuron
  std::vector<std::size_t> order(links.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return links[a] < links[b]; });
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (links[order[k]] == links[order[k - 1]]) {
      // report the later of the two genes
      std::size_t later = 0;
      std::size_t seen = 0;
      for (std::size_t i = 0; i < genes.size(); ++i) {
        if (genes[i].kind == GeneKind::kNeuron) continue;
        if (seen == std::max(order[k], order[k - 1])) {
          later = i;
          break;
        }
        ++seen;
      }
      return problem(later, std::string("duplicate ") + GeneKindName(genes[later].kind) +
                                " link into neuron " +
                                std::to_string(genes[static_cast<std::size_t>(parent[later])].ref));
    }
  }
  return std::nullopt;
}

void RequireValid(const Genome& genome, const char* operation) {
  if (auto p = FindProblem(genome)) {
    throw std::logic_error(std::string(operation) + " produced an invalid genome: gene " +
                           std::to_string(p->gene) + ": " + p->message);
  }
}

}  // namespace evorof
