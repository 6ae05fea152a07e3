#include "evorof/control/ann_controller.h"

#include "evorof/common/error.h"
#include "evorof/common/options.h"

namespace evorof {
namespace {

Activation MakeActivation(const std::string& name, double steepness) {
  Activation a;
  ParseActivation(name, a.kind);  // a Choice of the four names
  a.steepness = steepness;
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

Activation AnnOptions::hidden() const { return MakeActivation(activation, steepness); }
Activation AnnOptions::output() const {
  return MakeActivation(output_activation, output_steepness);
}

namespace {

AnnOptions ReadAnnOptions(ConfigSection& config) {
  AnnOptions o;
  FieldTable hidden{o, [](AnnOptions& a, auto& v) { a.HiddenFields(v); }};
  ReadFields(hidden, config);
  // the output neurons take the hidden neurons' function unless told otherwise
  o.output_activation = o.activation;
  o.output_steepness = o.steepness;
  FieldTable output{o, [](AnnOptions& a, auto& v) { a.OutputFields(v); }};
  ReadFields(output, config);
  return o;
}

}  // namespace

AnnController::AnnController(ConfigSection& config, const ControllerShape& shape)
    : AnnController(ReadCgeOptions(config, shape), shape, ReadAnnOptions(config)) {}

AnnController::AnnController(const CgeOptions& options, const ControllerShape& shape,
                             const AnnOptions& activations)
    : CgeController(options, shape),
      activations_(activations),
      hidden_(activations.hidden()),
      output_(activations.output()) {
  Rebuild(true);
}

std::unique_ptr<AnnController> AnnController::Load(const std::string& text,
                                                   const std::string& source) {
  GenomeText parsed = ParseGenomeText(text, source);
  if (parsed.type != "ann")
    throw Error(SourceLocation{source, 1, "header"},
                "expected an 'ann' genome, not '" + parsed.type + "'");
  // the mutation settings it was evolved with come back too (unknown keys are errors)
  AnnOptions activations;
  const CgeOptions options = LoadCgeOptions(parsed, activations);
  auto controller = std::make_unique<AnnController>(
      options, ControllerShape{parsed.genome.inputs, parsed.genome.outputs}, activations);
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
  std::vector<std::pair<std::string, std::string>> settings = FieldsToText(activations_);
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
