#pragma once
// Direct evaluation of a CGE genome as a rate network: a stack machine.
//
// The genome is read from right to left. An input, bias or jumper gene
// pushes its weighted value; a neuron gene pops its `arity` values, applies
// its activation to their sum, records its output and pushes the output
// times its own weight (the weight of its link to its parent). Because a
// forward jumper's source lies to its right, the source's output of the
// current step is known when the jumper is reached; a recurrent jumper reads
// the source's output of the previous step. Build() resolves neuron ids to
// slots once per genome change, so Step() neither searches nor allocates.

#include <cstdint>
#include <span>
#include <vector>

#include "evorof/genome/genome.h"
#include "evorof/network/activation.h"

namespace evorof {

class RateNetwork {
 public:
  /// Compiles `genome` (which must be valid) with the activation of hidden
  /// and of output (top-level) neurons. The state is reset.
  void Build(const Genome& genome, Activation hidden, Activation output);
  /// Re-reads the weights of `genome`, which has the structure last built.
  void UpdateWeights(const Genome& genome);
  /// All neuron outputs of the previous step to zero.
  void Reset();
  /// One step: `inputs` (genome.inputs values) to `outputs` (genome.outputs values).
  void Step(std::span<const double> inputs, std::span<double> outputs);

  std::size_t neurons() const { return current_.size(); }
  int inputs() const { return inputs_; }
  int outputs() const { return static_cast<int>(output_slots_.size()); }

 private:
  enum class Op : std::uint8_t { kInput, kBias, kForward, kRecurrent, kHidden, kOutput };
  struct Instruction {
    Op op;
    std::int32_t arg;    // input index or neuron slot
    std::int32_t arity;  // neurons: number of values popped
    double weight;
  };
  std::vector<Instruction> program_;  // the genome reversed
  std::vector<double> stack_;
  std::vector<double> current_;   // outputs of this step, by slot
  std::vector<double> previous_;  // outputs of the previous step, by slot
  std::vector<std::int32_t> output_slots_;
  Activation hidden_;
  Activation output_;
  int inputs_ = 0;
};

}  // namespace evorof
