#pragma once
// The evolutionary engine: islands of individuals, evaluated through a
// wrapper, bred by a selection scheme, until a stop criterion is reached.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/control/evolvable.h"
#include "evorof/engine/individual.h"
#include "evorof/engine/run_directory.h"
#include "evorof/engine/selection.h"
#include "evorof/fitness/fitness.h"
#include "evorof/wrapper/wrapper.h"

namespace evorof {

struct EngineSettings {
  std::uint64_t seed = 1;
  int islands = 1;
  int population = 50;  ///< individuals per island
  /// EANT phases: `exploitation_generations` of weight-only mutation
  /// alternating with `exploration_generations` of structural mutation;
  /// 0 exploitation generations: always structural.
  int exploitation_generations = 0;
  int exploration_generations = 1;
  double fitness_threshold = std::numeric_limits<double>::infinity();
  std::int64_t max_evaluations = 100000;
  std::int64_t max_generations = 10000;
  FitnessFunction fitness;    ///< record -> fitness
  double size_penalty = 0.0;  ///< subtracted per gene from the fitness
  /// how many of each island's best evaluations of a generation (at or above
  /// the fitness threshold) face the environment's champion test, if it has
  /// one, at the end of that generation
  int champion_tests = 1;
  /// ring migration every this many generations (0: never), `migrants` per island
  int migration_interval = 0;
  int migrants = 1;
};

/// What the progress line shows, once per generation.
struct GenerationStats {
  std::int64_t generation = 0;
  std::int64_t evaluations = 0;
  double best = 0.0;                ///< best fitness so far, over all islands
  std::vector<double> island_mean;  ///< mean fitness of each island's population
  std::vector<double> island_best;  ///< best fitness in each island's population
  double evaluations_per_second = 0.0;
};

struct RunSummary {
  std::int64_t evaluations = 0;
  std::int64_t generations = 0;
  bool solved = false;
  double best_fitness = -std::numeric_limits<double>::infinity();
  int best_island = -1;
  std::size_t best_genome_size = 0;
  std::int64_t solved_at_evaluation = 0;  ///< 0 when not solved
  std::string stop_reason;       ///< fitness_threshold, max_evaluations, max_generations, error
  nlohmann::json champion_test;  ///< details of the last champion test, if any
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

  nlohmann::json ToJson(std::uint64_t seed) const;
};

class Engine {
 public:
  /// One selection scheme per island; `prototype` is cloned for every member
  /// of the initial population; `directory` may be null (no files written).
  Engine(EngineSettings settings, std::vector<std::unique_ptr<Selection>> selections,
         Wrapper& wrapper, const Evolvable& prototype, RunDirectory* directory);

  void set_progress(std::function<void(const GenerationStats&)> progress) {
    progress_ = std::move(progress);
  }

  /// Evolves until a stop criterion is reached. An evorof::Error from the
  /// wrapper stops the run: rows so far are flushed, the summary (with the
  /// error) written, and the error rethrown.
  RunSummary Run();

  /// The best individual ever seen on `island` (null before any evaluation).
  const Individual* best(int island) const;

 private:
  struct IslandState {
    std::unique_ptr<Selection> selection;
    std::vector<Individual> population;
    std::vector<Individual> pending;  ///< bred, waiting for evaluation
    std::uint64_t next_id = 0;
    std::int64_t births_in_generation = 0;
    Individual best;  ///< best ever (controller null before the first evaluation)
    bool best_changed = false;
    /// the generation's best evaluations at or above the threshold, best first
    /// (at most champion_tests), for the champion test
    std::vector<Individual> candidates;
  };

  bool Structural(std::int64_t generation) const;
  void EvaluatePending(RunSummary& summary, bool& stop);
  void KeepCandidate(IslandState& island, const Individual& individual) const;
  bool EndGeneration(std::int64_t generation, RunSummary& summary);
  GenerationStats Stats(std::int64_t generation, const RunSummary& summary, double seconds) const;
  void WriteBest();
  void Finish(RunSummary& summary, double seconds);

  EngineSettings settings_;
  Wrapper& wrapper_;
  const Evolvable& prototype_;
  RunDirectory* directory_;
  std::vector<IslandState> islands_;
  std::function<void(const GenerationStats&)> progress_;
  std::int64_t generation_ = 0;
};

}  // namespace evorof
