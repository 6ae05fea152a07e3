#pragma once
// The evolutionary engine's run loop: it schedules islands (evorof/engine/island.h), hands
// their offspring to a wrapper as episodes -- one controller per agent, from one island per
// agent when the environment has several -- and feeds the records back to the islands,
// until a stop rule ends the run. Its parts (docs/architecture.md, "The engine"): the stop
// rules (stop_rules.h) decide where a batch of episodes ends and when the run does, the run
// recorder (run_recorder.h) writes the run directory and the checkpoint, the rank exchange
// (rank_exchange.h) shares the islands between the ranks of a job -- one process being a
// job of one rank -- and each island breeds by its selection scheme (selection.h).

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/control/evolvable.h"
#include "evorof/engine/individual.h"
#include "evorof/engine/island.h"
#include "evorof/engine/rank_exchange.h"
#include "evorof/engine/run_directory.h"
#include "evorof/engine/run_recorder.h"
#include "evorof/engine/run_summary.h"
#include "evorof/engine/selection.h"
#include "evorof/engine/stop_rules.h"
#include "evorof/fitness/fitness.h"
#include "evorof/wrapper/wrapper.h"

namespace evorof {

struct EngineSettings {
  std::uint64_t seed = 1;
  int islands = 1;
  int population = 10;  ///< individuals per island (docs/configuration.md "Defaults")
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
  /// at the run's end, the best this many members of each island and its best ever face the
  /// environment's validation; the best by it becomes the island's best (0: off)
  int validated_finalists = 0;
  /// migration every this many generations (0: never), `migrants` per island, along
  /// `migration_topology` (MigrationSources)
  int migration_interval = 0;
  int migrants = 1;
  std::string migration_topology = "ring";
  /// where the islands run, recorded in summary.json: "on-board" (each island on its
  /// own agent) or "off-board" (a central computer); the engine runs both alike
  std::string placement = "off-board";
  /// [run] checkpoint_interval_s: least time between two checkpoints (0: every generation)
  double checkpoint_interval_s = 1.0;

  /// The [stop] keys, each once (evorof/common/options.h; docs/configuration.md's table).
  template <class Visitor>
  void StopFields(Visitor& v) {
    const double inf = std::numeric_limits<double>::infinity();
    v.Number("fitness_threshold", fitness_threshold, -inf, inf,
             "an evaluation with at least this fitness solves the task (`inf`: none) — where the "
             "task has its own success criterion (xor, pole tasks) that must hold too, and for a "
             "task with a champion test (pole_double_nonmarkov) the threshold only admits the "
             "generation's champion to the test, which decides");
    v.Integer("max_evaluations", max_evaluations, 1, 1000000000000,
              "evaluations (one per agent and episode) in all islands together");
    v.Integer("max_generations", max_generations, 1, 1000000000000,
              "generations, the initial population being generation 0");
  }
  /// The [evolution] keys, each once; `islands` and `placement` default to one
  /// island per agent and "on-board" for an environment of several agents.
  template <class Visitor>
  void EvolutionFields(Visitor& v) {
    v.Integer("islands", islands, 1, 1048576,
              "independent populations, each with its own selection and random streams (at most "
              "1024 unless an environment has more agents); an environment of several agents (an "
              "organism's modules) needs one island per agent, which is the default there");
    v.Choice("placement", placement, {"on-board", "off-board"},
             "where the islands run, recorded in summary.json (`evolution`): on the agents "
             "themselves (the default with several agents) or on a central computer; the engine "
             "runs both alike, and no information crosses islands but through the episodes and "
             "migration");
    v.Integer("population", population, 1, 1000000, "individuals per island");
    v.Integer("exploitation_generations", exploitation_generations, 0, 1000000,
              "EANT phases: this many generations of weight-only mutation (0: off) …");
    v.Integer("exploration_generations", exploration_generations, 1, 1000000,
              "… alternating with this many of structural mutation; with 0 exploitation "
              "generations every mutation may change the structure");
    v.Integer("champion_tests", champion_tests, 1, 1000000,
              "tasks with a champion test: how many of each island's best evaluations of a "
              "generation (at or above the threshold) take it at the end of the generation; "
              "champion tests are not counted as evaluations");
    v.Integer("validated_finalists", validated_finalists, 0, 1000000,
              "at the run's end the best this many members of each island's population and its "
              "best ever each face the environment's validation (episodes of their own from "
              "their own seeds, purpose 7; not counted as evaluations); the best by it becomes "
              "the island's best: best/, the summary's islands and `validation`, the final "
              "replay (0: off; for environments with a validation: collision_avoidance)");
    v.Integer("migration_interval", migration_interval, 0, 1000000,
              "migration after every this many generations (0: off): copies of each island's "
              "best `migrants` members replace the worst of the islands `migration_topology` "
              "sends them to; migrants keep their fitness and are not evaluated again");
    v.Integer("migrants", migrants, 1, 1000000,
              "members each island sends per migration (at most `population`)");
    v.Choice("migration_topology", migration_topology, {"ring", "random", "full"},
             "where migrants go: `ring` island i → i+1 (the last → 0); `random` each island to "
             "one other island drawn anew at every migration (from the run seed, purpose 6); "
             "`full` every island to every other; an island receiving from several takes "
             "them in island order in one go, at most `population`");
  }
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
  /// error) written, and the error rethrown. With a run directory and an
  /// environment that is resumable, checkpoint.json is written after the
  /// initial population is bred and at every generation's end.
  RunSummary Run();
  /// Makes Run() continue from `checkpoint` (RunDirectory::ReadCheckpoint of
  /// the run's own directory) instead of starting at generation 0: the files
  /// it then writes are those an uninterrupted run writes. `load` restores
  /// the controllers. Throws evorof::Error when the checkpoint does not fit
  /// this configuration.
  void Resume(nlohmann::json checkpoint, ControllerLoader load);

