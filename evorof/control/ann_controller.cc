#include "evorof/control/ann_controller.h"

#include "evorof/common/error.h"

namespace evorof {
namespace {

Activation ReadActivation(ConfigSection& config, const std::string& kind_key,
                          const std::string& steepness_key, const std::string& default_kind,
                          double default_steepness) {
  Activation a;
  const std::string name =
      config.String(kind_key, default_kind, {"sigmoid", "tanh", "linear", "step"});
  ParseActivation(name, a.kind);
  a.steepness = config.Number(steepness_key, default_steepness, 1e-6, 1e6);
  return a;
}

Activation LoadActivation(const GenomeText& text, const std::string& kind_key,
                          const std::string& steepness_key) {
  Activation a;
  const std::string name = text.Word(kind_key, ActivationName(a.kind));
  if (!ParseActivation(name, a.kind))
    text.Fail(*text.Find(kind_key),
              "unknown activation '" + name + "' (expected sigmoid, tanh, linear or step)");
  a.steepness = text.Number(steepness_key, a.steepness);
  return a;
}

// a rate network running: its activations are the state
class AnnBrain : public Brain {
 public:
  explicit AnnBrain(const RateNetwork& network) : network_(network) { network_.Reset(); }
  void Reset() override { network_.Reset(); }
  void Step(double, std::span<const double> inputs, std::span<double> outputs) override {
    network_.Step(inputs, outputs);
  }
  ControllerShape shape() const override { return {network_.inputs(), network_.outputs()}; }

 private:
  RateNetwork network_;
};

}  // namespace

AnnController::AnnController(ConfigSection& config, const ControllerShape& shape)
    : CgeController(ReadCgeOptions(config), shape) {
  hidden_ = ReadActivation(config, "activation", "steepness", "sigmoid", Activation{}.steepness);
  output_ = ReadActivation(config, "output_activation", "output_steepness",
                           ActivationName(hidden_.kind), hidden_.steepness);
  Rebuild(true);
}

AnnController::AnnController(const CgeOptions& options, const ControllerShape& shape,
                             Activation hidden, Activation output)
    : CgeController(options, shape), hidden_(hidden), output_(output) {
  Rebuild(true);
}

std::unique_ptr<AnnController> AnnController::Load(const std::string& text,
                                                   const std::string& source) {
  GenomeText parsed = ParseGenomeText(text, source);
  if (parsed.type != "ann")
    throw Error(SourceLocation{source, 1, "header"},
                "expected an 'ann' genome, not '" + parsed.type + "'");
  // the mutation settings it was evolved with come back too (unknown keys are errors)
  const CgeOptions options =
      LoadCgeOptions(parsed, {"activation", "steepness", "output_activation", "output_steepness"});
  const Activation hidden = LoadActivation(parsed, "activation", "steepness");
  const Activation output = LoadActivation(parsed, "output_activation", "output_steepness");
  auto controller = std::make_unique<AnnController>(
      options, ControllerShape{parsed.genome.inputs, parsed.genome.outputs}, hidden, output);
  controller->SetGenome(std::move(parsed.genome));
  return controller;
}

std::unique_ptr<Evolvable> AnnController::Clone() const {
  return std::make_unique<AnnController>(*this);
}

std::unique_ptr<Brain> AnnController::MakeBrain() const {
  return std::make_unique<AnnBrain>(network_);
}

std::string AnnController::Serialize() const {
  std::vector<std::pair<std::string, std::string>> settings = {
      {"activation", ActivationName(hidden_.kind)},
      {"steepness", FormatExact(hidden_.steepness)},
      {"output_activation", ActivationName(output_.kind)},
      {"output_steepness", FormatExact(output_.steepness)}};
  for (auto& setting : CgeSettings()) settings.push_back(std::move(setting));
  return WriteGenomeText("ann", settings, genome_);
}

void AnnController::Rebuild(bool structure) {
  if (structure || network_.neurons() == 0 || network_.outputs() != genome_.outputs) {
    network_.Build(genome_, hidden_, output_);
  } else {
    network_.UpdateWeights(genome_);
  }
}

}  // namespace evorof
