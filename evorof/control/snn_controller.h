#pragma once
// The `snn` controller: a CGE genome evaluated as a spiking network
// (Izhikevich or leaky integrate-and-fire neurons; evorof/network/spiking_network.h).

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "evorof/control/cge_controller.h"
#include "evorof/genome/mutation.h"
#include "evorof/network/spiking_network.h"

namespace evorof {

/// The keys of an `snn` [controller] besides the CGE ones, declared once
/// (evorof/common/options.h): the [controller] reader, the settings a saved
/// genome carries and the docs table (docs/controllers.md) come from Fields.
/// The simulation numbers are SpikingOptions' own members and defaults.
struct SnnOptions {
  std::string model = "izhikevich";
  std::string preset = "RS";  ///< Izhikevich parameters of new neurons
  // LIF parameters of new neurons
  double lif_tau_ms = 10.0;
  double lif_threshold_mv = -50.0;
  double lif_reset_mv = -65.0;
  double lif_refractory_ms = 2.0;
  std::string input_encoding = "current";
  std::string output_decoding = "rate";
  SpikingOptions network;  ///< model, encoding and decoding are set from the words above
  double parameter_mutation_probability = 0.1;
  double parameter_sigma_scale = 1.0;

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Choice("model", model, {"izhikevich", "lif"}, "neuron model");
    v.Choice("preset", preset, {"RS", "IB", "CH", "FS", "LTS", "TC", "RZ"},
             "Izhikevich parameters (a, b, c, d) of new neurons");
    v.Number("lif_tau_ms", lif_tau_ms, 0.1, 1000.0,
             "LIF membrane time constant τ_m of new neurons, ms");
    v.Number("lif_threshold_mv", lif_threshold_mv, -200.0, 200.0,
             "LIF threshold V_th of new neurons, mV; above `lif_reset_mv`");
    v.Number("lif_reset_mv", lif_reset_mv, -200.0, 200.0,
             "LIF reset potential V_reset of new neurons, mV");
    v.Number("lif_refractory_ms", lif_refractory_ms, 0.0, 1000.0,
             "LIF refractory period t_ref of new neurons, ms");
    v.Number("lif_rest_mv", network.lif_rest_mv, -200.0, 200.0,
             "LIF resting potential E_L (all neurons), mV");
    v.Number("lif_resistance", network.lif_resistance, 1e-6, 1e6,
             "LIF membrane resistance R, mV per current unit");
    v.Number("dt_ms", network.dt_ms, 0.001, 10.0, "integration step, ms");
    v.Number("step_ms", network.step_ms, 0.001, 100000.0,
             "simulated time per control step, ms; a whole multiple of `dt_ms`");
    v.Choice("input_encoding", input_encoding, {"current", "rate"}, "how inputs enter (below)");
    v.Number("input_current", network.input_current, -1e6, 1e6,
             "current per unit input and unit weight (and of the bias)");
    v.Number("input_rate_max_hz", network.input_rate_max_hz, 0.0, 1e5,
             "rate coding: spike rate of an input of 1, Hz");
    v.Number("synapse_kick_mv", network.synapse_kick_mv, -1e4, 1e4,
             "membrane jump per incoming spike and unit weight, mV");
    v.Choice("output_decoding", output_decoding, {"rate", "membrane"},
             "how outputs are read (below)");
    v.Integer("rate_window_steps", network.rate_window_steps, 1, 10000,
              "rate decoding: control steps the spikes are counted over");
    v.Number("output_rate_max_hz", network.output_rate_max_hz, 1e-3, 1e6,
             "rate decoding: the firing rate that gives output 1, Hz");
    v.Number("membrane_tau_ms", network.membrane_tau_ms, 1e-3, 1e6,
             "membrane decoding: low-pass time constant, ms");
    v.Number("membrane_min_mv", network.membrane_min_mv, -1000.0, 1000.0,
             "membrane decoding: potential that gives output 0, mV");
    v.Number("membrane_max_mv", network.membrane_max_mv, -1000.0, 1000.0,
             "membrane decoding: potential that gives output 1, mV; above `membrane_min_mv`");
    v.Number("parameter_mutation_probability", parameter_mutation_probability, 0.0, 1.0,
             "per neuron parameter and mutation: chance it is perturbed");
    v.Number("parameter_sigma_scale", parameter_sigma_scale, 0.0, 1000.0,
             "factor on the parameter sigmas below");
  }

  /// Sets the network's model, encoding and decoding from the words and checks
  /// the rules between keys; `fail(key, message)` reports a broken one.
  void Resolve(const std::function<void(const std::string&, const std::string&)>& fail);
  /// The parameters new neurons start with (the preset, or the lif_* keys).
  std::array<double, kNeuronParameters> NewNeuron() const;
  /// The ranges and sigmas of neuron-parameter mutation.
  ParameterMutationOptions ParameterMutation() const;
};

class SnnController : public CgeController {
 public:
  /// Reads the snn keys of [controller] (docs/controllers.md).
  SnnController(ConfigSection& config, const ControllerShape& shape);
  /// A controller with the given (resolved) settings and a minimal zero-weight genome.
  SnnController(const CgeOptions& options, const ControllerShape& shape, const SnnOptions& snn);
  /// Restores a controller from its genome text, with the settings it was evolved with.
  static std::unique_ptr<SnnController> Load(const std::string& text, const std::string& source);

  std::string type() const override { return "snn"; }
  std::unique_ptr<Evolvable> Clone() const override;
  /// A brain running a copy of the compiled spiking network (reset); it probes
  /// the spikes of each neuron per step ("spikes.n<id>"). The network's own
  /// step_ms, not the environment's tick, sets the simulated time per step.
  std::unique_ptr<Brain> MakeBrain() const override;
  std::string Serialize() const override;

  const SpikingNetwork& network() const { return network_; }
  const SpikingOptions& spiking_options() const { return snn_.network; }

  /// The ranges and Gaussian sigmas of neuron-parameter mutation for `model`,
  /// sigmas times `sigma_scale`.
  static ParameterMutationOptions ParameterRanges(NeuronModel model, double probability,
                                                  double sigma_scale);

 protected:
  void Rebuild(bool structure) override;
  std::array<double, kNeuronParameters> NewNeuronParameters() const override { return neuron_; }
  void MutateParameters(Rng& rng) override;

 private:
  SnnOptions snn_;
  std::array<double, kNeuronParameters> neuron_{};
  ParameterMutationOptions parameters_;
  SpikingNetwork network_;
};

}  // namespace evorof