  /// Shares the run among the ranks of `group`: this one breeds, evaluates and keeps only
  /// the islands it owns (IslandOwner), the others' reach it as text -- emigrants, the
  /// best genomes, the rows of the run directory (only rank 0's directory is written).
  /// The evaluation budget, the stop criteria, migration, champion tests, the files and
  /// the summary are those of one process. For environments of one agent; `load` makes
  /// controllers of the genomes of other ranks. Call on every rank, before Run.
  void SpreadIslands(RankGroup group, ControllerLoader load);

  /// The best individual ever seen on `island` (null before any evaluation; on a rank
  /// that does not own the island, see SpreadIslands, always null).
  const Individual* best(int island) const;
  /// The islands (one per agent of a multi-agent environment).
  const std::vector<Island>& islands() const { return islands_; }

 private:
  bool Structural(std::int64_t generation) const;
  /// Evaluates the islands' unevaluated offspring; the islands whose offspring
  /// are all evaluated merge them. Returns the islands that merged.
  std::vector<bool> EvaluatePending(RunSummary& summary, bool& stop);
  bool EndGeneration(std::int64_t generation, RunSummary& summary);
  GenerationStats Stats(std::int64_t generation, const RunSummary& summary, double seconds) const;
  /// The changed bests of this process's islands to best/ (and the environment told).
  void WriteBest();
  /// validated_finalists: each island's finalists face the environment's validation, and the
  /// best by it becomes the island's best (spread islands: on the owners, then to rank 0).
  void ValidateFinalists(RunSummary& summary);
  void Finish(RunSummary& summary, double seconds);
  void WriteCheckpoint(const RunSummary& summary);
  /// The state of `checkpoint_` into the islands, the summary and the files.
  void Restore(RunSummary& summary);
  /// Where an agent's controller of an episode comes from (index -1: no controller).
  struct Slot {
    int island = 0;
    std::ptrdiff_t index = -1;  ///< into the island's pending()
  };
  /// The next episodes: every island's offspring still to evaluate, cut to the
  /// evaluation budget; slots[job][agent] says whose controller each agent got; `jobs` gets
  /// the episodes of the batch over all ranks.
  std::vector<EvaluationJob> Jobs(std::int64_t evaluations, std::vector<std::vector<Slot>>& slots,
                                  std::int64_t& jobs);
  /// Where this process's part of a batch ends (StopRules): the records, in job order, up to
  /// the first evaluation that solves the task or spends the budget after `evaluations`.
  BatchCut Cut(const std::vector<EpisodeRecords>& records,
               const std::vector<std::vector<Slot>>& slots, std::int64_t evaluations) const;
  /// An episode's fitness for pending()[k] of `island`: the fitness function's, less the
  /// size penalty (before the island averages re-evaluations).
  double EpisodeFitness(const Island& island, std::size_t k, const EpisodeRecord& record) const;

  EngineSettings settings_;
  Wrapper& wrapper_;
  const Evolvable& prototype_;
  StopRules rules_;
  RunRecorder recorder_;
  RankExchange exchange_;
  std::vector<Island> islands_;
  std::function<void(const GenerationStats&)> progress_;
  std::int64_t generation_ = 0;
  nlohmann::json checkpoint_;  ///< to continue from (null: from generation 0)
  ControllerLoader load_;
  double last_checkpoint_s_ = 0.0;  ///< run time of the last checkpoint
};

}  // namespace evorof
