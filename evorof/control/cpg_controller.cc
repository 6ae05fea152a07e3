#include "evorof/control/cpg_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "evorof/common/error.h"
#include "evorof/genome/text_format.h"

namespace evorof {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Wrap(double phase) {
  phase = std::fmod(phase, kTwoPi);
  if (phase < 0) phase += kTwoPi;
  return phase < kTwoPi ? phase : 0.0;
}

CpgOptions ReadCpgOptions(ConfigSection& config) {
  CpgOptions o;
  o.network = config.String("network_type", "snn", {"snn", "ann"});
  o.frequency_hz = config.Number("frequency_hz", o.frequency_hz, 0.0, 100.0);
  o.amplitude_min_rad = config.Number("amplitude_min_rad", o.amplitude_min_rad, 0.0, 3.2);
  o.amplitude_max_rad = config.Number("amplitude_max_rad", o.amplitude_max_rad, 0.0, 3.2);
  if (o.amplitude_min_rad > o.amplitude_max_rad)
    throw Error(SourceLocation{config.file(), 0, config.path() + ".amplitude_min_rad"},
                "must not be above amplitude_max_rad");
  o.phase_shift_max_rad =
      config.Number("phase_shift_max_rad", o.phase_shift_max_rad, 0.0, 2 * kTwoPi);
  o.frequency_output = config.Boolean("frequency_output", o.frequency_output);
  o.frequency_range_hz = config.Number("frequency_range_hz", o.frequency_range_hz, 0.0, 100.0);
  o.offset_output = config.Boolean("offset_output", o.offset_output);
  o.offset_max_rad = config.Number("offset_max_rad", o.offset_max_rad, 0.0, 3.2);
  o.output_min = config.Number("output_min", o.output_min, -1e6, 1e6);
  o.output_max = config.Number("output_max", o.output_max, -1e6, 1e6);
  if (!(o.output_max > o.output_min))
    throw Error(SourceLocation{config.file(), 0, config.path() + ".output_max"},
                "must be above output_min");
  return o;
}

// the settings lines of the text format, in order
std::vector<std::pair<std::string, std::string>> Settings(const CpgOptions& o) {
  return {{"network_type", o.network},
          {"frequency_hz", FormatExact(o.frequency_hz)},
          {"amplitude_min_rad", FormatExact(o.amplitude_min_rad)},
          {"amplitude_max_rad", FormatExact(o.amplitude_max_rad)},
          {"phase_shift_max_rad", FormatExact(o.phase_shift_max_rad)},
          {"frequency_output", o.frequency_output ? "true" : "false"},
          {"frequency_range_hz", FormatExact(o.frequency_range_hz)},
          {"offset_output", o.offset_output ? "true" : "false"},
          {"offset_max_rad", FormatExact(o.offset_max_rad)},
          {"output_min", FormatExact(o.output_min)},
          {"output_max", FormatExact(o.output_max)}};
}

// the running oscillator of one module
class CpgBrain : public Brain {
 public:
  CpgBrain(const CpgOptions& options, std::unique_ptr<Brain> network, int inputs)
      : options_(options),
        network_(std::move(network)),
        inputs_(inputs),
        net_in_(static_cast<std::size_t>(inputs + 2), 0.0),
        net_out_(static_cast<std::size_t>(CpgController::NetworkOutputs(options)), 0.0) {}

  void Reset() override {
    network_->Reset();
    phase_ = 0.0;
  }
  ControllerShape shape() const override { return {inputs_, CpgController::kOutputs}; }
  std::vector<double> HandoverState() const override { return {phase_}; }
  void TakeOver(std::span<const double> state) override {
    if (state.size() == 1) phase_ = Wrap(state[0]);
  }
  std::vector<std::string> probe_names() const override { return {"phase"}; }
  void Probe(std::span<double> values) const override { values[0] = phase_; }

