#pragma once
// Direct evaluation of a CGE genome as a spiking network (third generation).
//
// Same structure as the rate network (evorof/network/rate_network.h): per
// integration step the genome is read right to left by a stack machine.
// Every link carries two kinds of input: a constant current (inputs under
// current coding, the bias) and spikes. A spike through a link of weight w
// moves the target's membrane by w * synapse_kick_mv (a delta synapse); a
// current-coded input x through a link of weight w adds w * x *
// input_current to the target's input current. A forward jumper or a
// neuron's subtree delivers the spike of the same integration step (its
// source is integrated first), a recurrent jumper that of the previous step.
//
// Neuron models: Izhikevich (2003), parameters (a, b, c, d) in the neuron
// gene, v' = 0.04 v^2 + 5 v + 140 - u + I, u' = a (b v - u), spike at
// v >= 30 mV: v <- c, u <- u + d; and leaky integrate-and-fire, parameters
// (tau_m ms, V_th mV, V_reset mV, t_ref ms), tau_m V' = -(V - E_L) + R I,
// spike at V >= V_th: V <- V_reset, held for t_ref (integration resumes in
// the step that starts t_ref after the spike's time; spikes arriving
// meanwhile are lost). Both by forward Euler with step dt_ms, in ms and mV,
// in the order of operations of Brian2's generated code.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "evorof/genome/genome.h"

namespace evorof {

enum class NeuronModel : std::uint8_t { kIzhikevich, kLif };
enum class InputEncoding : std::uint8_t {
  kCurrent,  ///< input x adds the current w * x * input_current
  kRate,     ///< input x in [0, 1] is a regular spike train of x * input_rate_max_hz
};
enum class OutputDecoding : std::uint8_t {
  kRate,      ///< firing rate over the last rate_window_steps control steps / output_rate_max_hz
  kMembrane,  ///< low-pass filtered membrane, (v_f - membrane_min_mv) / (max - min)
};

/// Izhikevich (2003) parameters (a, b, c, d) of a named preset: RS, IB, CH,
/// FS, LTS, TC, RZ. False when the name is unknown.
bool IzhikevichPreset(const std::string& name, std::array<double, kNeuronParameters>& params);

/// How a spiking network is simulated, encoded and decoded (units in the names).
struct SpikingOptions {
  NeuronModel model = NeuronModel::kIzhikevich;
  double dt_ms = 0.5;     ///< integration step
  double step_ms = 20.0;  ///< simulated time per control step (a multiple of dt_ms)
  InputEncoding input_encoding = InputEncoding::kCurrent;
  double input_current = 10.0;       ///< current per unit input and weight (model units)
  double input_rate_max_hz = 200.0;  ///< rate coding: spike rate of input 1
  double synapse_kick_mv = 10.0;     ///< membrane jump per spike and unit weight
  OutputDecoding output_decoding = OutputDecoding::kRate;
  int rate_window_steps = 1;          ///< rate decoding: control steps counted
  double output_rate_max_hz = 100.0;  ///< rate decoding: the rate that gives output 1
  double membrane_tau_ms = 20.0;      ///< membrane decoding: low-pass time constant
  double membrane_min_mv = -80.0;     ///< membrane decoding: potential of output 0
  double membrane_max_mv = 30.0;      ///< membrane decoding: potential of output 1
  double lif_rest_mv = -65.0;         ///< LIF: resting potential E_L
  double lif_resistance = 1.0;        ///< LIF: membrane resistance R (mV per current unit)

  /// Number of integration steps per control step.
  int substeps() const;
};

/// One recorded spike.
struct Spike {
  double time_ms;     ///< the start of the integration step in which it fired
  std::int32_t slot;  ///< neuron slot (neurons in genome order)
};

class SpikingNetwork {
 public:
  /// Compiles `genome` (valid; neuron parameters per `options.model`). State is reset.
  void Build(const Genome& genome, const SpikingOptions& options);
  /// Rest state: v = c, u = b c (Izhikevich) or V = E_L (LIF); time 0.
  void Reset();
  /// One control step of options.step_ms: `inputs` to `outputs`.
  void Step(std::span<const double> inputs, std::span<double> outputs);

  /// Records every spike from now on into spikes() (off by default).
  void RecordSpikes(bool on) { record_ = on; }
  const std::vector<Spike>& spikes() const { return spikes_; }
  /// The neuron id of each slot (slots number the neurons in genome order).
  const std::vector<std::int32_t>& neuron_ids() const { return ids_; }
  /// Spikes of each neuron slot in the last control step.
  const std::vector<std::int32_t>& last_spike_counts() const { return counts_; }
  /// Membrane potential (mV) of a neuron slot.
  double membrane(std::size_t slot) const { return v_[slot]; }
  std::size_t neurons() const { return v_.size(); }
  const SpikingOptions& options() const { return options_; }
  /// Simulated time since Reset, in ms.
  double time_ms() const { return static_cast<double>(tick_) * options_.dt_ms; }

 private:
  // The genome read right to left, in two parts. The constant currents (the bias,
  // current-coded inputs) do not change within a control step: each neuron's sum is
  // taken once per step, in the order the stack machine would add them. What
  // changes every integration step -- spikes -- runs as a stack machine of kicks.
  // Leaving out the zeros the other part would add keeps every sum exact.
  enum class Op : std::uint8_t { kInputSpike, kForward, kRecurrent, kNeuron };
  struct Instruction {
    Op op;
    std::int32_t arg;    // input index or neuron slot
    std::int32_t arity;  // kNeuron: the spiking links it pops
    double weight;       // scaled: kick per spike
  };
  struct CurrentTerm {
    std::int32_t input;  // input index, -1: the bias
    double weight;       // scaled: current per unit input
  };
  bool Integrate(std::size_t slot, double current, double kick);

  SpikingOptions options_;
  int inputs_ = 0;
  int substeps_ = 1;
  std::vector<Instruction> program_;        // the spikes, right to left
  std::vector<double> stack_;               // kicks, mV
  std::vector<CurrentTerm> current_terms_;  // per neuron slot, in the order they add up
  std::vector<std::size_t> current_begin_;  // slot's terms: [begin[slot], begin[slot + 1])
  std::vector<double> current_;             // per neuron slot, this control step
  // per neuron slot
  std::vector<std::array<double, kNeuronParameters>> params_;
  std::vector<std::int32_t> ids_;
  std::vector<double> v_, u_, filtered_;
  std::vector<double> refractory_;  // LIF: integration steps still to rest
  std::vector<std::uint8_t> fired_, fired_previous_;
  std::vector<std::int32_t> counts_;
  // per input (rate coding)
  std::vector<double> phase_;
  std::vector<std::uint8_t> input_spike_;
  // outputs
  std::vector<std::int32_t> output_slots_;
  std::vector<std::int32_t> window_;  // rate_window_steps x outputs spike counts
  int window_at_ = 0;
  std::int64_t tick_ = 0;
  bool record_ = false;
  std::vector<Spike> spikes_;
};

}  // namespace evorof
