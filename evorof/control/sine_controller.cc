#include "evorof/control/sine_controller.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/control/cpg_controller.h"
#include "evorof/genome/text_format.h"

namespace evorof {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Wrap(double phase) {
  phase = std::fmod(phase, kTwoPi);
  if (phase < 0) phase += kTwoPi;
  return phase < kTwoPi ? phase : 0.0;
}

// genes before the drive channels: phase, amplitude, offset
constexpr int kOscillatorGenes = 3;

// a gene's text: a finite number in [0, 1]
double ParseGene(const std::string& text, const SourceLocation& where) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !(value >= 0.0 && value <= 1.0))
    throw Error(where, "a gene is a number within [0, 1], got '" + text + "'");
  return value;
}

template <class Fail>
void CheckSineOptions(const SineOptions& o, Fail fail) {
  if (o.amplitude_min_rad > o.amplitude_max_rad)
    fail("amplitude_min_rad", "must not be above amplitude_max_rad");
}

void CheckShape(int drives, const SourceLocation& where) {
  if (drives < 0 || drives > CpgController::kMaxDrives)
    throw Error(where, "the sine controller drives " + std::to_string(CpgController::kOutputs) +
                " outputs (target, phase, amplitude, offset) and up to " +
                std::to_string(CpgController::kMaxDrives) + " drive channels, not " +
                std::to_string(CpgController::kOutputs + drives) + " outputs");
}

class SineBrain : public Brain {
 public:
  SineBrain(double frequency_hz, double phase, double amplitude, double offset,
            std::vector<double> drives, int inputs)
      : frequency_hz_(frequency_hz),
        phase_(phase),
        amplitude_(amplitude),
        offset_(offset),
        drives_(std::move(drives)),
        inputs_(inputs) {}

  void Reset() override { clock_ = 0.0; }
  ControllerShape shape() const override {
    return {inputs_, CpgController::kOutputs + static_cast<int>(drives_.size())};
  }
  std::vector<double> HandoverState() const override { return {clock_}; }
  void TakeOver(std::span<const double> state) override {
    if (state.size() == 1) clock_ = Wrap(state[0]);
  }
  std::vector<std::string> probe_names() const override { return {"phase"}; }
  void Probe(std::span<double> values) const override { values[0] = clock_; }

  void Step(double dt_s, std::span<const double>, std::span<double> outputs) override {
    const double effective = Wrap(clock_ + phase_);
    outputs[kCpgTarget] = amplitude_ * std::sin(effective) + offset_;
    outputs[kCpgPhase] = effective;
    outputs[kCpgAmplitude] = amplitude_;
    outputs[kCpgOffset] = offset_;
    for (std::size_t d = 0; d < drives_.size(); ++d) outputs[kCpgDrive + d] = drives_[d];
    clock_ = Wrap(clock_ + kTwoPi * frequency_hz_ * dt_s);
  }

 private:
  double frequency_hz_, phase_, amplitude_, offset_;
  std::vector<double> drives_;
  int inputs_;
  double clock_ = 0.0;
};

}  // namespace

SineController::SineController(const SineOptions& options, int inputs, int drives)
    : options_(options), inputs_(inputs), drives_(drives) {
  CheckShape(drives, SourceLocation{"sine", 0, "drives"});
  genes_.assign(static_cast<std::size_t>(kOscillatorGenes + drives), 0.5);
  genes_[0] = 0.0;  // phase 0: every module in phase until evolution says otherwise
}

SineController::SineController(ConfigSection& config, const ControllerShape& shape) {
  ReadFields(options_, config);
  CheckSineOptions(options_, [&](const std::string& key, const std::string& message) {
    throw Error(config.Location(key), message);
  });
  FitFrequency("sine", options_.amplitude_max_rad, shape, options_.frequency_hz);
  inputs_ = shape.inputs;
  drives_ = shape.outputs - CpgController::kOutputs;
  CheckShape(drives_, SourceLocation{config.file(), 0, config.path()});
  genes_.assign(static_cast<std::size_t>(kOscillatorGenes + drives_), 0.5);
  genes_[0] = 0.0;
}

void SineController::Initialize(Rng& rng) {
  for (double& g : genes_) g = rng.Uniform(0.0, 1.0);
  if (!options_.offset_output) genes_[2] = 0.5;
}

void SineController::Mutate(Rng& rng, bool) {
  for (std::size_t k = 0; k < genes_.size(); ++k) {
    if (k == 2 && !options_.offset_output) continue;
    if (rng.Uniform(0.0, 1.0) >= options_.mutation_probability) continue;
    const double moved = genes_[k] + rng.Normal(0.0, options_.mutation_sigma);
    // the phase wraps around; the others stay in their range
    genes_[k] = k == 0 ? moved - std::floor(moved) : std::clamp(moved, 0.0, 1.0);
  }
}

std::vector<double> SineController::Parameters() const {
  std::vector<double> values;
  for (std::size_t k = 0; k < genes_.size(); ++k)
    if (k != 2 || options_.offset_output) values.push_back(genes_[k]);
  return values;
}

