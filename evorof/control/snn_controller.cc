#include "evorof/control/snn_controller.h"

#include <cmath>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/genome/text_format.h"

namespace evorof {

void SnnOptions::Resolve(const std::function<void(const std::string&, const std::string&)>& fail) {
  network.model = model == "lif" ? NeuronModel::kLif : NeuronModel::kIzhikevich;
  network.input_encoding =
      input_encoding == "rate" ? InputEncoding::kRate : InputEncoding::kCurrent;
  network.output_decoding =
      output_decoding == "membrane" ? OutputDecoding::kMembrane : OutputDecoding::kRate;
  if (network.model == NeuronModel::kLif && lif_threshold_mv <= lif_reset_mv)
    fail("lif_threshold_mv", "must be above lif_reset_mv");
  const double n = std::round(network.step_ms / network.dt_ms);
  if (n < 1 || std::abs(n * network.dt_ms - network.step_ms) > 1e-9 * network.step_ms)
    fail("step_ms", "step_ms must be a whole multiple of dt_ms");
  if (network.membrane_max_mv <= network.membrane_min_mv)
    fail("membrane_max_mv", "must be above membrane_min_mv");
}

std::array<double, kNeuronParameters> SnnOptions::NewNeuron() const {
  std::array<double, kNeuronParameters> neuron{};
  if (model == "lif")
    neuron = {lif_tau_ms, lif_threshold_mv, lif_reset_mv, lif_refractory_ms};
  else
    IzhikevichPreset(preset, neuron);
  return neuron;
}

ParameterMutationOptions SnnOptions::ParameterMutation() const {
  return SnnController::ParameterRanges(network.model, parameter_mutation_probability,
                                        parameter_sigma_scale);
}

ParameterMutationOptions SnnController::ParameterRanges(NeuronModel model, double probability,
                                                        double sigma_scale) {
  ParameterMutationOptions p;
  p.probability = probability;
  // izhikevich a, b, c (mV), d; lif tau_m (ms), V_th (mV), V_reset (mV), t_ref (ms)
  const double izh[3][4] = {
      {0.005, 0.01, 1.0, 0.5}, {0.01, 0.15, -70.0, 0.05}, {0.15, 0.3, -45.0, 10.0}};
  const double lif[3][4] = {
      {1.0, 1.0, 1.0, 0.2}, {1.0, -58.0, -80.0, 0.0}, {100.0, -40.0, -60.0, 10.0}};
  const auto& table = model == NeuronModel::kLif ? lif : izh;
  for (int k = 0; k < kNeuronParameters; ++k) {
    p.sigma[k] = table[0][k] * sigma_scale;
    p.min[k] = table[1][k];
    p.max[k] = table[2][k];
  }
  return p;
}

namespace {

SnnOptions ReadSnnOptions(ConfigSection& config) {
  SnnOptions o;
  ReadFields(o, config);
  o.Resolve([&](const std::string& key, const std::string& message) {
    throw Error(config.Location(key), message);
  });
  return o;
}

}  // namespace

SnnController::SnnController(ConfigSection& config, const ControllerShape& shape)
    : SnnController(ReadCgeOptions(config, shape), shape, ReadSnnOptions(config)) {}

SnnController::SnnController(const CgeOptions& options, const ControllerShape& shape,
                             const SnnOptions& snn)
    : CgeController(options, shape),
      snn_(snn),
      neuron_(snn.NewNeuron()),
      parameters_(snn.ParameterMutation()) {
  for (Gene& g : genome_.genes)
    if (g.kind == GeneKind::kNeuron) g.params = neuron_;
  Rebuild(true);
}

std::unique_ptr<SnnController> SnnController::Load(const std::string& text,
                                                   const std::string& source) {
  GenomeText parsed = ParseGenomeText(text, source);
  if (parsed.type != "snn")
    throw Error(SourceLocation{source, 1, "header"},
                "expected an 'snn' genome, not '" + parsed.type + "'");
  // the settings it was evolved with come back too (unknown keys are errors)
  SnnOptions o;
  const CgeOptions options = LoadCgeOptions(parsed, o);
  o.Resolve([&](const std::string& key, const std::string& message) {
    const GenomeSetting* at = parsed.Find(key);
    if (key == "step_ms" && !at) at = parsed.Find("dt_ms");
    if (!at) throw Error(SourceLocation{source, 0, key}, message);
    parsed.Fail(*at, message);
  });
  // every neuron's parameters must make sense for the model
  for (std::size_t i = 0; i < parsed.genome.genes.size(); ++i) {
    const Gene& g = parsed.genome.genes[i];
    if (g.kind != GeneKind::kNeuron) continue;
    const bool bad = o.network.model == NeuronModel::kLif
                         ? (g.params[0] <= 0 || g.params[1] <= g.params[2] || g.params[3] < 0)
                         : (g.params[0] <= 0);
    if (bad)
      throw Error(SourceLocation{source, parsed.gene_lines[i], "neuron"},
                  o.network.model == NeuronModel::kLif
                      ? "LIF neuron parameters must be tau_m > 0, V_th > V_reset, t_ref >= 0"
                      : "Izhikevich neuron parameters must be a > 0, b, c, d");
  }
  auto controller = std::make_unique<SnnController>(
      options, ControllerShape{parsed.genome.inputs, parsed.genome.outputs}, o);
  controller->SetGenome(std::move(parsed.genome));
  return controller;
}

namespace {

// a spiking network running: membranes, recovery variables and filters are the state
class SnnBrain : public Brain {
 public:
  SnnBrain(const SpikingNetwork& network, const ControllerShape& shape)
      : network_(network), shape_(shape) {
    network_.Reset();
  }
  void Reset() override { network_.Reset(); }
  void Step(double, std::span<const double> inputs, std::span<double> outputs) override {
    network_.Step(inputs, outputs);
  }
  ControllerShape shape() const override { return shape_; }
  std::vector<std::string> probe_names() const override {
    std::vector<std::string> names;
    for (std::int32_t id : network_.neuron_ids()) names.push_back("spikes.n" + std::to_string(id));
    return names;
  }
  void Probe(std::span<double> values) const override {
    const auto& counts = network_.last_spike_counts();
    for (std::size_t k = 0; k < counts.size() && k < values.size(); ++k)
      values[k] = static_cast<double>(counts[k]);
  }

 private:
  SpikingNetwork network_;
  ControllerShape shape_;
};

}  // namespace

std::unique_ptr<Evolvable> SnnController::Clone() const {
  return std::make_unique<SnnController>(*this);
}

std::unique_ptr<Brain> SnnController::MakeBrain() const {
  return std::make_unique<SnnBrain>(network_, shape());
}

std::string SnnController::Serialize() const {
  std::vector<std::pair<std::string, std::string>> settings = FieldsToText(snn_);
  for (auto& setting : CgeSettings()) settings.push_back(std::move(setting));
  return WriteGenomeText("snn", settings, genome_);
}

void SnnController::Rebuild(bool) { network_.Build(genome_, snn_.network); }

void SnnController::MutateParameters(Rng& rng) {
  MutateNeuronParameters(genome_, rng, parameters_);
  if (snn_.network.model == NeuronModel::kLif) {
    // keep V_th above V_reset
    for (Gene& g : genome_.genes)
      if (g.kind == GeneKind::kNeuron && g.params[1] <= g.params[2])
        g.params[1] = g.params[2] + 1.0;
  }
}

}  // namespace evorof
