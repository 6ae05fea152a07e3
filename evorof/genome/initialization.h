#pragma once
// Initial genomes: minimal, hidden-layer, eant.

#include <array>

#include "evorof/common/rng.h"
#include "evorof/genome/genome.h"
#include "evorof/genome/mutation.h"

namespace evorof {

/// Every output neuron (ids 0 .. outputs-1) linked to every input and to the
/// bias, weights uniform in [-initial_range, initial_range); no hidden neuron.
Genome MinimalGenome(int inputs, int outputs, Rng& rng, double initial_range,
                     const std::array<double, kNeuronParameters>& params = {});

/// One hidden layer of `hidden` neurons, each linked to every input and the
/// bias; every output linked to every hidden neuron and to the bias (and,
/// when `direct` is set, also to every input). The hidden neurons are
/// inputs of the last output neuron; the other outputs reach them through
/// forward jumpers.
Genome HiddenLayerGenome(int inputs, int outputs, int hidden, bool direct, Rng& rng,
                         double initial_range,
                         const std::array<double, kNeuronParameters>& params = {});

/// A minimal genome followed by `mutations` random structural mutations
/// (each one operator, chosen uniformly among those with a non-zero
/// probability in `options`), for a diverse initial population; the links
/// they add get weights uniform in [-initial_range, initial_range).
Genome EantGenome(int inputs, int outputs, int mutations, Rng& rng, double initial_range,
                  const StructuralMutationOptions& options,
                  const std::array<double, kNeuronParameters>& params = {});

}  // namespace evorof
