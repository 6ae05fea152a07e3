#include "evorof/network/rate_network.h"

#include <algorithm>
#include <stdexcept>

namespace evorof {

void RateNetwork::Build(const Genome& genome, Activation hidden, Activation output) {
  hidden_ = hidden;
  output_ = output;
  inputs_ = genome.inputs;
  const std::vector<Gene>& genes = genome.genes;
  // neuron ids to slots (left-to-right order)
  std::vector<std::int32_t> slot_of(static_cast<std::size_t>(genome.next_id), -1);
  std::int32_t slots = 0;
  for (const Gene& g : genes)
    if (g.kind == GeneKind::kNeuron) slot_of[static_cast<std::size_t>(g.ref)] = slots++;
  // top-level neurons: walk the trees
  output_slots_.clear();
  for (std::size_t i = 0; i < genes.size(); i = SubtreeEnd(genome, i))
    output_slots_.push_back(slot_of[static_cast<std::size_t>(genes[i].ref)]);

  program_.clear();
  program_.reserve(genes.size());
  std::size_t depth = 0, max_depth = 0;
  std::size_t next_top = 0;  // index of the next top-level gene, scanning left to right
  std::vector<bool> top(genes.size(), false);
  while (next_top < genes.size()) {
    top[next_top] = true;
    next_top = SubtreeEnd(genome, next_top);
  }
  for (std::size_t k = genes.size(); k-- > 0;) {
    const Gene& g = genes[k];
    Instruction in{Op::kBias, 0, 0, g.weight};
    switch (g.kind) {
      case GeneKind::kInput:
        in.op = Op::kInput;
        in.arg = g.ref;
        break;
      case GeneKind::kBias:
        in.op = Op::kBias;
        break;
      case GeneKind::kForward:
        in.op = Op::kForward;
        in.arg = slot_of[static_cast<std::size_t>(g.ref)];
        break;
      case GeneKind::kRecurrent:
        in.op = Op::kRecurrent;
        in.arg = slot_of[static_cast<std::size_t>(g.ref)];
        break;
      case GeneKind::kNeuron:
        in.op = top[k] ? Op::kOutput : Op::kHidden;
        in.arg = slot_of[static_cast<std::size_t>(g.ref)];
        in.arity = g.arity;
        depth -= static_cast<std::size_t>(g.arity);
        break;
    }
    ++depth;
    max_depth = std::max(max_depth, depth);
    program_.push_back(in);
  }
  stack_.assign(max_depth + 1, 0.0);
  current_.assign(static_cast<std::size_t>(slots), 0.0);
  previous_.assign(static_cast<std::size_t>(slots), 0.0);
}

void RateNetwork::UpdateWeights(const Genome& genome) {
  if (genome.genes.size() != program_.size())
    throw std::logic_error("RateNetwork::UpdateWeights: the structure changed");
  for (std::size_t k = 0; k < program_.size(); ++k)
    program_[k].weight = genome.genes[program_.size() - 1 - k].weight;
}

void RateNetwork::Reset() {
  std::fill(current_.begin(), current_.end(), 0.0);
  std::fill(previous_.begin(), previous_.end(), 0.0);
}

void RateNetwork::Step(std::span<const double> inputs, std::span<double> outputs) {
  if (inputs.size() != static_cast<std::size_t>(inputs_) || outputs.size() != output_slots_.size())
    throw std::invalid_argument("RateNetwork::Step: wrong number of inputs or outputs");
  current_.swap(previous_);
  double* stack = stack_.data();
  double* current = current_.data();
  const double* previous = previous_.data();
  std::size_t sp = 0;
  for (const Instruction& in : program_) {
    switch (in.op) {
      case Op::kInput:
        stack[sp++] = inputs[static_cast<std::size_t>(in.arg)] * in.weight;
        break;
      case Op::kBias:
        stack[sp++] = in.weight;
        break;
      case Op::kForward:
        stack[sp++] = current[in.arg] * in.weight;
        break;
      case Op::kRecurrent:
        stack[sp++] = previous[in.arg] * in.weight;
        break;
      case Op::kHidden:
      case Op::kOutput: {
        double sum = 0.0;
        for (std::int32_t a = 0; a < in.arity; ++a) sum += stack[--sp];
        const double out = in.op == Op::kHidden ? hidden_(sum) : output_(sum);
        current[in.arg] = out;
        stack[sp++] = out * in.weight;
        break;
      }
    }
  }
  for (std::size_t o = 0; o < output_slots_.size(); ++o) outputs[o] = current[output_slots_[o]];
}

}  // namespace evorof
