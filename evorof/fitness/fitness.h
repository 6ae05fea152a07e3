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

#include "evorof/common/registry.h"
#include "evorof/wrapper/environment.h"

namespace evorof {

using FitnessFunction = std::function<double(const EpisodeRecord& record)>;

/// The registry of fitness functions, by name; the built-in ones are registered on first use.
class FitnessRegistry : public Registry<FitnessFunction> {
 public:
  static FitnessRegistry& Instance();
  /// The function called `name`, or `metric:NAME` (the record's metric NAME, -inf when the
  /// record has none); throws evorof::Error at `where`, listing the names, for an unknown name.
  FitnessFunction Function(const std::string& name, const SourceLocation& where = {}) const;

 private:
  FitnessRegistry();
};

/// FitnessRegistry::Instance().Function(name, where).
FitnessFunction FitnessByName(const std::string& name, const SourceLocation& where = {});

/// NEAT's XOR fitness (4 - sum |error|)^2 over the four cases.
double XorNeatFitness(const EpisodeRecord& record);
/// Gruau's damping fitness for the double pole without velocities:
/// 0.1 t/1000 + 0.9 * 0.75 / damping_sum when t > 100, else 0.1 t/1000.
double GruauDampingFitness(const EpisodeRecord& record);

}  // namespace evorof
