#include "evorof/control/cge_controller.h"

#include <cmath>
#include <stdexcept>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/genome/crossover.h"
#include "evorof/genome/initialization.h"
#include "evorof/genome/text_format.h"

namespace evorof {

namespace {

// the rules across keys; `fail(key, message)` throws
template <class Fail>
void CheckCgeOptions(CgeOptions& o, Fail fail) {
  if (o.initialization == "hidden-layer" && !o.hidden)
    fail("initialization", "'hidden-layer' needs hidden = true");
  // operators the options forbid never run
  if (!o.recurrent) o.structure.add_recurrent_probability = 0.0;
  if (!o.hidden) o.structure.add_subgenome_probability = 0.0;
}

}  // namespace

CgeOptions ReadCgeOptions(ConfigSection& config, const ControllerShape& shape) {
  CgeOptions o;
  o.recurrent = shape.needs_memory;
  ReadFields(o, config);
  CheckCgeOptions(o, [&](const std::string& key, const std::string& message) {
    throw Error(config.Location(key), message);
  });
  return o;
}

CgeOptions SplitCgeSettings(const GenomeText& parsed, std::vector<TextSetting>& own) {
  std::vector<TextSetting> settings;
  for (const GenomeSetting& g : parsed.settings) {
    if (g.values.size() != 1) parsed.Fail(g, "expected one value");
    // written as cge.<key>: the words of gene lines (neuron, recurrent, ...) stay free
    if (g.key.rfind("cge.", 0) == 0)
      settings.push_back({g.key.substr(4), g.values[0], g.line});
    else
      own.push_back({g.key, g.values[0], g.line});
  }
  CgeOptions o;
  FieldsFromText(o, settings, parsed.source);
  CheckCgeOptions(o, [&](const std::string& key, const std::string& message) {
    throw Error(SourceLocation{parsed.source, 0, key}, message);
  });
  return o;
}

std::vector<std::pair<std::string, std::string>> CgeController::CgeSettings() const {
  std::vector<std::pair<std::string, std::string>> settings = FieldsToText(options_);
  for (auto& [key, value] : settings) key = "cge." + key;
  return settings;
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

namespace {

// the genes whose weight is a link's: all but the top-level output neurons (prefix order)
std::vector<std::size_t> LinkGenes(const Genome& genome) {
  std::vector<std::size_t> links;
  std::vector<int> open;  // inputs still to come of the neurons being read
  for (std::size_t i = 0; i < genome.genes.size(); ++i) {
    const Gene& g = genome.genes[i];
    if (!open.empty()) {
      links.push_back(i);
      --open.back();
    }
    while (!open.empty() && open.back() == 0) open.pop_back();
    if (g.kind == GeneKind::kNeuron && g.arity > 0) open.push_back(g.arity);
  }
  return links;
}

}  // namespace

std::vector<double> CgeController::Parameters() const {
  std::vector<double> values;
  for (std::size_t i : LinkGenes(genome_)) values.push_back(genome_.genes[i].weight);
  return values;
}

void CgeController::SetParameters(const std::vector<double>& values) {
  const std::vector<std::size_t> links = LinkGenes(genome_);
  if (values.size() != links.size())
    throw std::invalid_argument(type() + ": " + std::to_string(values.size()) +
                                " parameters for " + std::to_string(links.size()) + " links");
  for (std::size_t k = 0; k < links.size(); ++k)
    if (std::isfinite(values[k])) genome_.genes[links[k]].weight = values[k];
  Rebuild(false);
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
