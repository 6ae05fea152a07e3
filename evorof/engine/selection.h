#pragma once
// Selection schemes by name: how an island makes its next offspring.
//
// generational: the whole population is evaluated, then the next generation is
//   bred: the best `elites` survive unchanged, every other member is the child
//   of parents drawn from the best `parent_fraction` (with `crossover_rate`
//   through crossover when `mating` is on), then mutated.
// tournament: steady state: `offspring` children at a time, each from one
//   tournament-selected parent (two with mating), mutated and evaluated; a
//   child replaces the worst member when it is fitter. With `reevaluation` > 0,
//   a step may instead evaluate a tournament-selected member once more, whose
//   fitness becomes the mean of its evaluations (noisy, on-line evaluations), and
//   the island's best can be required to have `best_evaluations` of them.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "evorof/common/config_section.h"
#include "evorof/common/registry.h"
#include "evorof/control/evolvable.h"
#include "evorof/engine/individual.h"

namespace evorof {

/// The keys of `generational` selection ([selection]), each once (evorof/common/options.h).
struct GenerationalOptions {
  double parent_fraction = 0.5;
  int elites = 1;
  bool mating = true;
  double crossover_rate = 0.5;
  template <class Visitor>
  void Fields(Visitor& v) {
    v.Number("parent_fraction", parent_fraction, 0.0, 1.0,
             "share of the ranked population allowed to parent (at least one)");
    v.Integer("elites", elites, 0, 1000000,
              "best individuals copied unchanged into the next generation (below `population`)");
    v.Boolean("mating", mating, "children may have two parents");
    v.Number("crossover_rate", crossover_rate, 0.0, 1.0,
             "with mating: chance a child is a crossover of two different parents (the fitter "
             "first), else a copy of one");
  }
};

/// The keys of `tournament` (steady-state) selection ([selection]), each once.
struct TournamentOptions {
  int tournament_size = 2;
  bool mating = false;
  int offspring = 1;
  double reevaluation = 0.0;
  int best_evaluations = 1;
  template <class Visitor>
  void Fields(Visitor& v) {
    v.Integer("tournament_size", tournament_size, 1, 1000000,
              "members drawn (with replacement) per tournament, at most `population`; the "
              "fittest wins");
    v.Boolean("mating", mating, "two parents per child, crossed over");
    v.Integer("offspring", offspring, 1, 1000000,
              "children per island per step, at most `population` (evaluated together: with "
              "several workers, more in parallel)");
    v.Number("reevaluation", reevaluation, 0.0, 1.0,
             "chance that an offspring slot re-evaluates a tournament-selected member instead "
             "of a new child; the member's fitness becomes the mean of its evaluations");
    v.Integer("best_evaluations", best_evaluations, 1, 1000000,
              "with `reevaluation`: the island's best (reported, written to best/, replayed) "
              "is the best by mean among the members evaluated at least this often; a member "
              "evaluated fewer times ranks below every one that was");
  }
};

/// What a scheme needs to breed: where the random streams come from, and
/// whether structural mutation is allowed (EANT exploration) or not.
struct BreedContext {
  std::uint64_t run_seed = 0;
  int island = 0;
  std::int64_t generation = 0;  ///< the generation the offspring are born in
  bool structural = true;
  std::uint64_t* next_id = nullptr;  ///< the island's birth counter
  std::int64_t births = 0;           ///< births (offspring slots) so far in this generation
};

class Selection {
 public:
  virtual ~Selection() = default;
  virtual std::string name() const = 0;
  /// True when every step breeds a whole generation.
  virtual bool generational() const = 0;
  /// The offspring to evaluate next, bred from the evaluated `population`.
  virtual std::vector<Individual> Breed(const std::vector<Individual>& population,
                                        BreedContext& context) = 0;
  /// Puts the evaluated `offspring` into `population`.
  virtual void Merge(std::vector<Individual>& population, std::vector<Individual> offspring) = 0;
  /// Evaluations a member needs before it can be the island's best (BestBefore).
  virtual int best_evaluations() const { return 1; }
  /// The scheme's own state between generations, as text (part of the island text, so of a
  /// checkpoint; empty: none).
  virtual std::string SaveState() const { return {}; }
  /// Continues from SaveState() text ("" : none), restoring its controllers with `load`.
  /// Throws evorof::Error naming `source` for a text that is not this scheme's state.
  virtual void RestoreState(const std::string& text, const std::string& source,
                            const ControllerLoader& load);
};

/// The `generational` scheme (for a scheme built on it, as `cma_es` is).
std::unique_ptr<Selection> MakeGenerationalSelection(const GenerationalOptions& options);

/// True when `a` is a better choice of the island's best than `b`: a member evaluated at
/// least `evaluations` times before one evaluated fewer times, else the fitter.
bool BestBefore(const Individual& a, const Individual& b, int evaluations);

/// Makes a scheme with its keys read from `config` (the [selection] table) for islands of
/// `population_size` members.
using SelectionMaker =
    std::function<std::unique_ptr<Selection>(ConfigSection& config, int population_size)>;

/// The registry of selection schemes, by name; "generational" and "tournament" are
/// registered on first use.
class SelectionRegistry : public Registry<SelectionMaker> {
 public:
  static SelectionRegistry& Instance();

 private:
  SelectionRegistry();
};

/// The scheme called `name` (SelectionRegistry) with its keys read from `config` (the
/// [selection] table). Throws evorof::Error at `config`'s `type` for an unknown name.
std::unique_ptr<Selection> MakeSelection(const std::string& name, ConfigSection& config,
                                         int population_size);

/// The members of `population` best first (RanksBefore; stable among equals).
std::vector<const Individual*> Ranked(const std::vector<Individual>& population);

/// A child of `first` (and `second`, when not null, by crossover with the
/// fitter one first), mutated; born in context.generation with the next id.
Individual MakeChild(const Individual& first, const Individual* second, Rng& rng,
                     BreedContext& context);

}  // namespace evorof
