#pragma once
// Single spiking neurons under constant current, simulated by SpikingNetwork.

#include <string>
#include <vector>

#include "evorof/genome/text_format.h"
#include "evorof/network/spiking_network.h"

namespace evorof::testing {

/// Spike times (ms) of one Izhikevich neuron with `params` under the constant
/// current `current` for `duration_ms`, integrated with step `dt_ms`, started
/// at rest (v = c, u = b c). The current enters through the bias gene.
inline std::vector<double> IzhikevichSpikeTimes(const std::array<double, 4>& params, double current,
                                                double dt_ms, double duration_ms = 1000.0) {
  Genome g;
  g.inputs = 0;
  g.outputs = 1;
  g.next_id = 1;
  Gene neuron;
  neuron.kind = GeneKind::kNeuron;
  neuron.arity = 1;
  neuron.params = params;
  Gene bias;
  bias.kind = GeneKind::kBias;
  bias.weight = 1.0;
  g.genes = {neuron, bias};
  SpikingOptions o;
  o.dt_ms = dt_ms;
  o.step_ms = 10.0;
  o.input_current = current;
  SpikingNetwork net;
  net.Build(g, o);
  net.RecordSpikes(true);
  std::vector<double> out(1);
  const int steps = static_cast<int>(duration_ms / o.step_ms + 0.5);
  for (int s = 0; s < steps; ++s) net.Step({}, out);
  std::vector<double> times;
  for (const Spike& spike : net.spikes()) times.push_back(spike.time_ms);
  return times;
}

}  // namespace evorof::testing
