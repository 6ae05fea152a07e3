#include "evorof/genome/crossover.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <unordered_set>
#include <vector>

namespace evorof {
namespace {

struct Node {
  Gene gene;
  std::vector<Node> inputs;
};

Node ReadTree(const std::vector<Gene>& genes, std::size_t& i) {
  Node node{genes[i++], {}};
  if (node.gene.kind == GeneKind::kNeuron) {
    node.inputs.reserve(static_cast<std::size_t>(node.gene.arity));
    for (int a = 0; a < node.gene.arity; ++a) node.inputs.push_back(ReadTree(genes, i));
  }
  return node;
}

std::vector<Node> ReadTrees(const Genome& genome) {
  std::vector<Node> trees;
  std::size_t i = 0;
  while (i < genome.genes.size()) trees.push_back(ReadTree(genome.genes, i));
  return trees;
}

void WriteTree(const Node& node, std::vector<Gene>& genes) {
  genes.push_back(node.gene);
  genes.back().arity =
      node.gene.kind == GeneKind::kNeuron ? static_cast<int>(node.inputs.size()) : 0;
  for (const Node& input : node.inputs) WriteTree(input, genes);
}

bool Matches(const Gene& a, const Gene& b) {
  if (a.kind != b.kind) return false;
  return a.kind == GeneKind::kBias || a.ref == b.ref;
}

class Crosser {
 public:
  Crosser(const Genome& fitter, Rng& rng, double other_probability)
      : rng_(rng), other_probability_(other_probability) {
    for (const Gene& g : fitter.genes)
      if (g.kind == GeneKind::kNeuron) fitter_ids_.insert(g.ref);
  }

  // a: the fitter parent's node, b: the matching node of the other parent
  Node Cross(const Node& a, const Node& b) {
    Node child{a.gene, {}};
    if (rng_.Bernoulli(0.5)) {
      child.gene.weight = b.gene.weight;
      child.gene.params = b.gene.params;
    }
    if (child.gene.kind != GeneKind::kNeuron) return child;
    std::vector<bool> used(b.inputs.size(), false);
    for (const Node& input : a.inputs) {
      std::size_t match = b.inputs.size();
      for (std::size_t k = 0; k < b.inputs.size(); ++k) {
        if (!used[k] && Matches(input.gene, b.inputs[k].gene)) {
          match = k;
          break;
        }
      }
      if (match == b.inputs.size()) {
        child.inputs.push_back(input);
      } else {
        used[match] = true;
        child.inputs.push_back(Cross(input, b.inputs[match]));
      }
    }
    for (std::size_t k = 0; k < b.inputs.size(); ++k) {
      if (used[k] || !rng_.Bernoulli(other_probability_)) continue;
      if (auto copy = CopyOther(b.inputs[k])) child.inputs.push_back(std::move(*copy));
    }
    if (child.inputs.empty()) child.inputs.push_back(Node{Gene{}, {}});
    return child;
  }

 private:
  // a subtree of the other parent without the neurons the fitter parent has
  std::optional<Node> CopyOther(const Node& node) {
    if (node.gene.kind != GeneKind::kNeuron) return node;
    if (fitter_ids_.count(node.gene.ref)) return std::nullopt;
    Node copy{node.gene, {}};
    for (const Node& input : node.inputs)
      if (auto c = CopyOther(input)) copy.inputs.push_back(std::move(*c));
    if (copy.inputs.empty()) copy.inputs.push_back(Node{Gene{}, {}});
    return copy;
  }

  Rng& rng_;
  double other_probability_;
  std::unordered_set<int> fitter_ids_;
};

}  // namespace

int DropDanglingJumpers(Genome& genome) {
  int dropped = 0;
  for (;;) {
    std::vector<int> position(static_cast<std::size_t>(genome.next_id), -1);
    for (std::size_t i = 0; i < genome.genes.size(); ++i)
      if (genome.genes[i].kind == GeneKind::kNeuron)
        position[static_cast<std::size_t>(genome.genes[i].ref)] = static_cast<int>(i);
    std::size_t bad = genome.genes.size();
    for (std::size_t i = 0; i < genome.genes.size() && bad == genome.genes.size(); ++i) {
      const Gene& g = genome.genes[i];
      if (g.kind != GeneKind::kForward && g.kind != GeneKind::kRecurrent) continue;
      const int at =
          g.ref >= 0 && g.ref < genome.next_id ? position[static_cast<std::size_t>(g.ref)] : -1;
      if (at < 0 || (g.kind == GeneKind::kForward && at <= static_cast<int>(i))) bad = i;
    }
    if (bad == genome.genes.size()) return dropped;
    const std::vector<int> parent = ParentIndices(genome);
    Gene& owner = genome.genes[static_cast<std::size_t>(parent[bad])];
    if (owner.arity >= 2) {
      --owner.arity;
      genome.genes.erase(genome.genes.begin() + static_cast<std::ptrdiff_t>(bad));
    } else {
      genome.genes[bad] = Gene{};
    }
    ++dropped;
  }
}

Genome CrossoverGenomes(const Genome& fitter, const Genome& other, Rng& rng,
                        double other_disjoint_probability) {
  if (fitter.inputs != other.inputs || fitter.outputs != other.outputs)
    throw std::invalid_argument("CrossoverGenomes: parents of different shapes");
  const std::vector<Node> a = ReadTrees(fitter);
  const std::vector<Node> b = ReadTrees(other);
  Crosser crosser(fitter, rng, other_disjoint_probability);
  Genome child;
  child.inputs = fitter.inputs;
  child.outputs = fitter.outputs;
  child.next_id = std::max(fitter.next_id, other.next_id);
  child.genes.reserve(fitter.genes.size() + other.genes.size());
  for (std::size_t t = 0; t < a.size(); ++t) {
    const bool match = t < b.size() && Matches(a[t].gene, b[t].gene);
    WriteTree(match ? crosser.Cross(a[t], b[t]) : a[t], child.genes);
  }
  DropDanglingJumpers(child);
  return child;
}

}  // namespace evorof
