#pragma once
// NEAT-like crossover of CGE genomes, aligned by gene identifiers.

#include "evorof/common/rng.h"
#include "evorof/genome/genome.h"

namespace evorof {

/// A child of `fitter` and `other` (same inputs and outputs). The parents
/// are aligned tree by tree: two neurons match when they have the same id
/// under matching parents, two links when they have the same kind and
/// source (input index, neuron id) into matching neurons. A matching gene
/// takes its weight (and neuron parameters) from either parent with equal
/// chance and the inputs of matching neurons are aligned in turn; the parts
/// only the fitter parent has are kept, and each part only `other` has is
/// added with chance `other_disjoint_probability` (neurons whose id the
/// fitter parent uses elsewhere are left out). Jumpers that end up naming a
/// missing neuron, or forward jumpers whose source is not to their right,
/// are dropped, so the child is valid.
Genome CrossoverGenomes(const Genome& fitter, const Genome& other, Rng& rng,
                        double other_disjoint_probability);

/// Drops jumpers that name no neuron of `genome` and forward jumpers whose
/// source is not to their right; a neuron left without inputs gets a
/// zero-weight bias. Returns the number of genes dropped.
int DropDanglingJumpers(Genome& genome);

}  // namespace evorof
