#pragma once
// What the CGE-based controllers (ann, snn) share: the genome, its
// initialisation, mutation and crossover, and the [controller] keys for them.

#include <array>
#include <memory>
#include <string>

#include "evorof/control/evolvable.h"
#include "evorof/genome/genome.h"
#include "evorof/genome/mutation.h"

namespace evorof {

/// Evolution settings of a CGE controller, read from [controller].
struct CgeOptions {
  bool hidden = true;                      ///< hidden neurons allowed (false: a perceptron)
  bool recurrent = false;                  ///< recurrent jumpers allowed
  std::string initialization = "minimal";  ///< "minimal", "hidden-layer" or "eant"
  int hidden_layer_size = 2;               ///< hidden-layer: number of hidden neurons
  bool hidden_layer_direct = false;        ///< hidden-layer: outputs also linked to the inputs
  int eant_mutations = 3;                  ///< eant: structural mutations of the minimal genome
  WeightMutationOptions weights;
  StructuralMutationOptions structure;
  double crossover_other_disjoint = 0.0;  ///< chance a part only the less fit parent has is kept
};

/// Reads the keys of CgeOptions from `config` (see docs/controllers.md).
CgeOptions ReadCgeOptions(ConfigSection& config);

/// A controller whose genome is a CGE genome.
class CgeController : public Evolvable {
 public:
  void Initialize(Rng& rng) override;
  void Mutate(Rng& rng, bool structural) override;
  std::unique_ptr<Evolvable> Crossover(const Evolvable& other, Rng& rng) const override;
  std::size_t size() const override { return genome_.genes.size(); }
  ControllerShape shape() const override { return {genome_.inputs, genome_.outputs}; }

  const Genome& genome() const { return genome_; }
  /// Replaces the genome (which must be valid and of the same shape) and rebuilds the network.
  void SetGenome(Genome genome);
  const CgeOptions& options() const { return options_; }

 protected:
  CgeController(const CgeOptions& options, const ControllerShape& shape);
  /// Recompiles the network after the genome changed; `structure` is false
  /// when only weights or neuron parameters changed.
  virtual void Rebuild(bool structure) = 0;
  /// Neuron parameters a new neuron starts with.
  virtual std::array<double, kNeuronParameters> NewNeuronParameters() const { return {}; }
  /// Parametric mutation beyond the weights (neuron parameters).
  virtual void MutateParameters(Rng&) {}

  Genome genome_;
  CgeOptions options_;
};

}  // namespace evorof