  void Step(double dt_s, std::span<const double> inputs, std::span<double> outputs) override {
    // the caller's inputs, then the oscillator's own phase
    std::copy(inputs.begin(), inputs.begin() + inputs_, net_in_.begin());
    net_in_[static_cast<std::size_t>(inputs_)] = std::sin(phase_);
    net_in_[static_cast<std::size_t>(inputs_) + 1] = std::cos(phase_);
    network_->Step(dt_s, net_in_, net_out_);
    // each output mapped to u in [0, 1] over [output_min, output_max], then to its range
    const double span = options_.output_max - options_.output_min;
    auto unit = [&](std::size_t k) {
      const double u = (net_out_[k] - options_.output_min) / span;
      return std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 0.5;
    };
    const double shift = options_.phase_shift_max_rad * (2.0 * unit(0) - 1.0);
    const double amplitude = options_.amplitude_min_rad +
                             (options_.amplitude_max_rad - options_.amplitude_min_rad) * unit(1);
    std::size_t next = 2;
    double frequency = options_.frequency_hz;
    if (options_.frequency_output)
      frequency += options_.frequency_range_hz * (2.0 * unit(next++) - 1.0);
    double offset = 0.0;
    if (options_.offset_output) offset = options_.offset_max_rad * (2.0 * unit(next++) - 1.0);
    const double effective = Wrap(phase_ + shift);
    outputs[kCpgTarget] = amplitude * std::sin(effective) + offset;
    outputs[kCpgPhase] = effective;
    outputs[kCpgAmplitude] = amplitude;
    outputs[kCpgOffset] = offset;
    phase_ = Wrap(phase_ + kTwoPi * std::max(0.0, frequency) * dt_s);
  }

 private:
  CpgOptions options_;
  std::unique_ptr<Brain> network_;
  int inputs_;
  double phase_ = 0.0;
  std::vector<double> net_in_, net_out_;
};

}  // namespace

int CpgController::NetworkOutputs(const CpgOptions& options) {
  return 2 + (options.frequency_output ? 1 : 0) + (options.offset_output ? 1 : 0);
}

CpgController::CpgController(const CpgOptions& options, std::unique_ptr<Evolvable> network,
                             int inputs)
    : options_(options), network_(std::move(network)), inputs_(inputs) {
  const ControllerShape net = network_->shape();
  if (net.inputs != inputs + 2 || net.outputs != NetworkOutputs(options))
    throw Error("cpg: the network has " + std::to_string(net.inputs) + " inputs and " +
                std::to_string(net.outputs) + " outputs, expected " + std::to_string(inputs + 2) +
                " and " + std::to_string(NetworkOutputs(options)));
}

CpgController::CpgController(ConfigSection& config, const ControllerShape& shape) {
  if (shape.outputs != kOutputs)
    throw Error(SourceLocation{config.file(), 0, config.path()},
                "the cpg controller drives " + std::to_string(kOutputs) +
                    " outputs (target, phase, amplitude, offset), the environment asks for " +
                    std::to_string(shape.outputs));
  options_ = ReadCpgOptions(config);
  inputs_ = shape.inputs;
  ConfigSection net = config.Section("network");
  network_ = ControllerFactory::Instance().Make(options_.network, net,
                                                {shape.inputs + 2, NetworkOutputs(options_)});
  net.Finish();
}

std::unique_ptr<Evolvable> CpgController::Crossover(const Evolvable& other, Rng& rng) const {
  const auto* cpg = dynamic_cast<const CpgController*>(&other);
  if (!cpg) throw Error("cpg: crossover with a '" + other.type() + "' controller");
  return std::make_unique<CpgController>(options_, network_->Crossover(*cpg->network_, rng),
                                         inputs_);
}

std::unique_ptr<Evolvable> CpgController::Clone() const {
  return std::make_unique<CpgController>(options_, network_->Clone(), inputs_);
}

std::unique_ptr<Brain> CpgController::MakeBrain() const {
  return std::make_unique<CpgBrain>(options_, network_->MakeBrain(), inputs_);
}

std::string CpgController::Serialize() const {
  std::ostringstream out;
  out << "evorof-genome 1 cpg\n";
  out << "inputs " << inputs_ << "\n";
  for (const auto& [key, value] : Settings(options_)) out << key << ' ' << value << "\n";
  out << "network\n" << network_->Serialize();
  return out.str();
}

