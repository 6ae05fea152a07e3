#pragma once
// The `cpg` controller: one module's central pattern generator.
//
// An oscillator drives the module's hinge, target(t) = A·sin(ϕ(t) + Δϕ) + θ0, its
// phase ϕ advancing at the base frequency f (+ δf) by the control tick the
// environment passes to Brain::Step. Every control tick an embedded
// CGE network (`snn` by default, or `ann`) reads the module's inputs (its sensors
// and its neighbours' messages, arranged by the caller) plus sin ϕ and cos ϕ, and
// sets the phase shift Δϕ and the amplitude A (and optionally δf and θ0), and, when the
// environment asks for drive channels (shape.outputs above kOutputs), one speed per channel
// for the module's wheels. The
// network's genome is what evolves: Initialize, Mutate and Crossover act on it.
// docs/locomotion.md describes the keys, outputs and the text format.

#include <memory>
#include <string>

#include "evorof/control/evolvable.h"

namespace evorof {

/// Settings of the oscillator and of the mapping from network outputs to it.
struct CpgOptions {
  std::string network = "snn";     ///< type of the embedded network ("snn" or "ann")
  double frequency_hz = 1.0;       ///< base frequency f, Hz
  double amplitude_min_rad = 0.0;  ///< A at the bottom of the output range, rad
  double amplitude_max_rad = 1.0;  ///< A at the top of the output range, rad
  double phase_shift_max_rad = 3.14159265358979323846;  ///< |Δϕ| at the ends of the range, rad
  bool frequency_output = false;                        ///< a third output sets δf
  double frequency_range_hz = 0.5;                      ///< |δf| at the ends of the range, Hz
  bool offset_output = false;                           ///< a further output sets θ0
  double offset_max_rad = 0.5;                          ///< |θ0| at the ends of the range, rad
  double output_min = 0.0;  ///< network output mapped to the bottom of each range
  double output_max = 1.0;  ///< network output mapped to the top of each range

  /// Every option once: [controller] keys, genome text settings and the docs
  /// table (docs/locomotion.md) are made from this (evorof/common/options.h).
  template <class Visitor>
  void Fields(Visitor& v) {
    v.Choice("network_type", network, {"snn", "ann"},
             "the embedded network; its keys go in `[controller.network]`");
    v.Number("frequency_hz", frequency_hz, 0.0, 100.0, "base frequency f, Hz");
    v.Number("amplitude_min_rad", amplitude_min_rad, 0.0, 3.2,
             "amplitude at u₁ = 0, rad (at most `amplitude_max_rad`)");
    v.Number("amplitude_max_rad", amplitude_max_rad, 0.0, 3.2, "amplitude at u₁ = 1, rad");
    v.Number("phase_shift_max_rad", phase_shift_max_rad, 0.0, 4 * 3.14159265358979323846,
             "\\|Δϕ\\| at u₀ = 0 or 1, rad");
    v.Boolean("frequency_output", frequency_output, "a third network output sets δf");
    v.Number("frequency_range_hz", frequency_range_hz, 0.0, 100.0, "\\|δf\\| at the ends, Hz");
    v.Boolean("offset_output", offset_output, "a further network output sets θ₀");
    v.Number("offset_max_rad", offset_max_rad, 0.0, 3.2, "\\|θ₀\\| at the ends, rad");
    v.Number("output_min", output_min, -1e6, 1e6, "network output mapped to u = 0");
    v.Number("output_max", output_max, -1e6, 1e6,
             "network output mapped to u = 1 (above `output_min`)");
  }
};

/// The frequency an oscillation of `amplitude_rad` (at most the joints' half range) can be
/// followed at by joints limited to `shape.joint_speed_rad_s`: `frequency_hz`, or lower where
/// a servo at its velocity limit would reach less than half the amplitude (a triangle wave at
/// speed v and frequency f swings ±v / (4f)), v / (2 A); `frequency_hz` without a limit.
double FollowableFrequency(double frequency_hz, double amplitude_rad, const ControllerShape& shape);

/// Lowers `frequency_hz` (and scales `frequency_range_hz` alike, where given) to the
/// FollowableFrequency of `amplitude_rad` on `shape`, with a warning naming `controller` and
/// both frequencies; nothing when it is followable already.
void FitFrequency(const std::string& controller, double amplitude_rad, const ControllerShape& shape,
                  double& frequency_hz, double* frequency_range_hz = nullptr);

/// What one Brain::Step() writes, in this order (CpgController::kOutputs values, then one
/// per drive channel).
enum CpgOutput : int {
  kCpgTarget = 0,     ///< hinge target A·sin(ϕ + Δϕ) + θ0, rad
  kCpgPhase = 1,      ///< effective phase ϕ + Δϕ wrapped to [0, 2π), rad
  kCpgAmplitude = 2,  ///< A, rad
  kCpgOffset = 3,     ///< θ0, rad
  kCpgDrive = 4,      ///< drive channel k at kCpgDrive + k: a speed, −1..1 of the top speed
};

class CpgController : public Evolvable {
 public:
  static constexpr int kOutputs = 4;
  static constexpr int kMaxDrives = 8;  ///< drive channels at most

  /// Reads the cpg keys of `config` ([controller]) and makes the network from
  /// its [controller.network] table; shape.inputs are the caller's inputs,
  /// shape.outputs kOutputs plus the drive channels (0..kMaxDrives).
  CpgController(ConfigSection& config, const ControllerShape& shape);
  CpgController(const CpgOptions& options, std::unique_ptr<Evolvable> network, int inputs,
                int drives = 0);
  /// Restores a controller from Serialize() text (network types through the factory).
  static std::unique_ptr<CpgController> Load(const std::string& text, const std::string& source);

  std::string type() const override { return "cpg"; }
  void Initialize(Rng& rng) override { network_->Initialize(rng); }
  void Mutate(Rng& rng, bool structural) override { network_->Mutate(rng, structural); }
  std::unique_ptr<Evolvable> Crossover(const Evolvable& other, Rng& rng) const override;
  std::unique_ptr<Evolvable> Clone() const override;
  /// The oscillator with the network's brain: phase ϕ 0; its HandoverState()
  /// is {ϕ}, so a successor continues the phase.
  std::unique_ptr<Brain> MakeBrain() const override;
  bool keeps_time() const override { return true; }
  std::string Serialize() const override;
  std::size_t size() const override { return network_->size(); }
  /// The network's (the oscillator's settings are not evolved).
  std::vector<double> Parameters() const override { return network_->Parameters(); }
  void SetParameters(const std::vector<double>& values) override {
    network_->SetParameters(values);
  }
  ControllerShape shape() const override { return {inputs_, kOutputs + drives_}; }
  int drives() const { return drives_; }

  /// Number of network outputs the options and `drives` channels need (2 to 4, plus drives).
  static int NetworkOutputs(const CpgOptions& options, int drives = 0);

  const CpgOptions& options() const { return options_; }
  Evolvable& network() { return *network_; }
  const Evolvable& network() const { return *network_; }

 private:
  CpgOptions options_;
  std::unique_ptr<Evolvable> network_;
  int inputs_ = 0;
  int drives_ = 0;
};

/// Registers the `cpg` type in `factory` unless it is there already.
void RegisterCpgController(ControllerFactory& factory);

}  // namespace evorof
