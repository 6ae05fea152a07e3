#pragma once
// The Evolvable interface: a controller's genotype, what the engine evolves.
//
// A controller owns its genome and configuration. The engine never looks
// inside: it initialises, mutates, recombines, clones and serialises
// controllers; environments make a brain from one (MakeBrain, evorof/control/
// brain.h) and step the brain. Controller types are made by name through the
// ControllerFactory, so a new type is added without touching the engine.

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "evorof/common/config_section.h"
#include "evorof/common/registry.h"
#include "evorof/common/rng.h"
#include "evorof/control/brain.h"

namespace evorof {

class Evolvable {
 public:
  virtual ~Evolvable() = default;

  /// The type name the factory knows it by ("ann", "snn", ...).
  virtual std::string type() const = 0;

  /// Makes this a member of the initial population (its configured
  /// initialisation: minimal, hidden-layer, eant...).
  virtual void Initialize(Rng& rng) = 0;
  /// Mutates weights and, when enabled by `structural`, the structure.
  virtual void Mutate(Rng& rng, bool structural) = 0;
  /// A child of this (the fitter parent) and `other` (same type).
  virtual std::unique_ptr<Evolvable> Crossover(const Evolvable& other, Rng& rng) const = 0;
  /// An exact copy, genome and configuration.
  virtual std::unique_ptr<Evolvable> Clone() const = 0;
  /// A fresh (reset) brain running this genome.
  virtual std::unique_ptr<Brain> MakeBrain() const = 0;
  /// True when its brains need the control tick (Brain::Step's dt_s > 0), e.g. an oscillator.
  virtual bool keeps_time() const { return false; }

  /// The genome in its documented text format (docs/genome-format.md).
  virtual std::string Serialize() const = 0;
  /// The real values a search may set directly for this genome's structure (the `cma_es`
  /// selection, docs/configuration.md): a network's link weights, a sine's genes; empty when
  /// the type has none.
  virtual std::vector<double> Parameters() const { return {}; }
  /// Sets the values Parameters() gives (as many, in that order); a value outside its range
  /// is brought into it. Throws std::invalid_argument for a count that does not fit.
  virtual void SetParameters(const std::vector<double>& values) {
    if (!values.empty()) throw std::invalid_argument(type() + ": no parameters to set");
  }

  /// Number of genes, reported as the network size.
  virtual std::size_t size() const = 0;
  virtual ControllerShape shape() const = 0;
};

/// Makes controllers of one type from its configuration section.
/// The maker reads its keys from `config` (the experiment's [controller]
/// table); the caller calls config.Finish() afterwards.
using ControllerMaker =
    std::function<std::unique_ptr<Evolvable>(ConfigSection& config, const ControllerShape& shape)>;
/// Restores a controller of one type from its serialised genome text;
/// `source` names the file for error messages.
using ControllerLoader =
    std::function<std::unique_ptr<Evolvable>(const std::string& text, const std::string& source)>;

/// What the factory knows of one controller type.
struct ControllerType {
  ControllerMaker make;
  ControllerLoader load;
};

/// The registry of controller types, by name.
class ControllerFactory : public Registry<ControllerType> {
 public:
  /// The registry with every built-in type.
  static ControllerFactory& Instance();

  /// A prototype controller of `type` configured from `config`; throws
  /// evorof::Error for an unknown type or bad keys. Keys that only another type reads (left
  /// in the table when `--set controller.type=...` switched the type) are ignored, with a note
  /// on stderr.
  std::unique_ptr<Evolvable> Make(const std::string& type, ConfigSection& config,
                                  const ControllerShape& shape) const;
  /// The keys the makers of every other type read (each run on an empty section).
  std::vector<std::string> KeysOfOtherTypes(const std::string& type,
                                            const ControllerShape& shape) const;
  /// True while KeysOfOtherTypes runs the makers: a maker warns of nothing then.
  static bool CollectingKeys();
  /// A controller restored from a genome file's text; the type is read from
  /// the text's header line.
  std::unique_ptr<Evolvable> Load(const std::string& text, const std::string& source) const;

 private:
  ControllerFactory() : Registry("controller type") {}
};

/// Registers controller type T as `name` unless the factory has it: made by
/// T(config, shape), restored by T::Load(text, source).
template <class T>
void RegisterControllerType(ControllerFactory& factory, const std::string& name) {
  if (factory.Has(name)) return;
  factory.Register(
      name,
      {[](ConfigSection& config, const ControllerShape& shape) -> std::unique_ptr<Evolvable> {
         return std::make_unique<T>(config, shape);
       },
       [](const std::string& text, const std::string& source) -> std::unique_ptr<Evolvable> {
         return T::Load(text, source);
       }});
}

}  // namespace evorof
