#include "evorof/engine/run_summary.h"

#include <algorithm>
#include <cmath>

namespace evorof {

std::pair<double, double> MeanAndBest(const std::vector<Individual>& population) {
  double sum = 0.0, best = -std::numeric_limits<double>::infinity();
  std::size_t n = 0;
  for (const Individual& ind : population) {
    if (!ind.evaluated || !std::isfinite(ind.fitness)) continue;
    sum += ind.fitness;
    best = std::max(best, ind.fitness);
    ++n;
  }
  return {n ? sum / static_cast<double>(n) : 0.0, best};
}

nlohmann::json FiniteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json RunSummary::ToJson(std::uint64_t seed) const {
  nlohmann::json j;
  j["evaluations"] = evaluations;
  j["generations"] = generations;
  j["solved"] = solved;
  j["best_fitness"] = FiniteOrNull(best_fitness);
  j["seed"] = seed;
  j["wall_time_s"] = wall_time_s;
  j["best_island"] = best_island;
  j["best_genome_size"] = best_genome_size;
  j["solved_at_evaluation"] = solved_at_evaluation;
  j["stop_reason"] = stop_reason;
  if (!solution.is_null()) j["solution"] = solution;
  if (!champion_test.is_null()) j["champion_test"] = champion_test;
  if (!validation.is_null()) j["validation"] = validation;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < islands.size(); ++i) {
    list.push_back({{"island", i},
                    {"best_fitness", islands[i].fitness},
                    {"best_individual", islands[i].individual},
                    {"genome_size", islands[i].genome_size}});
  }
  j["islands"] = list;
  j["selection"] = selection;
  j["evolution"] = placement;
  for (const auto& [key, value] : environment.items()) j[key] = value;
  if (!error.empty()) j["error"] = error;
  return j;
}

}  // namespace evorof
