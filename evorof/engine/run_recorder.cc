#include "evorof/engine/run_recorder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "evorof/common/error.h"
#include "evorof/common/options.h"

namespace evorof {
namespace {

constexpr const char* kCheckpointFormat = "evorof-checkpoint 1";

}  // namespace

void RunRecorder::BeginRun(const std::vector<std::string>& metric_names) {
  if (directory_) directory_->BeginEvaluations(metric_names);
}

EvaluationRow RunRecorder::Row(std::int64_t evaluation, int island, const Individual& ind,
                               const EpisodeRecord& record) {
  EvaluationRow row;
  row.evaluation = evaluation;
  row.generation = ind.generation;
  row.island = island;
  row.individual = ind.id;
  for (std::size_t p = 0; p < ind.parents.size(); ++p) {
    if (p > 0) row.parents.push_back(';');
    row.parents.append(std::to_string(ind.parents[p]));
  }
  row.fitness = ind.fitness;
  row.genome_size = ind.controller->size();
  row.metrics = &record.metrics;
  return row;
}

void RunRecorder::Evaluation(const EvaluationRow& row) {
  if (directory_) directory_->AppendEvaluation(row);
}

void RunRecorder::Generation(const GenerationStats& stats) {
  if (directory_)
    directory_->AppendGeneration(stats.generation, stats.evaluations, stats.island_mean,
                                 stats.island_best, stats.best);
}

void RunRecorder::Champion(const std::string& genome_text) {
  if (directory_) directory_->WriteChampion(genome_text);
}

void RunRecorder::Best(int island, const std::string& genome_text) {
  if (directory_) directory_->WriteBest(island, genome_text);
}

void RunRecorder::Flush() {
  if (directory_) directory_->Flush();
}

void RunRecorder::Summary(const RunSummary& summary, std::uint64_t seed) {
  if (directory_) directory_->WriteSummary(summary.ToJson(seed));
}

void RunRecorder::WriteCheckpoint(std::uint64_t seed, std::int64_t generation,
                                  const RunSummary& summary,
                                  const nlohmann::json& environment_state,
                                  const std::vector<std::string>& islands) {
  if (!directory_) return;
  nlohmann::json j;
  j["format"] = kCheckpointFormat;
  j["seed"] = seed;
  j["generation"] = generation;
  j["generations"] = summary.generations;
  j["evaluations"] = summary.evaluations;
  j["best_fitness"] = FiniteOrNull(summary.best_fitness);
  j["best_island"] = summary.best_island;
  j["best_genome_size"] = summary.best_genome_size;
  j["champion_test"] = summary.champion_test;
  j["files"] = directory_->FileLengths();
  j["environment"] = environment_state;
  j["islands"] = islands;
  directory_->WriteCheckpoint(j);
}

void RunRecorder::Resume(const std::vector<std::string>& metric_names,
                         const nlohmann::json& files) {
  if (directory_) directory_->ResumeEvaluations(metric_names, files);
}

CheckpointState RunRecorder::ReadCheckpoint(const nlohmann::json& j, std::uint64_t seed,
                                            std::size_t island_count, const std::string& source) {
  auto fail = [&](const std::string& message) {
    throw Error(SourceLocation{source, 0, ""}, message);
  };
  auto fail_at = [&](const std::string& field, const std::string& message) {
    throw Error(SourceLocation{source, 0, field}, message);
  };
  const std::vector<std::string> keys = {
      "format",        "seed",         "generation",  "generations",
      "evaluations",   "best_fitness", "best_island", "best_genome_size",
      "champion_test", "files",        "environment", "islands"};
  for (const auto& [key, value] : j.items())
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      fail_at(key, "unknown field" + DidYouMean(key, keys));
  for (const std::string& key : keys)
    if (!j.contains(key)) fail_at(key, "missing");
  // an integer field in [low, high]
  auto integer = [&](const char* key, std::int64_t low, std::int64_t high) {
    const nlohmann::json& v = j.at(key);
    if (!v.is_number_integer() || v.get<std::int64_t>() < low || v.get<std::int64_t>() > high ||
        (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(high)))
      fail_at(key, "must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) +
                       "], not " + v.dump());
    return v.get<std::int64_t>();
  };
  constexpr std::int64_t kCount = std::numeric_limits<std::int64_t>::max();
  if (!j.at("seed").is_number_unsigned())
    fail_at("seed", "must be an integer >= 0, not " + j.at("seed").dump());
  const std::int64_t generations = integer("generations", 0, kCount);
  integer("generation", std::max<std::int64_t>(0, generations - 1), generations);
  integer("evaluations", 0, kCount);
  integer("best_island", -1, static_cast<std::int64_t>(island_count) - 1);
  integer("best_genome_size", 0, kCount);
  if (!j.at("best_fitness").is_null() &&
      !(j.at("best_fitness").is_number() && std::isfinite(j.at("best_fitness").get<double>())))
    fail_at("best_fitness", "must be a finite number or null, not " + j.at("best_fitness").dump());
  if (!j.at("champion_test").is_null() && !j.at("champion_test").is_object())
    fail_at("champion_test", "must be an object or null");
  const nlohmann::json& files = j.at("files");
  if (!files.is_object() || files.size() != 2 || !files.contains("fitness.csv") ||
      !files.contains("generations.csv"))
    fail_at("files", "must hold the lengths of fitness.csv and generations.csv");
  for (const auto& [name, length] : files.items())
    if (!length.is_number_unsigned())
      fail_at("files", "the length of " + name + " must be an integer >= 0, not " + length.dump());
  CheckpointState state;
  try {
    if (j.at("seed").get<std::uint64_t>() != seed)
      fail("the checkpoint is of seed " + std::to_string(j.at("seed").get<std::uint64_t>()) +
           ", the configuration says " + std::to_string(seed));
    const nlohmann::json& islands = j.at("islands");
    if (!islands.is_array() || islands.size() != island_count)
      fail("the checkpoint has " + std::to_string(islands.size()) + " islands, the configuration " +
           std::to_string(island_count));
    for (const nlohmann::json& island : islands) state.islands.push_back(island.get<std::string>());
    state.generation = j.at("generation").get<std::int64_t>();
    state.generations = j.at("generations").get<std::int64_t>();
    state.evaluations = j.at("evaluations").get<std::int64_t>();
    const nlohmann::json& best = j.at("best_fitness");
    state.best_fitness =
        best.is_null() ? -std::numeric_limits<double>::infinity() : best.get<double>();
    state.best_island = j.at("best_island").get<int>();
    state.best_genome_size = j.at("best_genome_size").get<std::size_t>();
    state.champion_test = j.at("champion_test");
    state.files = files;
    state.environment = j.at("environment");
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("malformed checkpoint: ") + e.what());
  }
  return state;
}

}  // namespace evorof
