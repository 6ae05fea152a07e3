#pragma once
// Fitness functions by name: what an episode's record is worth.
//
// An environment records what happened in an episode for each agent
// (EpisodeRecord); the fitness function chosen in [fitness] function turns it
// into one number (higher is better). Functions are registered by name like
// environments; `metric:NAME` is the record's metric NAME.
// docs/configuration.md lists the names.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "evorof/wrapper/environment.h"

namespace evorof {

using FitnessFunction = std::function<double(const EpisodeRecord& record)>;

/// The registry of fitness functions, by name; the built-in ones are registered on first use.
class FitnessRegistry {
 public:
  static FitnessRegistry& Instance();
  /// Adds (or replaces) the function called `name`.
  void Register(const std::string& name, FitnessFunction function);
  bool Has(const std::string& name) const;
  /// Every registered name, sorted.
  std::vector<std::string> Names() const;
  /// The function called `name`, or `metric:NAME` (the record's metric NAME,
  /// -inf when the record has none); throws evorof::Error for an unknown name.
  FitnessFunction Get(const std::string& name) const;

 private:
  FitnessRegistry();
  std::vector<std::pair<std::string, FitnessFunction>> entries_;
};

/// FitnessRegistry::Instance().Get(name).
FitnessFunction FitnessByName(const std::string& name);

/// Every registered name, sorted.
std::vector<std::string> FitnessNames();

/// NEAT's XOR fitness (4 - sum |error|)^2 over the four cases.
double XorNeatFitness(const EpisodeRecord& record);
/// Gruau's damping fitness for the double pole without velocities:
/// 0.1 t/1000 + 0.9 * 0.75 / damping_sum when t > 100, else 0.1 t/1000.
double GruauDampingFitness(const EpisodeRecord& record);

}  // namespace evorof
