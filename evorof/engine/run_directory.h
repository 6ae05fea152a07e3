#pragma once
// The run directory (docs/run-directory.md): config.toml, fitness.csv,
// generations.csv, best/, summary.json, log.txt.

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "evorof/common/files.h"

namespace evorof {

struct Metric;  // evorof/wrapper/environment.h

/// One row of fitness.csv.
struct EvaluationRow {
  std::int64_t evaluation = 0;  ///< 1-based count over the run
  std::int64_t generation = 0;
  int island = 0;
  std::uint64_t individual = 0;  ///< birth number within the island
  std::string parents;           ///< parent ids joined by ';', empty for the initial population
  double fitness = 0.0;
  std::size_t genome_size = 0;
  /// the episode's named metrics for this agent (columns after genome_size); may be null
  const std::vector<Metric>* metrics = nullptr;
};

/// What a new RunDirectory does with a directory that already holds a run (a config.toml,
/// fitness.csv, checkpoint.json or summary.json).
enum class ExistingRun {
  kRefuse,   ///< throws evorof::Error naming --force and --resume
  kReplace,  ///< removes the run files first (RunDirectory::kRunFiles, every .csv, best/)
};

class RunDirectory {
 public:
  /// Creates `path`, takes its lock (DirectoryLock: one writer per run directory, held while
  /// this object lives), makes path/best and opens fitness.csv. Throws evorof::Error when it
  /// cannot, when another process writes `path`, or when `path` holds a run and `existing` is
  /// kRefuse.
  explicit RunDirectory(std::string path, ExistingRun existing = ExistingRun::kRefuse);
  /// Opens the existing run directory `path` to continue it and takes its lock: nothing is
  /// replaced until ResumeEvaluations. Throws evorof::Error when it is not one or when another
  /// process writes it.
  static RunDirectory Existing(std::string path);
  /// `base` when it holds no run, else the first of base-2, base-3, ... that holds none:
  /// default run directories that never collide.
  static std::string UnusedPath(const std::string& base);
  RunDirectory(RunDirectory&&) = default;
  ~RunDirectory();

  const std::string& path() const { return path_; }
  std::string log_path() const { return path_ + "/log.txt"; }

  void WriteConfig(const toml::table& resolved);
  /// Starts fitness.csv (anew) with a column per metric after the standard ones.
  void BeginEvaluations(const std::vector<std::string>& metric_names);
  void AppendEvaluation(const EvaluationRow& row);
  /// Rows of generations.csv: per island the population's mean and best
  /// fitness at the end of `generation`, and the best so far over all islands.
  void AppendGeneration(std::int64_t generation, std::int64_t evaluations,
                        const std::vector<double>& island_mean,
                        const std::vector<double>& island_best, double best_ever);
  /// Pushes the rows written so far to the file.
  void Flush();  // throws evorof::Error "cannot write FILE: reason"
  /// The byte lengths of fitness.csv and generations.csv now (after Flush), for a checkpoint.
  nlohmann::json FileLengths();
  /// Continues fitness.csv and generations.csv from the lengths FileLengths gave
  /// (rows written after them are dropped). Throws evorof::Error when a file is shorter.
  void ResumeEvaluations(const std::vector<std::string>& metric_names,
                         const nlohmann::json& lengths);
  /// checkpoint.json, replaced atomically.
  void WriteCheckpoint(const nlohmann::json& checkpoint);
  /// checkpoint.json of the run directory `path`, or null when there is none.
  /// Throws evorof::Error naming the file when it is not a checkpoint.
  static nlohmann::json ReadCheckpoint(const std::string& path);
  /// True when `summary` (a summary.json) is of a run that ended: not one stopped by an error
  /// or interrupted (Ctrl-C, SIGTERM), which --resume continues.
  static bool Finished(const nlohmann::json& summary);
  /// best/island-N.genome
  void WriteBest(int island, const std::string& genome_text);
  /// best/champion.genome: the individual that solved the task
  void WriteChampion(const std::string& genome_text);
  void WriteSummary(const nlohmann::json& summary);
  /// WriteSummary has written summary.json.
  bool summary_written() const { return summary_written_; }

  /// The files of a run besides the CSV files and best/.
  static constexpr const char* kRunFiles[] = {"config.toml", "checkpoint.json", "summary.json",
                                              "log.txt"};

 private:
  void WriteFile(const std::string& name, const std::string& text);

  struct ExistingTag {};
  RunDirectory(std::string path, ExistingTag);

  std::string path_;
  DirectoryLock lock_;
  std::ofstream fitness_;
  std::ofstream generations_;
  std::vector<std::string> metric_names_;
  bool summary_written_ = false;
};

}  // namespace evorof
