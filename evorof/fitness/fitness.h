#pragma once
// Fitness functions by name: what an episode's record is worth.
//
// An environment records what happened in an episode (EpisodeRecord); the
// fitness function chosen in [fitness] function turns it into one number
// (higher is better). docs/configuration.md lists the names.

#include <functional>
#include <string>
#include <vector>

#include "evorof/wrapper/environment.h"

namespace evorof {

using FitnessFunction = std::function<double(const EpisodeRecord& record)>;

/// The fitness function called `name`; throws evorof::Error for an unknown name.
FitnessFunction FitnessByName(const std::string& name);

/// Every registered name, sorted.
std::vector<std::string> FitnessNames();

/// NEAT's XOR fitness (4 - sum |error|)^2 over the four cases.
double XorNeatFitness(const EpisodeRecord& record);
/// Gruau's damping fitness for the double pole without velocities:
/// 0.1 t/1000 + 0.9 * 0.75 / damping_sum when t > 100, else 0.1 t/1000.
double GruauDampingFitness(const EpisodeRecord& record);

}  // namespace evorof
