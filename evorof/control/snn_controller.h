#pragma once
// The `snn` controller: a CGE genome evaluated as a spiking network
// (Izhikevich or leaky integrate-and-fire neurons; evorof/network/spiking_network.h).

#include <memory>
#include <string>

#include "evorof/control/cge_controller.h"
#include "evorof/genome/mutation.h"
#include "evorof/network/spiking_network.h"

namespace evorof {

class SnnController : public CgeController {
 public:
  /// Reads the snn keys of [controller] (docs/controllers.md).
  SnnController(ConfigSection& config, const ControllerShape& shape);
  /// A controller with the given settings and a minimal zero-weight genome;
  /// `neuron` holds the parameters new neurons start with.
  SnnController(const CgeOptions& options, const ControllerShape& shape,
                const SpikingOptions& spiking, const std::array<double, kNeuronParameters>& neuron,
                const ParameterMutationOptions& parameters);
  /// Restores a controller from its genome text (mutation settings take their defaults).
  static std::unique_ptr<SnnController> Load(const std::string& text, const std::string& source);

  std::string type() const override { return "snn"; }
  std::unique_ptr<Evolvable> Clone() const override;
  /// A brain running a copy of the compiled spiking network (reset); it probes
  /// the spikes of each neuron per step ("spikes.n<id>"). The network's own
  /// step_ms, not the environment's tick, sets the simulated time per step.
  std::unique_ptr<Brain> MakeBrain() const override;
  std::string Serialize() const override;

  const SpikingNetwork& network() const { return network_; }
  const SpikingOptions& spiking_options() const { return spiking_; }

  /// The ranges and Gaussian sigmas of neuron-parameter mutation for `model`,
  /// sigmas times `sigma_scale`.
  static ParameterMutationOptions ParameterRanges(NeuronModel model, double probability,
                                                  double sigma_scale);

 protected:
  void Rebuild(bool structure) override;
  std::array<double, kNeuronParameters> NewNeuronParameters() const override { return neuron_; }
  void MutateParameters(Rng& rng) override;

 private:
  SpikingOptions spiking_;
  std::array<double, kNeuronParameters> neuron_{};
  ParameterMutationOptions parameters_;
  double parameter_probability_ = 0.1;  ///< [controller] parameter_mutation_probability
  double parameter_sigma_scale_ = 1.0;  ///< [controller] parameter_sigma_scale
  SpikingNetwork network_;
};

}  // namespace evorof
