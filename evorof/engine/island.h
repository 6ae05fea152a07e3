#pragma once
// An island: one population evolving on its own -- its members, the offspring
// waiting for evaluation, its selection scheme, birth numbers, the best member
// ever and the generation's champion candidates. The engine schedules islands
// (one per agent of a multi-agent environment, or as many as configured);
// nothing crosses islands but migrants and what the episodes carry.
//
// An island is serialisable to text between generations (docs/run-directory.md,
// "Island text"): enough to continue it exactly.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "evorof/control/evolvable.h"
#include "evorof/engine/individual.h"
#include "evorof/engine/selection.h"

namespace evorof {

class Island {
 public:
  /// Island number `index` of `size` members bred by `selection`.
  Island(int index, int size, std::unique_ptr<Selection> selection);

  int index() const { return index_; }
  int size() const { return size_; }
  const Selection& selection() const { return *selection_; }
  /// The evaluated members (empty before the first generation is evaluated).
  const std::vector<Individual>& population() const { return population_; }
  /// Offspring bred, waiting for (or in) evaluation.
  std::vector<Individual>& pending() { return pending_; }
  const std::vector<Individual>& pending() const { return pending_; }
  std::uint64_t next_id() const { return next_id_; }
  /// Births counted towards the generation in progress.
  std::int64_t births_in_generation() const { return births_in_generation_; }

  /// Generation 0: `size` clones of `prototype`, each initialised from its own stream.
  void Initialize(const Evolvable& prototype, std::uint64_t run_seed);
  /// Indices into pending() of the members still to evaluate, in order.
  std::vector<std::size_t> Unevaluated() const;
  /// The fitness pending()[k] gets from Accept(k, fitness, ...), without accepting it.
  double AcceptedFitness(std::size_t k, double fitness) const;
  /// The evaluation of pending()[k]: its fitness (NaN counts as -inf) and success; a
  /// re-evaluated member's fitness becomes the mean of its evaluations. Returns true when it
  /// is the island's best ever (or is the best, re-evaluated).
  bool Accept(std::size_t k, double fitness, bool success);
  /// True when every pending member has been evaluated.
  bool ready() const;
  /// The evaluated offspring join the population (the selection scheme decides how).
  void Merge();
  /// True when this generation's births are complete (every step for generational selection).
  bool GenerationFull() const;
  /// Starts the birth count of the next generation (steady state: surplus births carry over).
  void NextGeneration();
  /// The offspring evaluated next, born in `generation`.
  void Breed(std::uint64_t run_seed, std::int64_t generation, bool structural);

  /// Copies of the best `count` members.
  std::vector<Individual> Emigrants(int count) const;
  /// The migrants replace the worst members (all chosen before the first
  /// arrives); they keep their fitness and get this island's next birth numbers.
  void Immigrate(std::vector<Individual> migrants);

  /// The best member ever evaluated (null before the first evaluation); with re-evaluation,
  /// the best by the mean of its evaluations so far.
  const Individual* best() const { return best_.controller ? &best_ : nullptr; }
  /// Makes a copy of `chosen` the island's best (as chosen by a validation at the run's end).
  void ChooseBest(const Individual& chosen);
  /// True once after the best changed (to write it out).
  bool TakeBestChanged();
  /// Keeps `individual` among the generation's best `limit` champion candidates.
  void KeepCandidate(const Individual& individual, int limit);
  /// The generation's champion candidates, best first; the list is emptied.
  std::vector<Individual> TakeCandidates();

  /// The island as text (between generations: no champion candidates).
  std::string Serialize() const;
  /// Restores an island from Serialize() text; `selection` must be the scheme
  /// it was made with. Throws evorof::Error naming `source` and the line.
  static Island Deserialize(const std::string& text, const std::string& source,
                            std::unique_ptr<Selection> selection, const ControllerLoader& load);
  /// Replaces this island's state by Serialize() text of the same island (same
  /// index and size), keeping its selection scheme. Throws like Deserialize.
  void Restore(const std::string& text, const std::string& source, const ControllerLoader& load);

 private:
  int index_;
  int size_;
  std::unique_ptr<Selection> selection_;
  std::vector<Individual> population_;
  std::vector<Individual> pending_;
  std::uint64_t next_id_ = 0;
  std::int64_t births_in_generation_ = 0;
  Individual best_;
  bool best_changed_ = false;
  bool best_revised_ = false;  ///< a re-evaluation changed the best's fitness (until Merge)
  std::vector<Individual> candidates_;
};

/// Members as text (a migration's emigrants between processes): "members N" and the members
/// as in the island text; DeserializeMembers reads it back (throws evorof::Error naming
/// `source` and the line).
std::string SerializeMembers(const std::vector<Individual>& members);
std::vector<Individual> DeserializeMembers(const std::string& text, const std::string& source,
                                           const ControllerLoader& load);

/// Ring migration: copies of the best `migrants` members of island i replace
/// the worst members of island (i + 1) mod n, all chosen before any island changes.
void MigrateRing(std::vector<Island>& islands, int migrants);

/// Where the migrants of a migration after `generation` go: for every island, the islands
/// it receives from, in island order. `topology` "ring": from i - 1 (island 0 from the
/// last); "full": from every other island; "random": every island sends to one other island
/// drawn from the run's stream StreamSeed(run_seed, 0, generation, 0, kMigrate), the same
/// whatever runs the islands.
std::vector<std::vector<int>> MigrationSources(int islands, const std::string& topology,
                                               std::uint64_t run_seed, std::int64_t generation);
/// Migration: every island's best `migrants` members are chosen before any island changes;
/// then each island takes copies of the emigrants of its `sources` (MigrationSources), in
/// that order, in one Immigrate (at most its population).
void Migrate(std::vector<Island>& islands, int migrants,
             const std::vector<std::vector<int>>& sources);

}  // namespace evorof
