#pragma once
// The `sine` controller: an open-loop oscillator, the baseline an evolved cpg is measured
// against. Its genome is the oscillation itself -- phase φ, amplitude A, offset θ0 and one
// speed per drive channel -- and its brain drives target(t) = A·sin(2πf·t + φ) + θ0, reading
// no input. It writes the cpg's outputs in the cpg's order (evorof/control/cpg_controller.h:
// target, phase, amplitude, offset, drive channels), so an environment that drives a cpg
// drives it the same way; evolving one per module over the same budget as the cpg is the
// tuned open-loop baseline (docs/locomotion.md, "The open-loop baseline").

#include <memory>
#include <string>
#include <vector>

#include "evorof/control/evolvable.h"

namespace evorof {

/// The oscillation's ranges and the mutation of its genes.
struct SineOptions {
  double frequency_hz = 1.0;       ///< f, Hz (not evolved: every module's the same)
  double amplitude_min_rad = 0.0;  ///< A at gene 0, rad
  double amplitude_max_rad = 1.0;  ///< A at gene 1, rad
  bool offset_output = false;      ///< θ0 evolves (else 0)
  double offset_max_rad = 0.5;     ///< |θ0| at the ends of its range, rad
  double mutation_sigma = 0.1;     ///< Gaussian step of a gene, in units of its range
  double mutation_probability = 0.5;  ///< chance that a gene mutates

  /// Every option once ([controller] keys, genome text, docs table; evorof/common/options.h).
  /// The shared names mean what the cpg's mean, so `--set controller.type='"sine"'` on a cpg
  /// experiment keeps its frequency and ranges.
  template <class Visitor>
  void Fields(Visitor& v) {
    v.Number("frequency_hz", frequency_hz, 0.0, 100.0, "frequency f, Hz");
    v.Number("amplitude_min_rad", amplitude_min_rad, 0.0, 3.2,
             "smallest amplitude, rad (at most `amplitude_max_rad`)");
    v.Number("amplitude_max_rad", amplitude_max_rad, 0.0, 3.2, "largest amplitude, rad");
    v.Boolean("offset_output", offset_output, "the offset θ₀ evolves");
    v.Number("offset_max_rad", offset_max_rad, 0.0, 3.2, "\\|θ₀\\| at the ends, rad");
    v.Number("mutation_sigma", mutation_sigma, 0.0, 10.0,
             "Gaussian step of a gene, in units of its range");
    v.Number("mutation_probability", mutation_probability, 0.0, 1.0,
             "chance that a gene mutates");
  }
};

class SineController : public Evolvable {
 public:
  /// Reads the sine keys of `config`; shape.outputs must be the cpg's (4 plus drive channels).
  SineController(ConfigSection& config, const ControllerShape& shape);
  SineController(const SineOptions& options, int inputs, int drives);
  static std::unique_ptr<SineController> Load(const std::string& text, const std::string& source);

  std::string type() const override { return "sine"; }
  void Initialize(Rng& rng) override;
  void Mutate(Rng& rng, bool structural) override;
  std::unique_ptr<Evolvable> Crossover(const Evolvable& other, Rng& rng) const override;
  std::unique_ptr<Evolvable> Clone() const override;
  /// The oscillator at t = 0; HandoverState() is its clock phase 2πf·t, as the cpg's.
  std::unique_ptr<Brain> MakeBrain() const override;
  bool keeps_time() const override { return true; }
  std::string Serialize() const override;
  std::size_t size() const override { return genes_.size(); }
  /// The genes that evolve (the offset's only with `offset_output`); set, the phase wraps
  /// around into [0, 1) and the others are clamped to [0, 1].
  std::vector<double> Parameters() const override;
  void SetParameters(const std::vector<double>& values) override;
  ControllerShape shape() const override;

  /// Genes, each in [0, 1]: phase (× 2π), amplitude, offset, then one per drive channel.
  const std::vector<double>& genes() const { return genes_; }
  double phase_rad() const;
  double amplitude_rad() const;
  double offset_rad() const;
  const SineOptions& options() const { return options_; }

 private:
  SineOptions options_;
  int inputs_ = 0;
  int drives_ = 0;
  std::vector<double> genes_;
};

/// Registers the `sine` type in `factory` unless it is there already.
void RegisterSineController(ControllerFactory& factory);

}  // namespace evorof