std::unique_ptr<CpgController> CpgController::Load(const std::string& text,
                                                   const std::string& source) {
  if (ReadGenomeType(text, source) != "cpg")
    throw Error(SourceLocation{source, 1, "header"}, "expected a 'cpg' genome");
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  int number = 1;
  CpgOptions o;
  int inputs = -1;
  std::vector<std::string> seen;
  bool network = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    std::istringstream words(line.substr(0, hash));
    std::string key, value, extra;
    if (!(words >> key)) continue;
    if (key == "network") {
      network = true;
      break;
    }
    auto fail = [&](const std::string& message) {
      throw Error(SourceLocation{source, number, key}, message);
    };
    if (!(words >> value) || (words >> extra)) fail("expected one value");
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail("given twice");
    seen.push_back(key);
    auto number_value = [&](double min, double max) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != value.size() || !std::isfinite(v)) fail("not a number: '" + value + "'");
      if (v < min || v > max)
        fail("value " + value + " is out of range [" + FormatExact(min) + ", " + FormatExact(max) +
             "]");
      return v;
    };
    auto boolean = [&] {
      if (value != "true" && value != "false") fail("expected true or false");
      return value == "true";
    };
    if (key == "inputs") {
      inputs = static_cast<int>(number_value(0, 100000));
      if (std::to_string(inputs) != value) fail("expected an integer");
    } else if (key == "network_type") {
      if (value != "snn" && value != "ann") fail("unknown network type '" + value + "'");
      o.network = value;
    } else if (key == "frequency_hz") {
      o.frequency_hz = number_value(0.0, 100.0);
    } else if (key == "tick_s") {
      // written by earlier versions; the tick is the environment's now
      number_value(1e-5, 1.0);
    } else if (key == "amplitude_min_rad") {
      o.amplitude_min_rad = number_value(0.0, 3.2);
    } else if (key == "amplitude_max_rad") {
      o.amplitude_max_rad = number_value(0.0, 3.2);
    } else if (key == "phase_shift_max_rad") {
      o.phase_shift_max_rad = number_value(0.0, 2 * kTwoPi);
    } else if (key == "frequency_output") {
      o.frequency_output = boolean();
    } else if (key == "frequency_range_hz") {
      o.frequency_range_hz = number_value(0.0, 100.0);
    } else if (key == "offset_output") {
      o.offset_output = boolean();
    } else if (key == "offset_max_rad") {
      o.offset_max_rad = number_value(0.0, 3.2);
    } else if (key == "output_min") {
      o.output_min = number_value(-1e6, 1e6);
    } else if (key == "output_max") {
      o.output_max = number_value(-1e6, 1e6);
    } else {
      fail("unknown cpg setting");
    }
  }
  if (inputs < 0) throw Error(SourceLocation{source, 0, "inputs"}, "missing");
  if (!network) throw Error(SourceLocation{source, number, "network"}, "missing network genome");
  if (!(o.output_max > o.output_min))
    throw Error(SourceLocation{source, 0, "output_max"}, "must be above output_min");
  if (o.amplitude_min_rad > o.amplitude_max_rad)
    throw Error(SourceLocation{source, 0, "amplitude_min_rad"},
                "must not be above amplitude_max_rad");
  std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::unique_ptr<Evolvable> net = ControllerFactory::Instance().Load(
      rest, source + " (network, after line " + std::to_string(number) + ")");
  if (net->type() != o.network)
    throw Error(SourceLocation{source, number + 1, "header"},
                "network is '" + net->type() + "', network_type says '" + o.network + "'");
  try {
    return std::make_unique<CpgController>(o, std::move(net), inputs);
  } catch (const Error& e) {
    throw Error(SourceLocation{source, 0, "network"}, e.what());
  }
}

void RegisterCpgController(ControllerFactory& factory) {
  if (factory.Has("cpg")) return;
  factory.Register(
      "cpg",
      [](ConfigSection& config, const ControllerShape& shape) -> std::unique_ptr<Evolvable> {
        return std::make_unique<CpgController>(config, shape);
      },
      [](const std::string& text, const std::string& source) -> std::unique_ptr<Evolvable> {
        return CpgController::Load(text, source);
      });
}

}  // namespace evorof
