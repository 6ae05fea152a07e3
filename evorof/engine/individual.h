#pragma once
// An individual of an island: a controller, its birth record and its fitness.

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "evorof/control/evolvable.h"

namespace evorof {

/// Tags of the random streams: DeriveSeed(seed, {island, generation, individual, purpose}).
enum class SeedPurpose : std::uint64_t {
  kInitialize = 1,  ///< making a member of the initial population
  kBreed = 2,       ///< choosing parents and varying one offspring
  kEpisode = 3,     ///< the seed handed to the environment for an episode
  kChampion = 4,    ///< the seed of a champion test
  kReevaluate = 5,  ///< whether a step re-evaluates a member, and which
  kMigrate = 6,     ///< where each island sends its migrants (topology "random")
  kValidate = 7,    ///< the seed of a finalist's validation at the run's end
};

/// The seed of one stream of the run.
std::uint64_t StreamSeed(std::uint64_t run_seed, int island, std::int64_t generation,
                         std::uint64_t individual, SeedPurpose purpose);

struct Individual {
  std::unique_ptr<Evolvable> controller;
  std::uint64_t id = 0;                ///< birth number within its island (0, 1, 2, ...)
  std::int64_t generation = 0;         ///< the generation it was born in
  std::vector<std::uint64_t> parents;  ///< ids of its parents (none for the initial population)
  double fitness = -std::numeric_limits<double>::infinity();
  int evaluations = 0;     ///< evaluations its fitness is the mean of (0: none yet)
  bool evaluated = false;  ///< the evaluation it waits for (as an offspring) is done
  /// An offspring that is a copy of a member (same id) evaluated once more: its fitness
  /// becomes the mean of all its evaluations (tournament `reevaluation`).
  bool reevaluation = false;
  bool success = false;  ///< the task's own success criterion was met

  Individual() = default;
  Individual(Individual&&) = default;
  Individual& operator=(Individual&&) = default;
  /// A deep copy (the controller is cloned).
  Individual Copy() const;
};

/// True when `a` ranks before `b`: higher fitness, then the earlier birth.
bool RanksBefore(const Individual& a, const Individual& b);

}  // namespace evorof
