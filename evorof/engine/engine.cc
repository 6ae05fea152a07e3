#include "evorof/engine/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "evorof/common/error.h"
#include "evorof/common/log.h"

namespace evorof {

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
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < islands.size(); ++i) {
    list.push_back({{"island", i},
                    {"best_fitness", islands[i].fitness},
                    {"best_individual", islands[i].individual},
                    {"genome_size", islands[i].genome_size}});
  }
  j["islands"] = list;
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
  for (auto& selection : selections) {
    IslandState island;
    island.selection = std::move(selection);
    islands_.push_back(std::move(island));
  }
}

const Individual* Engine::best(int island) const {
  const IslandState& state = islands_.at(static_cast<std::size_t>(island));
  return state.best.controller ? &state.best : nullptr;
}

bool Engine::Structural(std::int64_t generation) const {
  if (settings_.exploitation_generations == 0) return true;
  const std::int64_t cycle = settings_.exploitation_generations + settings_.exploration_generations;
  const std::int64_t phase = (std::max<std::int64_t>(generation, 1) - 1) % cycle;
  return phase >= settings_.exploitation_generations;
}

void Engine::EvaluatePending(RunSummary& summary, bool& stop) {
  // the jobs of every island, in island order, cut to the remaining budget
  struct Slot {
    int island;
    std::size_t index;
  };
  std::vector<Slot> slots;
  std::vector<EvaluationJob> jobs;
  const std::int64_t budget = settings_.max_evaluations - summary.evaluations;
  for (int i = 0; i < settings_.islands; ++i) {
    auto& pending = islands_[static_cast<std::size_t>(i)].pending;
    for (std::size_t k = 0; k < pending.size(); ++k) {
      if (static_cast<std::int64_t>(jobs.size()) >= budget) break;
      const Individual& ind = pending[k];
      jobs.push_back({ind.controller.get(), StreamSeed(settings_.seed, i, ind.generation, ind.id,
                                                       SeedPurpose::kEpisode)});
      slots.push_back({i, k});
    }
  }
  std::vector<EpisodeRecord> records;
  std::optional<Error> failure;
  try {
    records = wrapper_.Evaluate(jobs);
  } catch (const EvaluationError& e) {
    // keep the evaluations that finished before the failure, in job order
    for (const auto& record : e.finished()) {
      if (!record) break;
      records.push_back(*record);
    }
    failure.emplace(static_cast<const Error&>(e));
  }
  Environment* environment = wrapper_.environment();
  const bool needs_success = environment && environment->has_success_criterion();
  const bool has_champion_test = environment && environment->has_champion_test();

  for (std::size_t k = 0; k < records.size(); ++k) {
    IslandState& island = islands_[static_cast<std::size_t>(slots[k].island)];
    Individual& ind = island.pending[slots[k].index];
    double fitness = settings_.fitness(records[k]) -
                     settings_.size_penalty * static_cast<double>(ind.controller->size());
    if (std::isnan(fitness)) fitness = -std::numeric_limits<double>::infinity();
    ind.fitness = fitness;
    ind.evaluated = true;
    ind.success = records[k].success;
    ++summary.evaluations;

    if (directory_) {
      EvaluationRow row;
      row.evaluation = summary.evaluations;
      row.generation = ind.generation;
      row.island = slots[k].island;
      row.individual = ind.id;
      for (std::size_t p = 0; p < ind.parents.size(); ++p) {
        if (p > 0) row.parents.push_back(';');
        row.parents.append(std::to_string(ind.parents[p]));
      }
      row.fitness = fitness;
      row.genome_size = ind.controller->size();
      directory_->AppendEvaluation(row);
    }
    if (has_champion_test && fitness >= settings_.fitness_threshold) KeepCandidate(island, ind);
    if (!island.best.controller || fitness > island.best.fitness) {
      island.best = ind.Copy();
      island.best_changed = true;
    }
    if (fitness > summary.best_fitness) {
      summary.best_fitness = fitness;
      summary.best_island = slots[k].island;
      summary.best_genome_size = ind.controller->size();
    }
    const bool solved = fitness >= settings_.fitness_threshold && (!needs_success || ind.success) &&
                        !has_champion_test;
    if (solved) {
      summary.solved = true;
      summary.solved_at_evaluation = summary.evaluations;
      summary.stop_reason = "fitness_threshold";
      summary.solution = {{"island", slots[k].island},
                          {"individual", ind.id},
                          {"fitness", fitness},
                          {"genome_size", ind.controller->size()}};
      if (directory_) directory_->WriteChampion(ind.controller->Serialize());
      Logger("engine")->info("solved at evaluation {} (island {}, individual {}, fitness {})",
                             summary.evaluations, slots[k].island, ind.id, fitness);
      stop = true;
    } else if (summary.evaluations >= settings_.max_evaluations) {
      summary.stop_reason = "max_evaluations";
      stop = true;
    }
    if (stop) break;
  }
  if (directory_) directory_->Flush();
  if (failure) throw *failure;
  if (stop) return;

  // the evaluated offspring join their islands
  for (IslandState& island : islands_) {
    if (island.population.empty()) {
      island.population = std::move(island.pending);
    } else {
      island.selection->Merge(island.population, std::move(island.pending));
    }
    island.pending.clear();
  }
}

