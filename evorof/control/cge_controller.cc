#include "evorof/control/cge_controller.h"

#include <stdexcept>

#include "evorof/common/error.h"
#include "evorof/genome/crossover.h"
#include "evorof/genome/initialization.h"

namespace evorof {

CgeOptions ReadCgeOptions(ConfigSection& config) {
  CgeOptions o;
  o.hidden = config.Boolean("hidden", o.hidden);
  o.recurrent = config.Boolean("recurrent", o.recurrent);
  o.initialization =
      config.String("initialization", o.initialization, {"minimal", "hidden-layer", "eant"});
  o.hidden_layer_size =
      static_cast<int>(config.Integer("hidden_layer_size", o.hidden_layer_size, 1, 10000));
  o.hidden_layer_direct = config.Boolean("hidden_layer_direct", o.hidden_layer_direct);
  o.eant_mutations = static_cast<int>(config.Integer("eant_mutations", o.eant_mutations, 0, 1000));
  if (o.initialization == "hidden-layer" && !o.hidden)
    throw Error(SourceLocation{config.file(), 0, config.path() + ".initialization"},
                "'hidden-layer' needs hidden = true");

  WeightMutationOptions& w = o.weights;
  w.initial_range = config.Number("initial_weight_range", w.initial_range, 0.0, 1000.0);
  w.limit = config.Number("weight_limit", w.limit, 0.001, 1e6);
  w.probability = config.Number("weight_mutation_probability", w.probability, 0.0, 1.0);
  w.sigma = config.Number("weight_sigma", w.sigma, 0.0, 1000.0);
  w.replace_probability =
      config.Number("weight_replace_probability", w.replace_probability, 0.0, 1.0);

  StructuralMutationOptions& s = o.structure;
  s.add_forward_probability =
      config.Number("add_forward_jumper_probability", s.add_forward_probability, 0.0, 1.0);
  s.add_recurrent_probability =
      config.Number("add_recurrent_jumper_probability", s.add_recurrent_probability, 0.0, 1.0);
  s.add_subgenome_probability =
      config.Number("add_subgenome_probability", s.add_subgenome_probability, 0.0, 1.0);
  s.remove_gene_probability =
      config.Number("remove_gene_probability", s.remove_gene_probability, 0.0, 1.0);
  s.subgenome_input_fraction =
      config.Number("subgenome_input_fraction", s.subgenome_input_fraction, 0.0, 1.0);
  s.recurrent_self = config.Boolean("recurrent_self", s.recurrent_self);
  if (!o.recurrent) s.add_recurrent_probability = 0.0;
  if (!o.hidden) s.add_subgenome_probability = 0.0;
  o.crossover_other_disjoint =
      config.Number("crossover_other_disjoint", o.crossover_other_disjoint, 0.0, 1.0);
  return o;
}

CgeController::CgeController(const CgeOptions& options, const ControllerShape& shape)
    : options_(options) {
  // operators the options forbid never run, whatever their probabilities
  if (!options_.recurrent) options_.structure.add_recurrent_probability = 0.0;
  if (!options_.hidden) options_.structure.add_subgenome_probability = 0.0;
  if (shape.inputs < 0 || shape.outputs < 1)
    throw std::invalid_argument("CgeController: a controller needs inputs >= 0 and outputs >= 1");
  // until Initialize: the minimal structure with zero weights
  Rng zero(0);
  genome_ = MinimalGenome(shape.inputs, shape.outputs, zero, 0.0);
}

void CgeController::Initialize(Rng& rng) {
  const std::array<double, kNeuronParameters> params = NewNeuronParameters();
  const double range = options_.weights.initial_range;
  const int inputs = genome_.inputs, outputs = genome_.outputs;
  if (options_.initialization == "hidden-layer") {
    genome_ = HiddenLayerGenome(inputs, outputs, options_.hidden_layer_size,
                                options_.hidden_layer_direct, rng, range, params);
  } else if (options_.initialization == "eant") {
    genome_ = EantGenome(inputs, outputs, options_.eant_mutations, rng, range, options_.structure,
                         params);
  } else {
    genome_ = MinimalGenome(inputs, outputs, rng, range, params);
  }
  RequireValid(genome_, "initialization");
  Rebuild(true);
}

void CgeController::Mutate(Rng& rng, bool structural) {
  MutateWeights(genome_, rng, options_.weights);
  MutateParameters(rng);
  int changed = 0;
  if (structural)
    changed = MutateStructure(genome_, rng, options_.structure, options_.weights.initial_range,
                              NewNeuronParameters());
  RequireValid(genome_, "mutation");
  Rebuild(changed > 0);
}

std::unique_ptr<Evolvable> CgeController::Crossover(const Evolvable& other, Rng& rng) const {
  const auto* mate = dynamic_cast<const CgeController*>(&other);
  if (!mate || mate->type() != type())
    throw std::invalid_argument("Crossover: parents of different controller types");
  Genome child = CrossoverGenomes(genome_, mate->genome_, rng, options_.crossover_other_disjoint);
  RequireValid(child, "crossover");
  std::unique_ptr<Evolvable> result = Clone();
  static_cast<CgeController&>(*result).SetGenome(std::move(child));
  return result;
}

void CgeController::SetGenome(Genome genome) {
  if (genome.inputs != genome_.inputs || genome.outputs != genome_.outputs)
    throw std::invalid_argument("SetGenome: genome of another shape");
  RequireValid(genome, "SetGenome");
  genome_ = std::move(genome);
  Rebuild(true);
}

}  // namespace evorof
