#include "evorof/engine/individual.h"

#include "evorof/common/rng.h"

namespace evorof {

std::uint64_t StreamSeed(std::uint64_t run_seed, int island, std::int64_t generation,
                         std::uint64_t individual, SeedPurpose purpose) {
  return DeriveSeed(run_seed,
                    {static_cast<std::uint64_t>(island), static_cast<std::uint64_t>(generation),
                     individual, static_cast<std::uint64_t>(purpose)});
}

Individual Individual::Copy() const {
  Individual copy;
  copy.controller = controller ? controller->Clone() : nullptr;
  copy.id = id;
  copy.generation = generation;
  copy.parents = parents;
  copy.fitness = fitness;
  copy.evaluations = evaluations;
  copy.evaluated = evaluated;
  copy.reevaluation = reevaluation;
  copy.success = success;
  return copy;
}

bool RanksBefore(const Individual& a, const Individual& b) {
  if (a.fitness != b.fitness) return a.fitness > b.fitness;
  return a.id < b.id;
}

}  // namespace evorof