void Engine::KeepCandidate(IslandState& island, const Individual& individual) const {
  // the best `champion_tests` evaluations of the generation, best first
  auto& list = island.candidates;
  const std::size_t limit = static_cast<std::size_t>(settings_.champion_tests);
  if (list.size() >= limit && !RanksBefore(individual, list.back())) return;
  auto at =
      std::upper_bound(list.begin(), list.end(), individual,
                       [](const Individual& a, const Individual& b) { return RanksBefore(a, b); });
  list.insert(at, individual.Copy());
  if (list.size() > limit) list.pop_back();
}

bool Engine::EndGeneration(std::int64_t generation, RunSummary& summary) {
  Environment* environment = wrapper_.environment();
  if (summary.solved || !environment || !environment->has_champion_test()) return false;
  // the generation's champions (its best evaluations) face the champion test
  for (int i = 0; i < settings_.islands; ++i) {
    IslandState& island = islands_[static_cast<std::size_t>(i)];
    std::vector<Individual> candidates = std::move(island.candidates);
    island.candidates.clear();
    for (const Individual& candidate : candidates) {
      std::unique_ptr<Evolvable> copy = candidate.controller->Clone();
      ChampionReport report = environment->ChampionTest(
          *copy, StreamSeed(settings_.seed, i, generation, candidate.id, SeedPurpose::kChampion));
      report.details["island"] = i;
      report.details["individual"] = candidate.id;
      report.details["generation"] = generation;
      report.details["passed"] = report.passed;
      Logger("engine")->info("champion test: {}", report.details.dump());
      summary.champion_test = report.details;
      if (report.passed) {
        summary.solved = true;
        summary.solved_at_evaluation = summary.evaluations;
        summary.stop_reason = "fitness_threshold";
        summary.solution = {{"island", i},
                            {"individual", candidate.id},
                            {"fitness", candidate.fitness},
                            {"genome_size", candidate.controller->size()}};
        if (directory_) directory_->WriteChampion(candidate.controller->Serialize());
        return true;
      }
    }
  }
  return false;
}

GenerationStats Engine::Stats(std::int64_t generation, const RunSummary& summary,
                              double seconds) const {
  GenerationStats stats;
  stats.generation = generation;
  stats.evaluations = summary.evaluations;
  stats.best = summary.best_fitness;
  for (const IslandState& island : islands_) {
    double sum = 0.0, best = -std::numeric_limits<double>::infinity();
    std::size_t n = 0;
    for (const Individual& ind : island.population) {
      if (!ind.evaluated || !std::isfinite(ind.fitness)) continue;
      sum += ind.fitness;
      best = std::max(best, ind.fitness);
      ++n;
    }
    stats.island_mean.push_back(n ? sum / static_cast<double>(n) : 0.0);
    stats.island_best.push_back(best);
  }
  stats.evaluations_per_second =
      seconds > 0 ? static_cast<double>(summary.evaluations) / seconds : 0.0;
  return stats;
}

