#pragma once
// Single spiking neurons under constant current, simulated by SpikingNetwork.

#include <string>
#include <vector>

#include "evorof/genome/text_format.h"
#include "evorof/network/spiking_network.h"

namespace evorof::testing {

/// Spike times (ms) of one neuron of `model` with `params` under the constant
/// current `current` for `duration_ms`, integrated with step `dt_ms`, started
/// at rest. The current enters through the bias gene. `membrane_end`, when
/// given, receives the membrane potential at the end.
inline std::vector<double> SpikeTimes(NeuronModel model, const std::array<double, 4>& params,
                                      double current, double dt_ms, double duration_ms,
                                      double* membrane_end = nullptr) {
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
  o.model = model;
  o.dt_ms = dt_ms;
  o.step_ms = 10.0;
  o.input_current = current;
  SpikingNetwork net;
  net.Build(g, o);
  net.RecordSpikes(true);
  std::vector<double> out(1);
  const int steps = static_cast<int>(duration_ms / o.step_ms + 0.5);
  for (int s = 0; s < steps; ++s) net.Step({}, out);
  if (membrane_end) *membrane_end = net.membrane(0);
  std::vector<double> times;
  for (const Spike& spike : net.spikes()) times.push_back(spike.time_ms);
  return times;
}

inline std::vector<double> IzhikevichSpikeTimes(const std::array<double, 4>& params, double current,
                                                double dt_ms, double duration_ms = 1000.0,
                                                double* membrane_end = nullptr) {
  return SpikeTimes(NeuronModel::kIzhikevich, params, current, dt_ms, duration_ms, membrane_end);
}

/// The same for a LIF neuron (E_L -65 mV, R 1; params tau_m, V_th, V_reset, t_ref).
inline std::vector<double> LifSpikeTimes(const std::array<double, 4>& params, double current,
                                         double dt_ms, double duration_ms = 1000.0,
                                         double* membrane_end = nullptr) {
  return SpikeTimes(NeuronModel::kLif, params, current, dt_ms, duration_ms, membrane_end);
}

}  // namespace evorof::testing
