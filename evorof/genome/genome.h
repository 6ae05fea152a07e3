#pragma once
// The Common Genetic Encoding (CGE): a network as a linear genome in prefix order.
//
// The genome is a sequence of `outputs` trees written in prefix order. A
// neuron gene is followed by its `arity` inputs, each one gene (input, bias,
// jumper) or a whole neuron subtree. Jumpers connect to neurons elsewhere in
// the genome: a forward jumper reads the source's output of the current
// step, a recurrent jumper the source's output of the previous step. The
// network is evaluated directly from this sequence (evorof/network).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace evorof {

/// The kinds of CGE gene.
enum class GeneKind : std::uint8_t {
  kNeuron,     ///< a neuron with `arity` inputs following it
  kInput,      ///< the network input number `ref` (0-based)
  kBias,       ///< the constant input 1
  kForward,    ///< forward jumper: output of neuron `ref` in the current step
  kRecurrent,  ///< recurrent jumper: output of neuron `ref` in the previous step
};

/// Neuron ids (and next_id) stay at or below this bound, so that tables indexed by id stay small.
inline constexpr int kMaxNeuronId = 1 << 24;

/// Number of neuron parameters a neuron gene carries (spiking models use them).
inline constexpr int kNeuronParameters = 4;

/// One gene of a CGE genome.
struct Gene {
  GeneKind kind = GeneKind::kBias;
  /// Neuron: its identifier; input: the input index; jumper: the source
  /// neuron's identifier; bias: 0.
  int ref = 0;
  /// Neuron: the number of inputs (genes or subtrees) that follow; else 0.
  int arity = 0;
  /// Weight of the link from this gene to the neuron it is an input of
  /// (ignored for the top-level output neurons).
  double weight = 0.0;
  /// Neuron parameters (spiking models, e.g. Izhikevich a, b, c, d); zero for rate neurons.
  std::array<double, kNeuronParameters> params{};

  bool operator==(const Gene&) const = default;
};

/// A CGE genome: `outputs` neuron trees in prefix order.
struct Genome {
  int inputs = 0;   ///< network inputs (without the bias)
  int outputs = 0;  ///< network outputs: the top-level neurons, in order
  int next_id = 0;  ///< identifier the next new neuron gets (above every id used)
  std::vector<Gene> genes;

  bool operator==(const Genome&) const = default;
};

/// What is wrong with a genome, and at which gene.
struct GenomeProblem {
  std::size_t gene = 0;  ///< index of the offending gene (genes.size() when genes are missing)
  std::string message;
};

/// Checks every rule of a valid genome: complete (exactly `outputs`
/// top-level neuron trees, every neuron has its arity >= 1 inputs), closed
/// (input indices in range, unique neuron ids below next_id <= kMaxNeuronId, every jumper
/// names an existing neuron), no two identical links into one neuron, every
/// forward jumper's source lies to its right in the genome (it is evaluated
/// first, so forward links form no cycle), finite weights and parameters.
std::optional<GenomeProblem> FindProblem(const Genome& genome);

/// Throws std::logic_error (a broken invariant) when the genome is invalid;
/// `operation` names what produced it.
void RequireValid(const Genome& genome, const char* operation);

/// Index one past the end of the subtree starting at gene `index`.
std::size_t SubtreeEnd(const Genome& genome, std::size_t index);

/// Index of the neuron that gene `index` is an input of; -1 for top-level neurons.
std::vector<int> ParentIndices(const Genome& genome);

/// Number of neuron genes.
std::size_t NeuronCount(const Genome& genome);

/// The identifier of a link gene inside its neuron, for alignment: equal
/// keys under the same neuron denote the same link.
std::uint64_t LinkKey(const Gene& gene);

/// The name of a gene kind in the text format ("neuron", "input", ...).
const char* GeneKindName(GeneKind kind);

}  // namespace evorof