void SineController::SetParameters(const std::vector<double>& values) {
  const std::size_t evolved = genes_.size() - (options_.offset_output ? 0 : 1);
  if (values.size() != evolved)
    throw std::invalid_argument("sine: " + std::to_string(values.size()) + " parameters for " +
                                std::to_string(evolved) + " evolved genes");
  std::size_t next = 0;
  for (std::size_t k = 0; k < genes_.size(); ++k) {
    if (k == 2 && !options_.offset_output) continue;
    const double v = std::isfinite(values[next]) ? values[next] : genes_[k];
    ++next;
    genes_[k] = k == 0 ? v - std::floor(v) : std::clamp(v, 0.0, 1.0);
  }
}

std::unique_ptr<Evolvable> SineController::Crossover(const Evolvable& other, Rng& rng) const {
  const auto* sine = dynamic_cast<const SineController*>(&other);
  if (!sine) throw Error("sine: crossover with a '" + other.type() + "' controller");
  if (sine->genes_.size() != genes_.size())
    throw Error("sine: crossover of controllers of different shapes");
  auto child = std::make_unique<SineController>(*this);
  for (std::size_t k = 0; k < genes_.size(); ++k)
    if (rng.Uniform(0.0, 1.0) < 0.5) child->genes_[k] = sine->genes_[k];
  return child;
}

std::unique_ptr<Evolvable> SineController::Clone() const {
  return std::make_unique<SineController>(*this);
}

double SineController::phase_rad() const { return kTwoPi * genes_[0]; }
double SineController::amplitude_rad() const {
  return options_.amplitude_min_rad +
         (options_.amplitude_max_rad - options_.amplitude_min_rad) * genes_[1];
}
double SineController::offset_rad() const {
  return options_.offset_output ? options_.offset_max_rad * (2.0 * genes_[2] - 1.0) : 0.0;
}

std::unique_ptr<Brain> SineController::MakeBrain() const {
  std::vector<double> drives;
  for (int d = 0; d < drives_; ++d)
    drives.push_back(2.0 * genes_[static_cast<std::size_t>(kOscillatorGenes + d)] - 1.0);
  return std::make_unique<SineBrain>(options_.frequency_hz, phase_rad(), amplitude_rad(),
                                     offset_rad(), std::move(drives), inputs_);
}

ControllerShape SineController::shape() const {
  return {inputs_, CpgController::kOutputs + drives_};
}

std::string SineController::Serialize() const {
  std::ostringstream out;
  out << "evorof-genome 1 sine\n";
  out << "inputs " << inputs_ << "\n";
  out << "drives " << drives_ << "\n";
  for (const auto& [key, value] : FieldsToText(options_)) out << key << ' ' << value << "\n";
  out << "genes";
  for (double g : genes_) out << ' ' << FormatExact(g);
  out << "\n";
  return out.str();
}

std::unique_ptr<SineController> SineController::Load(const std::string& text,
                                                     const std::string& source) {
  if (ReadGenomeType(text, source) != "sine")
    throw Error(SourceLocation{source, 1, "header"}, "expected a 'sine' genome");
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  int number = 1;
  std::vector<TextSetting> settings;
  std::vector<double> genes;
  int genes_line = 0;
  int inputs = -1, drives = -1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line.substr(0, line.find('#')));
    std::string key, value, extra;
    if (!(words >> key)) continue;
    const SourceLocation where{source, number, key};
    if (key == "genes") {
      if (genes_line > 0) throw Error(where, "given twice");
      genes_line = number;
      while (words >> value) genes.push_back(ParseGene(value, where));
      continue;
    }
    if (!(words >> value) || (words >> extra)) throw Error(where, "expected one value");
    if (key == "inputs" || key == "drives") {
      int& field = key == "inputs" ? inputs : drives;
      if (field >= 0) throw Error(where, "given twice");
      if (value.empty() || value.size() > 6 ||
          value.find_first_not_of("0123456789") != std::string::npos)
        throw Error(where, "expected an integer");
      field = std::stoi(value);
      continue;
    }
    settings.push_back({key, value, number});
  }
  if (inputs < 0) throw Error(SourceLocation{source, 0, "inputs"}, "missing");
  if (drives < 0) drives = 0;
  if (drives > CpgController::kMaxDrives)
    throw Error(SourceLocation{source, 0, "drives"},
                "at most " + std::to_string(CpgController::kMaxDrives) + " drive channels");
  SineOptions o;
  FieldsFromText(o, settings, source);
  CheckSineOptions(o, [&](const std::string& key, const std::string& message) {
    throw Error(SourceLocation{source, 0, key}, message);
  });
  auto c = std::make_unique<SineController>(o, inputs, drives);
  if (static_cast<int>(genes.size()) != kOscillatorGenes + drives)
    throw Error(SourceLocation{source, genes_line, "genes"},
                "expected " + std::to_string(kOscillatorGenes + drives) +
                    " genes (phase, amplitude, offset and one per drive channel), got " +
                    std::to_string(genes.size()));
  c->genes_ = std::move(genes);
  return c;
}

void RegisterSineController(ControllerFactory& factory) {
  RegisterControllerType<SineController>(factory, "sine");
}

}  // namespace evorof
