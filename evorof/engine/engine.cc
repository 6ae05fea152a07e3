#include "evorof/engine/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "evorof/common/error.h"
#include "evorof/common/interrupt.h"
#include "evorof/common/log.h"
#include "evorof/common/options.h"
#include "evorof/engine/rank_messages.h"
#include "evorof/wrapper/parallel_plain_wrapper.h"

namespace evorof {
namespace {

void LogSolution(const RunSummary& summary) {
  Logger("engine")->info("solved at evaluation {} (island {}, individual {}, fitness {})",
                         summary.solved_at_evaluation, summary.solution.value("island", -1),
                         summary.solution.value("individual", std::uint64_t{0}),
                         summary.solution.value("fitness", 0.0));
}

}  // namespace

nlohmann::json RunSummary::ToJson(std::uint64_t seed) const {
  nlohmann::json j;
  j["evaluations"] = evaluations;
  j["generations"] = generations;
  j["solved"] = solved;
  j["best_fitness"] = std::isfinite(best_fitness) ? nlohmann::json(best_fitness) : nlohmann::json();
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

Engine::Engine(EngineSettings settings, std::vector<std::unique_ptr<Selection>> selections,
               Wrapper& wrapper, const Evolvable& prototype, RunDirectory* directory)
    : settings_(std::move(settings)),
      wrapper_(wrapper),
      prototype_(prototype),
      directory_(directory) {
  if (static_cast<int>(selections.size()) != settings_.islands)
    throw std::logic_error("Engine: one selection scheme per island");
  if (wrapper_.agents() > 1 && settings_.islands != wrapper_.agents())
    throw std::logic_error("Engine: one island per agent");
  for (std::size_t i = 0; i < selections.size(); ++i)
    islands_.emplace_back(static_cast<int>(i), settings_.population, std::move(selections[i]));
}

double Engine::EpisodeFitness(const Island& island, std::size_t k,
                              const EpisodeRecord& record) const {
  return settings_.fitness(record) -
         settings_.size_penalty * static_cast<double>(island.pending()[k].controller->size());
}

bool Engine::Solves(double fitness, bool success, bool needs_success,
                    bool has_champion_test) const {
  return fitness >= settings_.fitness_threshold && (!needs_success || success) &&
         !has_champion_test;
}

const Individual* Engine::best(int island) const {
  return islands_.at(static_cast<std::size_t>(island)).best();
}

bool Engine::Structural(std::int64_t generation) const {
  if (settings_.exploitation_generations == 0) return true;
  const std::int64_t cycle = settings_.exploitation_generations + settings_.exploration_generations;
  const std::int64_t phase = (std::max<std::int64_t>(generation, 1) - 1) % cycle;
  return phase >= settings_.exploitation_generations;
}

std::vector<EvaluationJob> Engine::Jobs(std::int64_t evaluations,
                                        std::vector<std::vector<Slot>>& slots) {
  std::vector<EvaluationJob> jobs;
  const std::int64_t budget = settings_.max_evaluations - evaluations;
  const int agents = wrapper_.agents();
  if (agents == 1) {
    // every island's offspring, in island order, cut to the remaining budget
    std::int64_t allowed = budget;
    if (spread_) {
      // this rank's islands: after those of the ranks before it
      std::int64_t own = 0;
      for (const Island& island : islands_)
        if (Owns(island.index())) own += static_cast<std::int64_t>(island.Unevaluated().size());
      const std::vector<std::string> counts = group_.all_gather(std::to_string(own));
      std::int64_t before = 0, all = 0;
      for (std::size_t r = 0; r < counts.size(); ++r) {
        const std::int64_t n = std::atoll(counts[r].c_str());
        if (static_cast<int>(r) < group_.rank) before += n;
        all += n;
      }
      allowed = std::max<std::int64_t>(0, budget - before);
      batch_jobs_ = std::min(all, budget);
    }
    for (Island& island : islands_) {
      if (!Owns(island.index())) continue;
      for (std::size_t k : island.Unevaluated()) {
        if (static_cast<std::int64_t>(jobs.size()) >= allowed) break;
        const Individual& ind = island.pending()[k];
        jobs.push_back({{ind.controller.get()},
                        StreamSeed(settings_.seed, island.index(), ind.generation, ind.id,
                                   SeedPurpose::kEpisode),
                        island.index()});
        slots.push_back({Slot{island.index(), static_cast<std::ptrdiff_t>(k)}});
      }
    }
    return jobs;
  }
  // several agents: episode k brings together the k-th offspring still to
  // evaluate of every island (agent a's controller from island a)
  std::vector<std::vector<std::size_t>> todo;
  std::size_t episodes = 0;
  for (const Island& island : islands_) {
    todo.push_back(island.Unevaluated());
    episodes = std::max(episodes, todo.back().size());
  }
  std::int64_t planned = 0;
  for (std::size_t k = 0; k < episodes && planned < budget; ++k) {
    EvaluationJob job;
    std::vector<Slot> slot;
    const Individual* first = nullptr;
    for (std::size_t a = 0; a < islands_.size(); ++a) {
      Evolvable* controller = nullptr;
      slot.push_back(Slot{static_cast<int>(a), -1});
      if (k < todo[a].size()) {
        const Individual& ind = islands_[a].pending()[todo[a][k]];
        controller = ind.controller.get();
        slot.back().index = static_cast<std::ptrdiff_t>(todo[a][k]);
        if (!first) first = &ind;
        ++planned;
      }
      job.controllers.push_back(controller);
    }
    job.seed = StreamSeed(settings_.seed, 0, first->generation, first->id, SeedPurpose::kEpisode);
    jobs.push_back(std::move(job));
    slots.push_back(std::move(slot));
  }
  return jobs;
}

std::vector<bool> Engine::EvaluatePending(RunSummary& summary, bool& stop) {
  std::vector<std::vector<Slot>> slots;
  const std::vector<EvaluationJob> jobs = Jobs(summary.evaluations, slots);
  std::vector<EpisodeRecords> records;
  std::optional<Error> failure;
  const auto evaluation_start = std::chrono::steady_clock::now();
  struct Account {  // the time in the wrapper, also when it throws
    std::chrono::steady_clock::time_point start;
    double& total;
    ~Account() {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  };
  ++batches_;
  episodes_ += static_cast<long long>(jobs.size());
  try {
    Account account{evaluation_start, evaluating_s_};
    records = wrapper_.Evaluate(jobs);
  } catch (const EvaluationInterrupted&) {
    // Ctrl-C or SIGTERM during episodes that may not end soon: nothing of the batch counts,
    // the run stops at its last checkpoint
    summary.stop_reason = "interrupted";
    stop = true;
    return std::vector<bool>(islands_.size(), false);
  } catch (const EvaluationError& e) {
    // keep the episodes that finished before the failure, in job order
    for (const auto& record : e.finished()) {
      if (!record) break;
      records.push_back(*record);
    }
    failure.emplace(static_cast<const Error&>(e));
  }
  Environment* environment = wrapper_.environment();
  const bool needs_success = environment && environment->has_success_criterion();
  const bool has_champion_test = environment && environment->has_champion_test();
  const std::int64_t evaluations_before = summary.evaluations;
  const BestSoFar best_before{summary.best_fitness, summary.best_island, summary.best_genome_size};
  // spread islands: the episodes of this rank the islands take in (those before the batch's
  // first solving episode or failure, over all ranks in job order)
  std::size_t take = records.size();
  BatchPlan plan;
  if (spread_) {
    plan = PlanBatch(records, slots, failure.has_value(), failure ? failure->what() : "",
                     needs_success, has_champion_test);
    take = plan.take;
  }
  // spread islands, ranks but 0: what rank 0 writes of this rank's episodes
  const bool share_rows = spread_ && group_.rank != 0;
  std::string rows, champion;

  for (std::size_t j = 0; j < take && !stop; ++j) {
    if (records[j].size() != jobs[j].controllers.size())
      throw std::logic_error("Engine: an episode returned " + std::to_string(records[j].size()) +
                             " records for " + std::to_string(jobs[j].controllers.size()) +
                             " agents");
    if (environment && !share_rows) environment->EpisodeFinished(generation_, records[j]);
    for (std::size_t a = 0; a < records[j].size() && !stop; ++a) {
      const Slot slot = slots[j][a];
      const EpisodeRecord& record = records[j][a];
      if (slot.index < 0 || !record.took_part) {
        if (share_rows) AppendFrame(rows, "episode", ParallelPlainWrapper::EncodeRecord(record));
        continue;
      }
      const int island_index = slot.island;
      const std::size_t k = static_cast<std::size_t>(slot.index);
      Island& island = islands_[static_cast<std::size_t>(island_index)];
      island.Accept(k, EpisodeFitness(island, k, record), record.success);
      const Individual& ind = island.pending()[k];
      const double fitness = ind.fitness;
      ++summary.evaluations;

      if (directory_ || share_rows) {
        EvaluationRow row;
        row.evaluation = summary.evaluations;
        row.generation = ind.generation;
        row.island = island_index;
        row.individual = ind.id;
        for (std::size_t p = 0; p < ind.parents.size(); ++p) {
          if (p > 0) row.parents.push_back(';');
          row.parents.append(std::to_string(ind.parents[p]));
        }
        row.fitness = fitness;
        row.genome_size = ind.controller->size();
        row.metrics = &record.metrics;
        if (directory_) directory_->AppendEvaluation(row);
        if (share_rows)
          AppendFrame(rows, EncodeRow(row), ParallelPlainWrapper::EncodeRecord(record));
      }
      if (has_champion_test && fitness >= settings_.fitness_threshold)
        island.KeepCandidate(ind, settings_.champion_tests);
      if (fitness > summary.best_fitness) {
        summary.best_fitness = fitness;
        summary.best_island = island_index;
        summary.best_genome_size = ind.controller->size();
      }
      const bool solved = Solves(fitness, ind.success, needs_success, has_champion_test);
      if (solved) {
        summary.solved = true;
        summary.solved_at_evaluation = summary.evaluations;
        summary.stop_reason = "fitness_threshold";
        summary.solution = {{"island", island_index},
                            {"individual", ind.id},
                            {"fitness", fitness},
                            {"genome_size", ind.controller->size()}};
        if (directory_) directory_->WriteChampion(ind.controller->Serialize());
        if (share_rows) champion = ind.controller->Serialize();
        stop = true;
      } else if (!spread_ && summary.evaluations >= settings_.max_evaluations) {
        summary.stop_reason = "max_evaluations";
        stop = true;
      }
    }
  }
  std::vector<bool> merged(islands_.size(), false);
  if (spread_) {
    // the batch of all ranks: its count, its stop, then the islands that take in offspring
    const std::int64_t own_evaluations = summary.evaluations - evaluations_before;
    summary.evaluations = evaluations_before + plan.evaluations;
    if (plan.solved) {
      summary.solved = true;
      summary.solved_at_evaluation = summary.evaluations;
      summary.stop_reason = "fitness_threshold";
      stop = true;
    } else if (summary.evaluations >= settings_.max_evaluations) {
      summary.stop_reason = "max_evaluations";
      stop = true;
    }
    if (!failure && !plan.error.empty()) failure.emplace(Error(plan.error));
    if (!failure && !stop && batch_jobs_ > 0 && plan.evaluations == 0) {
      summary.stop_reason = "no_agents";
      stop = true;
      Logger("engine")->warn("no agent took part in the last episodes: the run stops");
    }
    if (!failure && !stop) {
      for (std::size_t i = 0; i < islands_.size(); ++i) {
        if (!Owns(static_cast<int>(i)) || !islands_[i].ready()) continue;
        islands_[i].Merge();
        merged[i] = true;
      }
    }
    ShareBatch(summary, merged, rows, own_evaluations, evaluations_before, best_before, champion);
    if (directory_) directory_->Flush();
    if (summary.solved && summary.solved_at_evaluation > evaluations_before) LogSolution(summary);
    if (failure) {
      if (group_.error_is_collective) group_.error_is_collective();
      throw *failure;
    }
    return merged;
  }
  if (directory_) directory_->Flush();
  if (summary.solved && summary.solved_at_evaluation > evaluations_before) LogSolution(summary);
  WriteBest();  // an improvement is on disk at once, not only at the end of its generation
  if (failure) throw *failure;
  if (stop) return merged;
  if (!jobs.empty() && summary.evaluations == evaluations_before) {
    // no agent took part: nothing can evolve any more
    summary.stop_reason = "no_agents";
    stop = true;
    Logger("engine")->warn("no agent took part in the last episodes: the run stops");
    return merged;
  }
  // the islands whose offspring are all evaluated take them in
  for (std::size_t i = 0; i < islands_.size(); ++i) {
    if (!islands_[i].ready()) continue;
    islands_[i].Merge();
    merged[i] = true;
  }
  return merged;
}

std::vector<Evolvable*> Engine::AllBest() const {
  std::vector<Evolvable*> best;
  for (const Island& island : islands_) {
    const std::size_t i = static_cast<std::size_t>(island.index());
    if (spread_ && !Owns(island.index()))
      best.push_back(i < remote_best_.size() ? remote_best_[i].controller.get() : nullptr);
    else
      best.push_back(island.best() ? island.best()->controller.get() : nullptr);
  }
  return best;
}

bool Engine::EndGeneration(std::int64_t generation, RunSummary& summary) {
  Environment* environment = wrapper_.environment();
  if (summary.solved || !environment || !environment->has_champion_test()) return false;
  // the generation's champions (its best evaluations) face the champion test, island by
  // island, until one passes (spread islands: each rank tests its own islands' champions)
  nlohmann::json last;  // the details of the last test
  nlohmann::json solution;
  std::string champion;
  for (Island& island : islands_) {
    const int i = island.index();
    for (const Individual& candidate : island.TakeCandidates()) {
      std::unique_ptr<Evolvable> copy = candidate.controller->Clone();
      ChampionReport report = environment->ChampionTest(
          *copy, StreamSeed(settings_.seed, i, generation, candidate.id, SeedPurpose::kChampion));
      report.details["island"] = i;
      report.details["individual"] = candidate.id;
      report.details["generation"] = generation;
      report.details["passed"] = report.passed;
      Logger("engine")->info("champion test: {}", report.details.dump());
      last = report.details;
      summary.champion_test = last;  // kept should a later test fail
      if (report.passed) {
        solution = {{"island", i},
                    {"individual", candidate.id},
                    {"fitness", candidate.fitness},
                    {"genome_size", candidate.controller->size()}};
        champion = candidate.controller->Serialize();
        break;
      }
    }
    if (!solution.is_null()) break;
  }
  if (spread_) {
    // in rank order (island order): the tests up to the first that passed
    std::string text;
    if (!last.is_null())
      AppendFrame(text, "test",
                  last.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    if (!solution.is_null()) {
      AppendFrame(text, "solution", solution.dump());
      AppendFrame(text, "champion", champion);
    }
    const std::vector<std::string> parts = group_.all_gather(text);
    last = nullptr;
    solution = nullptr;
    champion.clear();
    for (std::size_t r = 0; r < parts.size() && solution.is_null(); ++r) {
      for (const RankFrame& frame : ReadFrames(parts[r])) {
        if (frame.tag == "test") last = nlohmann::json::parse(frame.text);
        if (frame.tag == "solution") solution = nlohmann::json::parse(frame.text);
        if (frame.tag == "champion") champion = frame.text;
      }
    }
  }
  if (!last.is_null()) summary.champion_test = last;
  if (solution.is_null()) return false;
  summary.solved = true;
  summary.solved_at_evaluation = summary.evaluations;
  summary.stop_reason = "fitness_threshold";
  summary.solution = solution;
  if (directory_) directory_->WriteChampion(champion);
  return true;
}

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

GenerationStats Engine::Stats(std::int64_t generation, const RunSummary& summary,
                              double seconds) const {
  GenerationStats stats;
  stats.generation = generation;
  stats.evaluations = summary.evaluations;
  stats.best = summary.best_fitness;
  for (const Island& island : islands_) {
    if (spread_ && !Owns(island.index())) {
      // another rank's island: as its last batch left it
      const IslandState& state = shared_[static_cast<std::size_t>(island.index())];
      stats.island_mean.push_back(state.mean);
      stats.island_best.push_back(state.best);
      continue;
    }
    const auto [mean, best] = MeanAndBest(island.population());
    stats.island_mean.push_back(mean);
    stats.island_best.push_back(best);
  }
  stats.evaluations_per_second =
      seconds > 0 ? static_cast<double>(summary.evaluations) / seconds : 0.0;
  return stats;
}

void Engine::WriteBest() {
  // spread islands: every batch's ShareBatch writes the new best genomes
  if (!directory_ || spread_) return;
  bool changed = false;
  for (Island& island : islands_) {
    if (!island.TakeBestChanged()) continue;
    directory_->WriteBest(island.index(), island.best()->controller->Serialize());
    changed = true;
  }
  Environment* environment = wrapper_.environment();
  if (!changed || !environment) return;
  std::vector<Evolvable*> best;
  for (const Island& island : islands_)
    best.push_back(island.best() ? island.best()->controller.get() : nullptr);
  environment->BestChanged(best, directory_->path());
}

namespace {

constexpr const char* kCheckpointFormat = "evorof-checkpoint 1";

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

void Engine::WriteCheckpoint(const RunSummary& summary) {
  Environment* environment = wrapper_.environment();
  if (environment && !environment->resumable()) return;
  nlohmann::json islands = nlohmann::json::array();
  if (spread_) {
    // every rank's islands to rank 0, in island order
    std::string text;
    for (const Island& island : islands_)
      if (Owns(island.index()))
        AppendFrame(text, "island " + std::to_string(island.index()), island.Serialize());
    const std::vector<std::string> parts = group_.gather(text);
    if (!directory_) return;
    std::vector<std::string> texts(islands_.size());
    for (const std::string& part : parts)
      for (const RankFrame& frame : ReadFrames(part))
        texts[static_cast<std::size_t>(TagIsland(frame.tag, "island", settings_.islands))] =
            frame.text;
    for (const std::string& t : texts) {
      if (t.empty()) throw std::runtime_error("Engine: an island missing from the checkpoint");
      islands.push_back(t);
    }
  } else {
    if (!directory_) return;
    for (const Island& island : islands_) islands.push_back(island.Serialize());
  }
  nlohmann::json j;
  j["format"] = kCheckpointFormat;
  j["seed"] = settings_.seed;
  j["generation"] = generation_;
  j["generations"] = summary.generations;
  j["evaluations"] = summary.evaluations;
  j["best_fitness"] = Finite(summary.best_fitness);
  j["best_island"] = summary.best_island;
  j["best_genome_size"] = summary.best_genome_size;
  j["champion_test"] = summary.champion_test;
  j["files"] = directory_->FileLengths();
  j["environment"] = environment ? environment->RunState() : nlohmann::json();
  j["islands"] = islands;
  directory_->WriteCheckpoint(j);
}

void Engine::ValidateFinalists(RunSummary& summary) {
  Environment* environment = wrapper_.environment();
  if (settings_.validated_finalists <= 0 || !environment || !environment->has_validation()) return;
  nlohmann::json list = nlohmann::json::array();
  std::string shared;  // spread islands: the validations and chosen bests, to rank 0
  for (Island& island : islands_) {
    const int i = island.index();
    if (!Owns(i) || !island.best()) continue;
    // the best ever first, then the population's best; the first of equal scores is chosen
    std::vector<Individual> finalists;
    finalists.push_back(island.best()->Copy());
    for (Individual& ind : island.Emigrants(settings_.validated_finalists))
      if (ind.id != finalists[0].id) finalists.push_back(std::move(ind));
    std::size_t chosen = 0;
    double chosen_score = -std::numeric_limits<double>::infinity(), best_ever_score = 0.0;
    for (std::size_t k = 0; k < finalists.size(); ++k) {
      std::unique_ptr<Evolvable> copy = finalists[k].controller->Clone();
      const double score = environment->Validate(
          *copy,
          StreamSeed(settings_.seed, i, generation_, finalists[k].id, SeedPurpose::kValidate));
      if (k == 0) best_ever_score = score;
      if (score > chosen_score) {
        chosen_score = score;
        chosen = k;
      }
    }
    island.ChooseBest(finalists[chosen]);
    const nlohmann::json entry = {{"island", i},
                                  {"finalists", finalists.size()},
                                  {"individual", finalists[chosen].id},
                                  {"score", Finite(chosen_score)},
                                  {"best_ever", finalists[0].id},
                                  {"best_ever_score", Finite(best_ever_score)}};
    Logger("engine")->info("validation: {}", entry.dump());
    list.push_back(entry);
    if (spread_ && group_.rank != 0) {
      AppendFrame(shared, "validation", entry.dump());
      AppendBest(shared, island, true);
    }
  }
  if (spread_) {
    const std::vector<std::string> parts = group_.gather(shared);
    for (Island& island : islands_)
      if (Owns(island.index()) && island.TakeBestChanged() && directory_)
        directory_->WriteBest(island.index(), island.best()->controller->Serialize());
    for (std::size_t r = 1; r < parts.size(); ++r) {
      for (const RankFrame& frame : ReadFrames(parts[r])) {
        if (frame.tag == "validation")
          list.push_back(nlohmann::json::parse(frame.text));
        else
          TakeBest(frame.tag, frame.text);
      }
    }
    if (group_.rank == 0 && directory_) environment->BestChanged(AllBest(), directory_->path());
  } else {
    WriteBest();
  }
  summary.validation = list;
}

void Engine::Resume(nlohmann::json checkpoint, ControllerLoader load) {
  checkpoint_ = std::move(checkpoint);
  load_ = std::move(load);
}

void Engine::Restore(RunSummary& summary) {
  const std::string source = directory_ ? directory_->path() + "/checkpoint.json" : "checkpoint";
  auto fail = [&](const std::string& message) {
    throw Error(SourceLocation{source, 0, ""}, message);
  };
  Environment* environment = wrapper_.environment();
  if (environment && !environment->resumable())
    fail("this environment's episodes carry on from one another: its runs cannot be resumed");
  const nlohmann::json& j = checkpoint_;
  auto fail_at = [&](const std::string& field, const std::string& message) {
    throw Error(SourceLocation{source, 0, field}, message);
  };
  // every field checked against the run before any is used: an edited or foreign checkpoint
  // is one line naming the field, never a run continued from nonsense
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
  integer("best_island", -1, static_cast<std::int64_t>(islands_.size()) - 1);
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
  try {
    if (j.at("seed").get<std::uint64_t>() != settings_.seed)
      fail("the checkpoint is of seed " + std::to_string(j.at("seed").get<std::uint64_t>()) +
           ", the configuration says " + std::to_string(settings_.seed));
    const nlohmann::json& islands = j.at("islands");
    if (!islands.is_array() || islands.size() != islands_.size())
      fail("the checkpoint has " + std::to_string(islands.size()) + " islands, the configuration " +
           std::to_string(islands_.size()));
    // every restored controller of the experiment's shape: another one's brain would read
    // and write the wrong number of values
    const ControllerShape want = prototype_.shape();
    const ControllerLoader load_of_shape = [&](const std::string& text,
                                               const std::string& where) {
      std::unique_ptr<Evolvable> c = load_(text, where);
      const ControllerShape has = c->shape();
      if (has.inputs != want.inputs || has.outputs != want.outputs)
        fail_at("islands", "a controller of " + std::to_string(has.inputs) + " inputs and " +
                               std::to_string(has.outputs) + " outputs, the experiment's have " +
                               std::to_string(want.inputs) + " and " +
                               std::to_string(want.outputs));
      return c;
    };
    for (std::size_t i = 0; i < islands_.size(); ++i)
      if (Owns(static_cast<int>(i)))
        islands_[i].Restore(islands[i].get<std::string>(), source, load_of_shape);
    generation_ = j.at("generation").get<std::int64_t>();
    summary.generations = j.at("generations").get<std::int64_t>();
    summary.evaluations = j.at("evaluations").get<std::int64_t>();
    const nlohmann::json& best = j.at("best_fitness");
    summary.best_fitness =
        best.is_null() ? -std::numeric_limits<double>::infinity() : best.get<double>();
    summary.best_island = j.at("best_island").get<int>();
    summary.best_genome_size = j.at("best_genome_size").get<std::size_t>();
    summary.champion_test = j.at("champion_test");
    if (generation_ < 0 || summary.evaluations < 0) fail("negative counts");
    if (directory_)
      directory_->ResumeEvaluations(
          environment ? environment->metric_names() : std::vector<std::string>{}, j.at("files"));
    if (environment)
      environment->ResumeRun(directory_ ? directory_->path() : "", j.at("environment"));
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("malformed checkpoint: ") + e.what());
  }
}

RunSummary Engine::Run() {
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto log = Logger("engine");
  RunSummary summary;
  summary.selection = islands_[0].selection().name();
  summary.placement = settings_.placement;
  Environment* environment = wrapper_.environment();
  try {
    if (!checkpoint_.is_null()) {
      Restore(summary);
      if (spread_) GatherBest();  // rank 0 keeps the best of every island of the other ranks
      log->info("run resumed at generation {} after {} evaluations: seed {}, {} island(s) of {}",
                generation_, summary.evaluations, settings_.seed, settings_.islands,
                settings_.population);
    } else {
      if (directory_)
        directory_->BeginEvaluations(environment ? environment->metric_names()
                                                 : std::vector<std::string>{});
      if (environment) environment->BeginRun(directory_ ? directory_->path() : "");
      // generation 0: the initial population of every island
      for (Island& island : islands_)
        if (Owns(island.index())) island.Initialize(prototype_, settings_.seed);
      log->info("run: seed {}, {} island(s) of {}, selection {}, environment {}", settings_.seed,
                settings_.islands, settings_.population, summary.selection, wrapper_.description());
      generation_ = 0;
      WriteCheckpoint(summary);
    }
    bool stop = false;
    while (true) {
      const std::vector<bool> merged = EvaluatePending(summary, stop);
      if (summary.stop_reason == "interrupted") {
        log->info("generation {}: interrupted by signal {} during its evaluations", generation_,
                  InterruptSignal());
        break;
      }
      // the generation ends when the islands that took in offspring filled it
      bool generation_done = false;
      for (std::size_t i = 0; i < islands_.size(); ++i) {
        if (!merged[i]) continue;
        generation_done = spread_ ? shared_[i].generation_full : islands_[i].GenerationFull();
        break;
      }
      if (generation_done || stop) {
        summary.generations = generation_ + 1;
        if (!stop && EndGeneration(generation_, summary)) stop = true;
        const GenerationStats stats = Stats(generation_, summary, seconds());
        if (progress_) progress_(stats);
        if (directory_)
          directory_->AppendGeneration(generation_, summary.evaluations, stats.island_mean,
                                       stats.island_best, stats.best);
        std::string means;
        for (double m : stats.island_mean) means += fmt::format(" {:.6g}", m);
        log->info("generation {}: evaluations {}, best {:.6g}, mean{}", generation_,
                  summary.evaluations, stats.best, means);
        WriteBest();
        if (!stop && summary.generations >= settings_.max_generations) {
          summary.stop_reason = "max_generations";
          stop = true;
        }
        if (stop) break;
        if (settings_.migration_interval > 0 && settings_.islands > 1 &&
            (generation_ + 1) % settings_.migration_interval == 0) {
          const std::vector<std::vector<int>> sources = MigrationSources(
              settings_.islands, settings_.migration_topology, settings_.seed, generation_);
          if (spread_)
            MigrateSpread(sources);
          else
            Migrate(islands_, settings_.migrants, sources);
          log->info("generation {}: {} migrant(s) from every island ({})", generation_,
                    settings_.migrants, settings_.migration_topology);
        }
        ++generation_;
        // steady state: births beyond a generation count towards the next one
        for (std::size_t i = 0; i < islands_.size(); ++i)
          if (merged[i] && Owns(static_cast<int>(i))) islands_[i].NextGeneration();
      }
      // breed what is evaluated next (an island still waiting for evaluations keeps them)
      for (std::size_t i = 0; i < islands_.size(); ++i)
        if (merged[i] && Owns(static_cast<int>(i)))
          islands_[i].Breed(settings_.seed, generation_, Structural(generation_));
      // a generation ended: everything needed to continue from here
      bool interrupted = generation_done && Interrupted();
      bool checkpoint = generation_done && (interrupted || seconds() - last_checkpoint_s_ >=
                                                               settings_.checkpoint_interval_s);
      if (spread_ && generation_done) {
        // rank 0's clock and signals decide for every rank
        const std::string decision =
            group_.broadcast(std::string(checkpoint ? "1" : "0") + (interrupted ? "1" : "0"));
        checkpoint = decision.size() == 2 && decision[0] == '1';
        interrupted = decision.size() == 2 && decision[1] == '1';
      }
      if (checkpoint) {
        WriteCheckpoint(summary);
        last_checkpoint_s_ = seconds();
      }
      if (interrupted) {
        // Ctrl-C or SIGTERM: stopped where --resume continues as if nothing had happened
        summary.stop_reason = "interrupted";
        log->info("generation {}: interrupted by signal {}", generation_ - 1, InterruptSignal());
        break;
      }
    }
    if (summary.stop_reason != "interrupted") ValidateFinalists(summary);
    // (spread islands: on rank 0, which holds every island's best)
    if (environment && summary.stop_reason != "interrupted" && (!spread_ || group_.rank == 0))
      summary.environment = environment->FinishRun(AllBest(), directory_ ? directory_->path() : "");
  } catch (const Error& e) {
    summary.error = e.what();
    summary.stop_reason = "error";
    // the executable prints the error; the log file keeps it too
    log->info("stopped by an error: {}", e.what());
    try {
      Finish(summary, seconds());
    } catch (const Error&) {
      // a full disk: the error that stopped the run is the one to report
    }
    wrapper_.Close();
    throw;
  }
  wrapper_.Close();
  if (spread_)
    log->info(
        "{}: {} batches, {} episodes evaluated here in {:.6f} s, {:.6f} s evaluating and "
        "exchanging in all; {} messages, {} bytes sent by this rank",
        group_.name, batches_, episodes_, evaluating_s_, evaluating_s_ + exchange_s_, messages_,
        bytes_sent_);
  Finish(summary, seconds());
  log->info("done: {}", summary.ToJson(settings_.seed).dump());
  return summary;
}

void Engine::Finish(RunSummary& summary, double seconds) {
  summary.wall_time_s = seconds;
  summary.islands.clear();
  for (const Island& island : islands_) {
    RunSummary::IslandBest best;
    const Individual* b = island.best();
    if (spread_ && !Owns(island.index())) {
      const Individual& remote = remote_best_.at(static_cast<std::size_t>(island.index()));
      b = remote.controller ? &remote : nullptr;
    }
    if (b) {
      best.fitness = b->fitness;
      best.individual = b->id;
      best.genome_size = b->controller->size();
    }
    summary.islands.push_back(best);
  }
  if (directory_) {
    directory_->Flush();
    WriteBest();
    directory_->WriteSummary(summary.ToJson(settings_.seed));
  }
}

}  // namespace evorof