void Engine::WriteBest() {
  if (!directory_) return;
  for (std::size_t i = 0; i < islands_.size(); ++i) {
    IslandState& island = islands_[i];
    if (!island.best_changed || !island.best.controller) continue;
    directory_->WriteBest(static_cast<int>(i), island.best.controller->Serialize());
    island.best_changed = false;
  }
}

RunSummary Engine::Run() {
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto log = Logger("engine");
  RunSummary summary;
  try {
    // generation 0: the initial population of every island
    for (int i = 0; i < settings_.islands; ++i) {
      IslandState& island = islands_[static_cast<std::size_t>(i)];
      for (int k = 0; k < settings_.population; ++k) {
        Individual ind;
        ind.controller = prototype_.Clone();
        ind.id = island.next_id++;
        Rng rng(StreamSeed(settings_.seed, i, 0, ind.id, SeedPurpose::kInitialize));
        ind.controller->Initialize(rng);
        island.pending.push_back(std::move(ind));
      }
      island.births_in_generation = settings_.population;
    }
    log->info("run: seed {}, {} island(s) of {}, selection {}, environment {}", settings_.seed,
              settings_.islands, settings_.population, islands_[0].selection->name(),
              wrapper_.description());
    generation_ = 0;
    bool stop = false;
    while (true) {
      EvaluatePending(summary, stop);
      const bool generation_done = islands_[0].selection->generational() ||
                                   islands_[0].births_in_generation >= settings_.population;
      if (generation_done || stop) {
        summary.generations = generation_ + 1;
        if (!stop && EndGeneration(generation_, summary)) stop = true;
        const GenerationStats stats = Stats(generation_, summary, seconds());
        if (progress_) progress_(stats);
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
          std::vector<std::vector<Individual>*> populations;
          std::vector<std::uint64_t*> next_ids;
          for (IslandState& island : islands_) {
            populations.push_back(&island.population);
            next_ids.push_back(&island.next_id);
          }
          MigrateRing(populations, next_ids, settings_.migrants);
          log->info("generation {}: {} migrant(s) from every island to the next", generation_,
                    settings_.migrants);
        }
        ++generation_;
        // steady state: births beyond a generation count towards the next one
        for (IslandState& island : islands_)
          island.births_in_generation = island.selection->generational()
                                            ? 0
                                            : island.births_in_generation - settings_.population;
      }
      // breed what is evaluated next
      for (int i = 0; i < settings_.islands; ++i) {
        IslandState& island = islands_[static_cast<std::size_t>(i)];
        BreedContext context{settings_.seed, i, generation_, Structural(generation_),
                             &island.next_id};
        island.pending = island.selection->Breed(island.population, context);
        island.births_in_generation += static_cast<std::int64_t>(island.pending.size());
      }
    }
  } catch (const Error& e) {
    summary.error = e.what();
    summary.stop_reason = "error";
    // the executable prints the error; the log file keeps it too
    log->info("stopped by an error: {}", e.what());
    Finish(summary, seconds());
    wrapper_.Close();
    throw;
  }
  wrapper_.Close();
  Finish(summary, seconds());
  log->info("done: {}", summary.ToJson(settings_.seed).dump());
  return summary;
}

void Engine::Finish(RunSummary& summary, double seconds) {
  summary.wall_time_s = seconds;
  summary.islands.clear();
  for (const IslandState& island : islands_) {
    RunSummary::IslandBest best;
    if (island.best.controller) {
      best.fitness = island.best.fitness;
      best.individual = island.best.id;
      best.genome_size = island.best.controller->size();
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
