#pragma once
// The exchange between the ranks that share a run's islands (docs/distributed.md): each rank
// owns a block of islands (IslandOwner); at the points where one process would look at every
// island -- where a batch of episodes ends, after it, at the champion tests, migration, the
// finalists' validation, a checkpoint -- the ranks exchange what the others need as text
// (the frames of rank_messages.h), and rank 0 writes the run's files. A run in one process is
// a group of one rank: every exchange returns this process's own part at once.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/control/evolvable.h"
#include "evorof/engine/island.h"
#include "evorof/engine/run_recorder.h"
#include "evorof/engine/stop_rules.h"
#include "evorof/wrapper/environment.h"

namespace evorof {

/// The processes of a job that share one run, each owning some of its islands
/// (docs/distributed.md): this one's rank among `size`, and the collectives of the job
/// (evorof/engine/distributed.h's, or a test's). Every rank calls them in the same order.
struct RankGroup {
  int rank = 0;
  int size = 1;
  std::string name;  ///< this rank, for the log ("rank R of N on HOST (pid P)")
  /// every rank gets every rank's text, in rank order
  std::function<std::vector<std::string>(const std::string&)> all_gather;
  /// rank 0 gets every rank's text in rank order, the others an empty list
  std::function<std::vector<std::string>(const std::string&)> gather;
  /// every rank gets rank 0's text
  std::function<std::string(const std::string&)> broadcast;
  /// called before an error that every rank throws alike (an evaluation's)
  std::function<void()> error_is_collective;
};

/// The rank that owns island `island` of `islands` among `ranks`: blocks of islands in
/// island order, rank 0 first.
int IslandOwner(int island, int islands, int ranks);

/// The run's best so far (RunSummary's best_fitness, best_island, best_genome_size).
struct BestSoFar {
  double fitness = 0.0;
  int island = -1;
  std::size_t genome_size = 0;
};

class RankExchange {
 public:
  /// One process owning all `islands` islands.
  explicit RankExchange(int islands);

  /// Joins `group` (Engine::SpreadIslands); `load` makes controllers of other ranks' genomes.
  void Join(RankGroup group, ControllerLoader load);
  /// True after Join.
  bool joined() const { return joined_; }
  int ranks() const { return group_.size; }
  /// True on the rank that writes the run's files and reports (rank 0).
  bool leads() const { return group_.rank == 0; }
  bool Owns(int island) const;

  /// Episodes of one agent: of this rank's `own` episodes still to evaluate, how many the
  /// remaining `budget` leaves it after the ranks before it; `jobs` gets every rank's episodes
  /// of the batch (at most the budget).
  std::int64_t AllowedJobs(std::int64_t own, std::int64_t budget, std::int64_t& jobs);
  /// Where the batch ends over every rank (this rank's `cut`, and whether its evaluations
  /// failed with `error`).
  BatchPlan Plan(const BatchCut& cut, bool failed, const std::string& error);
  /// After the islands took in this rank's part of a batch: rank 0 writes every rank's
  /// `rows` (this rank's fitness.csv rows and episodes, framed: AppendRow, AppendEpisode),
  /// changed bests and `champion`; every rank learns the run's best (from `best_before`, the
  /// best before the batch, in rank order), the solution and every island's merge
  /// (`merged`) and population fitness.
  void ShareBatch(std::vector<Island>& islands, RunSummary& summary, std::vector<bool>& merged,
                  const std::string& rows, std::int64_t own_evaluations,
                  std::int64_t evaluations_before, const BestSoFar& best_before,
                  const std::string& champion, std::int64_t generation, RunRecorder& recorder,
                  Environment* environment);
  /// This rank's frame of fitness.csv's `row` and its episode's `record` for rank 0 (ranks
  /// but 0), and of an episode's record of an agent that was not evaluated.
  static void AppendRow(std::string& rows, const EvaluationRow& row, const EpisodeRecord& record);
  static void AppendEpisode(std::string& rows, const EpisodeRecord& record);

  /// The champion tests of a generation: every rank's `last` test and its `solution` (with
  /// the `champion`'s genome), the first that passed in island order becoming everyone's.
  void FirstPassedTest(nlohmann::json& last, nlohmann::json& solution, std::string& champion);
  /// Rank 0's decision for every rank: checkpoint now, interrupted.
  void Decide(bool& checkpoint, bool& interrupted);
  /// Every island's text in island order on rank 0 (empty elsewhere, and when `wanted` is
  /// false in one process).
  std::vector<std::string> IslandTexts(const std::vector<Island>& islands, bool wanted);
  /// Migration along `sources` (MigrationSources), `migrants` from every island.
  void Migrate(std::vector<Island>& islands, int migrants,
               const std::vector<std::vector<int>>& sources);
  /// The finalists' validation: every rank's `entries` (of its own islands) to rank 0, in
  /// rank order, with the chosen bests, which rank 0 writes; true when a best was written.
  bool ShareValidation(std::vector<Island>& islands, nlohmann::json& entries,
                       RunRecorder& recorder);
  /// After a resume: rank 0 keeps the best of every island of the other ranks.
  void GatherBest(const std::vector<Island>& islands);

  /// The best ever of every island (on rank 0 those of every rank; null: none yet).
  std::vector<Evolvable*> AllBest(const std::vector<Island>& islands) const;
  /// The best ever of `island` as this rank knows it (null: none yet).
  const Individual* Best(const Island& island) const;
  /// The mean and best fitness of `island`'s population (another rank's: as its last batch
  /// left it), and whether its last batch filled the generation.
  std::pair<double, double> Fitness(const Island& island) const;
  bool GenerationFull(const Island& island) const;

  /// Announces an error every rank throws alike (an evaluation's).
  void ErrorIsCollective() const;
  /// Counts a batch of `episodes` handed to the wrapper; the time in it goes to evaluating_s.
  void CountBatch(std::size_t episodes);
  double& evaluating_s() { return evaluating_s_; }
  /// The log's last line of a joined rank: its batches, episodes, exchanges.
  void LogTotals() const;

 private:
  /// `island`'s best member as a frame of `message` ("best I"), and with `genome` its
  /// genome text as best/ holds it ("genome I").
  void AppendBest(std::string& message, const Island& island, bool genome) const;
  /// Rank 0: takes in a "best I" frame (the island's best, for AllBest and the summary) or a
  /// "genome I" frame (written by `recorder`); false for a frame of another kind.
  bool TakeBest(const std::string& tag, const std::string& text, RunRecorder& recorder);

  int islands_;
  bool joined_ = false;
  RankGroup group_;
  ControllerLoader load_;
  /// every island's state as the last batch left it (for the islands of other ranks)
  struct IslandState {
    bool merged = false;
    bool generation_full = false;
    double mean = 0.0;
    double best = -std::numeric_limits<double>::infinity();
  };
  std::vector<IslandState> shared_;
  /// rank 0: the best ever of the islands of other ranks (no controller: none yet)
  std::vector<Individual> remote_best_;
  long long bytes_sent_ = 0;   ///< by this rank between ranks
  long long messages_ = 0;     ///< collectives this rank took part in
  double exchange_s_ = 0.0;    ///< in those collectives, waiting included
  long long batches_ = 0;      ///< batches of episodes handed to the wrapper
  long long episodes_ = 0;     ///< episodes in them
  double evaluating_s_ = 0.0;  ///< in the wrapper
};

}  // namespace evorof
