#include "evorof/control/snn_controller.h"

#include <cmath>

#include "evorof/common/error.h"
#include "evorof/genome/text_format.h"

namespace evorof {
namespace {

const char* ModelName(NeuronModel m) { return m == NeuronModel::kLif ? "lif" : "izhikevich"; }
const char* EncodingName(InputEncoding e) { return e == InputEncoding::kRate ? "rate" : "current"; }
const char* DecodingName(OutputDecoding d) {
  return d == OutputDecoding::kMembrane ? "membrane" : "rate";
}

void CheckStep(double step_ms, double dt_ms, const std::function<void(const std::string&)>& fail) {
  const double n = std::round(step_ms / dt_ms);
  if (n < 1 || std::abs(n * dt_ms - step_ms) > 1e-9 * step_ms)
    fail("step_ms must be a whole multiple of dt_ms");
}

// the settings written into a genome file, in order
std::vector<std::pair<std::string, std::string>> Settings(const SpikingOptions& o) {
  return {{"model", ModelName(o.model)},
          {"dt_ms", FormatExact(o.dt_ms)},
          {"step_ms", FormatExact(o.step_ms)},
          {"input_encoding", EncodingName(o.input_encoding)},
          {"input_current", FormatExact(o.input_current)},
          {"input_rate_max_hz", FormatExact(o.input_rate_max_hz)},
          {"synapse_kick_mv", FormatExact(o.synapse_kick_mv)},
          {"output_decoding", DecodingName(o.output_decoding)},
          {"rate_window_steps", std::to_string(o.rate_window_steps)},
          {"output_rate_max_hz", FormatExact(o.output_rate_max_hz)},
          {"membrane_tau_ms", FormatExact(o.membrane_tau_ms)},
          {"membrane_min_mv", FormatExact(o.membrane_min_mv)},
          {"membrane_max_mv", FormatExact(o.membrane_max_mv)},
          {"lif_rest_mv", FormatExact(o.lif_rest_mv)},
          {"lif_resistance", FormatExact(o.lif_resistance)}};
}

}  // namespace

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

SnnController::SnnController(ConfigSection& config, const ControllerShape& shape)
    : CgeController(ReadCgeOptions(config), shape) {
  SpikingOptions& o = spiking_;
  auto fail = [&](const std::string& key) {
    return [&config, key](const std::string& message) {
      throw Error(SourceLocation{config.file(), 0, config.path() + "." + key}, message);
    };
  };
  const std::string model = config.String("model", "izhikevich", {"izhikevich", "lif"});
  o.model = model == "lif" ? NeuronModel::kLif : NeuronModel::kIzhikevich;
  const std::string preset =
      config.String("preset", "RS", {"RS", "IB", "CH", "FS", "LTS", "TC", "RZ"});
  IzhikevichPreset(preset, neuron_);
  const double tau = config.Number("lif_tau_ms", 10.0, 0.1, 1000.0);
  const double threshold = config.Number("lif_threshold_mv", -50.0, -200.0, 200.0);
  const double reset = config.Number("lif_reset_mv", -65.0, -200.0, 200.0);
  const double refractory = config.Number("lif_refractory_ms", 2.0, 0.0, 1000.0);
  o.lif_rest_mv = config.Number("lif_rest_mv", o.lif_rest_mv, -200.0, 200.0);
  o.lif_resistance = config.Number("lif_resistance", o.lif_resistance, 1e-6, 1e6);
  if (o.model == NeuronModel::kLif) {
    if (threshold <= reset) fail("lif_threshold_mv")("must be above lif_reset_mv");
    neuron_ = {tau, threshold, reset, refractory};
  }
  o.dt_ms = config.Number("dt_ms", o.dt_ms, 0.001, 10.0);
  o.step_ms = config.Number("step_ms", o.step_ms, 0.001, 100000.0);
  CheckStep(o.step_ms, o.dt_ms, fail("step_ms"));
  o.input_encoding = config.String("input_encoding", "current", {"current", "rate"}) == "rate"
                         ? InputEncoding::kRate
                         : InputEncoding::kCurrent;
  o.input_current = config.Number("input_current", o.input_current, -1e6, 1e6);
  o.input_rate_max_hz = config.Number("input_rate_max_hz", o.input_rate_max_hz, 0.0, 1e5);
  o.synapse_kick_mv = config.Number("synapse_kick_mv", o.synapse_kick_mv, -1e4, 1e4);
  o.output_decoding = config.String("output_decoding", "rate", {"rate", "membrane"}) == "membrane"
                          ? OutputDecoding::kMembrane
                          : OutputDecoding::kRate;
  o.rate_window_steps =
      static_cast<int>(config.Integer("rate_window_steps", o.rate_window_steps, 1, 10000));
  o.output_rate_max_hz = config.Number("output_rate_max_hz", o.output_rate_max_hz, 1e-3, 1e6);
  o.membrane_tau_ms = config.Number("membrane_tau_ms", o.membrane_tau_ms, 1e-3, 1e6);
  o.membrane_min_mv = config.Number("membrane_min_mv", o.membrane_min_mv, -1000.0, 1000.0);
  o.membrane_max_mv = config.Number("membrane_max_mv", o.membrane_max_mv, -1000.0, 1000.0);
  if (o.membrane_max_mv <= o.membrane_min_mv)
    fail("membrane_max_mv")("must be above membrane_min_mv");
  parameter_probability_ = config.Number("parameter_mutation_probability", 0.1, 0.0, 1.0);
  parameter_sigma_scale_ = config.Number("parameter_sigma_scale", 1.0, 0.0, 1000.0);
  parameters_ = ParameterRanges(o.model, parameter_probability_, parameter_sigma_scale_);
  for (Gene& g : genome_.genes)
    if (g.kind == GeneKind::kNeuron) g.params = neuron_;
  Rebuild(true);
}

SnnController::SnnController(const CgeOptions& options, const ControllerShape& shape,
                             const SpikingOptions& spiking,
                             const std::array<double, kNeuronParameters>& neuron,
                             const ParameterMutationOptions& parameters)
    : CgeController(options, shape), spiking_(spiking), neuron_(neuron), parameters_(parameters) {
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
  SpikingOptions o;
  std::vector<std::string> known = {"parameter_mutation_probability", "parameter_sigma_scale"};
  for (const auto& [key, value] : Settings(o)) known.push_back(key);
  // the mutation settings it was evolved with come back too (unknown keys are errors)
  const CgeOptions options = LoadCgeOptions(parsed, known);
  auto word = [&](const std::string& key, std::initializer_list<const char*> allowed,
                  const char* default_value) {
    const std::string value = parsed.Word(key, default_value);
    for (const char* a : allowed)
      if (value == a) return value;
    parsed.Fail(*parsed.Find(key), "unknown value '" + value + "'");
  };
  // the ranges of the [controller] keys (docs/controllers.md)
  auto ranged = [&](const std::string& key, double default_value, double min, double max) {
    const double value = parsed.Number(key, default_value);
    if (value < min || value > max)
      parsed.Fail(*parsed.Find(key), "value " + FormatExact(value) + " is out of range [" +
                                         FormatExact(min) + ", " + FormatExact(max) + "]");
    return value;
  };
  o.model = word("model", {"izhikevich", "lif"}, "izhikevich") == "lif" ? NeuronModel::kLif
                                                                        : NeuronModel::kIzhikevich;
  o.dt_ms = ranged("dt_ms", o.dt_ms, 0.001, 10.0);
  o.step_ms = ranged("step_ms", o.step_ms, 0.001, 100000.0);
  CheckStep(o.step_ms, o.dt_ms, [&](const std::string& m) {
    const GenomeSetting* at =
        parsed.Find("step_ms") ? parsed.Find("step_ms") : parsed.Find("dt_ms");
    parsed.Fail(*at, m);
  });
  o.input_encoding = word("input_encoding", {"current", "rate"}, "current") == "rate"
                         ? InputEncoding::kRate
                         : InputEncoding::kCurrent;
  o.input_current = parsed.Number("input_current", o.input_current);
  o.input_rate_max_hz = ranged("input_rate_max_hz", o.input_rate_max_hz, 0.0, 1e5);
  o.synapse_kick_mv = parsed.Number("synapse_kick_mv", o.synapse_kick_mv);
  o.output_decoding = word("output_decoding", {"rate", "membrane"}, "rate") == "membrane"
                          ? OutputDecoding::kMembrane
                          : OutputDecoding::kRate;
  const double window = ranged("rate_window_steps", o.rate_window_steps, 1, 10000);
  if (window != std::floor(window))
    parsed.Fail(*parsed.Find("rate_window_steps"), "expected an integer");
  o.rate_window_steps = static_cast<int>(window);
  o.output_rate_max_hz = ranged("output_rate_max_hz", o.output_rate_max_hz, 1e-3, 1e6);
  o.membrane_tau_ms = ranged("membrane_tau_ms", o.membrane_tau_ms, 1e-3, 1e6);
  o.membrane_min_mv = parsed.Number("membrane_min_mv", o.membrane_min_mv);
  o.membrane_max_mv = parsed.Number("membrane_max_mv", o.membrane_max_mv);
  if (o.membrane_max_mv <= o.membrane_min_mv)
    parsed.Fail(*parsed.Find("membrane_max_mv"), "must be above membrane_min_mv");
  o.lif_rest_mv = parsed.Number("lif_rest_mv", o.lif_rest_mv);
  o.lif_resistance = ranged("lif_resistance", o.lif_resistance, 1e-6, 1e6);
  // every neuron's parameters must make sense for the model
  for (std::size_t i = 0; i < parsed.genome.genes.size(); ++i) {
    const Gene& g = parsed.genome.genes[i];
    if (g.kind != GeneKind::kNeuron) continue;
    const bool bad = o.model == NeuronModel::kLif
                         ? (g.params[0] <= 0 || g.params[1] <= g.params[2] || g.params[3] < 0)
                         : (g.params[0] <= 0);
    if (bad)
      throw Error(SourceLocation{source, parsed.gene_lines[i], "neuron"},
                  o.model == NeuronModel::kLif
                      ? "LIF neuron parameters must be tau_m > 0, V_th > V_reset, t_ref >= 0"
                      : "Izhikevich neuron parameters must be a > 0, b, c, d");
  }
  std::array<double, kNeuronParameters> neuron{};
  IzhikevichPreset("RS", neuron);
  if (o.model == NeuronModel::kLif) neuron = {10.0, -50.0, -65.0, 2.0};
  const double probability = ranged("parameter_mutation_probability", 0.1, 0.0, 1.0);
  const double scale = ranged("parameter_sigma_scale", 1.0, 0.0, 1000.0);
  auto controller = std::make_unique<SnnController>(
      options, ControllerShape{parsed.genome.inputs, parsed.genome.outputs}, o, neuron,
      ParameterRanges(o.model, probability, scale));
  controller->parameter_probability_ = probability;
  controller->parameter_sigma_scale_ = scale;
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
  std::vector<std::pair<std::string, std::string>> settings = Settings(spiking_);
  settings.emplace_back("parameter_mutation_probability", FormatExact(parameter_probability_));
  settings.emplace_back("parameter_sigma_scale", FormatExact(parameter_sigma_scale_));
  for (auto& setting : CgeSettings()) settings.push_back(std::move(setting));
  return WriteGenomeText("snn", settings, genome_);
}

void SnnController::Rebuild(bool) { network_.Build(genome_, spiking_); }

void SnnController::MutateParameters(Rng& rng) {
  MutateNeuronParameters(genome_, rng, parameters_);
  if (spiking_.model == NeuronModel::kLif) {
    // keep V_th above V_reset
    for (Gene& g : genome_.genes)
      if (g.kind == GeneKind::kNeuron && g.params[1] <= g.params[2])
        g.params[1] = g.params[2] + 1.0;
  }
}

}  // namespace evorof
