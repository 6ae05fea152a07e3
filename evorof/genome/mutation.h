#pragma once
// Mutation operators on CGE genomes. Each leaves a valid genome valid.

#include <array>
#include <vector>

#include "evorof/common/rng.h"
#include "evorof/genome/genome.h"

namespace evorof {

/// Parametric mutation of link weights. The one place their defaults are declared
/// (docs/controllers.md, docs/configuration.md "Defaults").
struct WeightMutationOptions {
  double probability = 0.9;          ///< per gene: chance its weight is changed
  double sigma = 3.0;                ///< standard deviation of the Gaussian perturbation
  double replace_probability = 0.1;  ///< of a changed weight: drawn anew from the initial range
  double initial_range = 1.0;        ///< new weights uniform in [-initial_range, initial_range)
  double limit = 8.0;                ///< weights are clamped to [-limit, limit]
};

/// Structural mutation: each operator is applied with its probability per call. The one
/// place their defaults are declared; CgeController zeroes the operators its options forbid
/// (recurrent jumpers without recurrent = true, subgenomes without hidden = true).
struct StructuralMutationOptions {
  double add_forward_probability = 0.3;    ///< add a forward jumper
  double add_recurrent_probability = 0.2;  ///< add a recurrent jumper (only with recurrent = true)
  double add_subgenome_probability = 0.2;  ///< add a neuron with some inputs
  double remove_gene_probability = 0.0;    ///< remove one link or hidden subtree
  double subgenome_input_fraction = 1.0;   ///< chance each input feeds a new neuron (at least one)
  bool recurrent_self = true;              ///< recurrent jumpers may loop a neuron onto itself
};

/// Gaussian perturbation (or replacement) of weights; the weights of the
/// top-level output neurons, which are unused, stay as they are.
void MutateWeights(Genome& genome, Rng& rng, const WeightMutationOptions& options);

/// Adds a forward jumper (weight 0) into a random neuron from a neuron to its
/// right that is not yet linked into it. False when no such pair exists.
bool AddForwardJumper(Genome& genome, Rng& rng);
/// Adds a recurrent jumper (weight 0) into a random neuron from any neuron
/// not yet linked into it recurrently. False when none is left.
bool AddRecurrentJumper(Genome& genome, Rng& rng, bool allow_self);
/// Inserts a new hidden neuron as an input of a random neuron: the link to
/// its parent has weight 0 (so the network's behaviour does not change),
/// its own inputs (a random subset of the network inputs, each with chance
/// `input_fraction`, at least one, and the bias) get weights uniform in
/// [-initial_range, initial_range).
/// The new neuron carries `params` (spiking neuron parameters).
bool AddSubgenome(Genome& genome, Rng& rng, double input_fraction, double initial_range,
                  const std::array<double, kNeuronParameters>& params = {});
/// Removes one random link gene or hidden neuron subtree from a neuron that
/// keeps at least one input; jumpers naming removed neurons go too.
/// False when nothing can be removed.
bool RemoveGene(Genome& genome, Rng& rng);

/// Applies each structural operator with its probability; the number applied.
int MutateStructure(Genome& genome, Rng& rng, const StructuralMutationOptions& options,
                    double initial_range, const std::array<double, kNeuronParameters>& params = {});

/// Parametric mutation of neuron parameters: each neuron's parameter p is,
/// with chance `probability`, perturbed by N(0, sigma[p]) and clamped to
/// [min[p], max[p]].
struct ParameterMutationOptions {
  double probability = 0.0;
  double sigma[kNeuronParameters] = {0, 0, 0, 0};
  double min[kNeuronParameters] = {0, 0, 0, 0};
  double max[kNeuronParameters] = {0, 0, 0, 0};
};
void MutateNeuronParameters(Genome& genome, Rng& rng, const ParameterMutationOptions& options);

}  // namespace evorof
