#pragma once
// What a run comes to: the summary written as summary.json (docs/run-directory.md) and the
// per-generation figures of the progress line and generations.csv.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/engine/individual.h"

namespace evorof {

/// `v` as JSON, null when it is not finite (summary.json, checkpoint.json).
nlohmann::json FiniteOrNull(double v);

/// What the progress line shows, once per generation.
struct GenerationStats {
  std::int64_t generation = 0;
  std::int64_t evaluations = 0;
  double best = 0.0;                ///< best fitness so far, over all islands
  std::vector<double> island_mean;  ///< mean fitness of each island's population
  std::vector<double> island_best;  ///< best fitness in each island's population
  double evaluations_per_second = 0.0;
};

/// Mean and best fitness over the evaluated members with a finite fitness
/// (0 and -inf when there are none).
std::pair<double, double> MeanAndBest(const std::vector<Individual>& population);

struct RunSummary {
  std::int64_t evaluations = 0;
  std::int64_t generations = 0;
  bool solved = false;
  double best_fitness = -std::numeric_limits<double>::infinity();
  int best_island = -1;
  std::size_t best_genome_size = 0;
  std::int64_t solved_at_evaluation = 0;  ///< 0 when not solved
  /// fitness_threshold, max_evaluations, max_generations, no_agents (every agent
  /// stopped taking part), interrupted or error
  std::string stop_reason;
  nlohmann::json champion_test;  ///< details of the last champion test, if any
  /// per island, the finalists' validation (validated_finalists): the chosen and the best
  /// ever's individual and score; null without validation
  nlohmann::json validation;
  /// the individual that solved the task (island, individual, fitness,
  /// genome_size), saved as best/champion.genome; null when not solved
  nlohmann::json solution;
  double wall_time_s = 0.0;
  std::string error;  ///< the error that stopped the run, if any
  struct IslandBest {
    double fitness = 0.0;
    std::uint64_t individual = 0;
    std::size_t genome_size = 0;
  };
  std::vector<IslandBest> islands;  ///< best ever per island
  std::string selection;            ///< the selection scheme's name
  std::string placement;            ///< EngineSettings::placement
  /// what the environment reported on the best controllers (Environment::FinishRun)
  nlohmann::json environment = nlohmann::json::object();

  nlohmann::json ToJson(std::uint64_t seed) const;
};

}  // namespace evorof
