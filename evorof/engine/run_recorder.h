#pragma once
// The run recorder: everything a run writes to its run directory (docs/run-directory.md) --
// the rows of fitness.csv and generations.csv, best/, the champion, summary.json -- and its
// checkpoint, written and read back. Without a directory (a test's run, or a rank other than
// 0 of spread islands) it writes nothing.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/engine/island.h"
#include "evorof/engine/run_directory.h"
#include "evorof/engine/run_summary.h"
#include "evorof/wrapper/environment.h"

namespace evorof {

/// What a checkpoint holds besides the islands' texts (RunRecorder::ReadCheckpoint).
struct CheckpointState {
  std::int64_t generation = 0;  ///< the generation the run continues with
  std::int64_t generations = 0;
  std::int64_t evaluations = 0;
  double best_fitness = 0.0;
  int best_island = -1;
  std::size_t best_genome_size = 0;
  nlohmann::json champion_test;
  nlohmann::json files;        ///< the lengths of fitness.csv and generations.csv
  nlohmann::json environment;  ///< Environment::RunState
  std::vector<std::string> islands;
};

class RunRecorder {
 public:
  /// Writes into `directory` (may be null: nothing written).
  explicit RunRecorder(RunDirectory* directory) : directory_(directory) {}

  bool writes() const { return directory_ != nullptr; }
  /// The run directory's path ("" without one).
  std::string path() const { return directory_ ? directory_->path() : std::string(); }

  /// A new run: fitness.csv begun with the environment's metric columns.
  void BeginRun(const std::vector<std::string>& metric_names);
  /// The row of fitness.csv of member `ind` of `island` evaluated in `record`, as the
  /// run's `evaluation`-th evaluation.
  static EvaluationRow Row(std::int64_t evaluation, int island, const Individual& ind,
                           const EpisodeRecord& record);
  void Evaluation(const EvaluationRow& row);
  void Generation(const GenerationStats& stats);
  /// best/champion.genome
  void Champion(const std::string& genome_text);
  /// best/island-N.genome
  void Best(int island, const std::string& genome_text);
  /// The best of every island of `islands` that `owns` and whose best changed since it was
  /// last written; true when one was.
  template <class Owns>
  bool ChangedBest(std::vector<Island>& islands, const Owns& owns) {
    if (!directory_) return false;
    bool changed = false;
    for (Island& island : islands) {
      if (!owns(island.index()) || !island.TakeBestChanged()) continue;
      Best(island.index(), island.best()->controller->Serialize());
      changed = true;
    }
    return changed;
  }
  /// Pushes the rows written so far to the files.
  void Flush();
  void Summary(const RunSummary& summary, std::uint64_t seed);

  /// checkpoint.json: the run's counts in `summary`, the generation it continues with, the
  /// environment's run state and every island's text (in island order).
  void WriteCheckpoint(std::uint64_t seed, std::int64_t generation, const RunSummary& summary,
                       const nlohmann::json& environment_state,
                       const std::vector<std::string>& islands);
  /// A checkpoint's fields, each checked against a run of `seed` and `islands` islands before
  /// any is used: an edited or foreign checkpoint is one evorof::Error naming the file and the
  /// field (`source`), never a run continued from nonsense.
  static CheckpointState ReadCheckpoint(const nlohmann::json& checkpoint, std::uint64_t seed,
                                        std::size_t islands, const std::string& source);
  /// Continues fitness.csv and generations.csv at the checkpoint's lengths.
  void Resume(const std::vector<std::string>& metric_names, const nlohmann::json& files);

 private:
  RunDirectory* directory_;
};

}  // namespace evorof
