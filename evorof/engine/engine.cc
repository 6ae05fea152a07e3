#include "evorof/engine/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "evorof/common/error.h"
#include "evorof/common/interrupt.h"
#include "evorof/common/log.h"

namespace evorof {
namespace {

void LogSolution(const RunSummary& summary) {
  Logger("engine")->info("solved at evaluation {} (island {}, individual {}, fitness {})",
                         summary.solved_at_evaluation, summary.solution.value("island", -1),
                         summary.solution.value("individual", std::uint64_t{0}),
                         summary.solution.value("fitness", 0.0));
}

}  // namespace

Engine::Engine(EngineSettings settings, std::vector<std::unique_ptr<Selection>> selections,
               Wrapper& wrapper, const Evolvable& prototype, RunDirectory* directory)
    : settings_(std::move(settings)),
      wrapper_(wrapper),
      prototype_(prototype),
      rules_(settings_.fitness_threshold, settings_.max_evaluations, settings_.max_generations),
      recorder_(directory),
      exchange_(settings_.islands) {
  if (static_cast<int>(selections.size()) != settings_.islands)
    throw std::logic_error("Engine: one selection scheme per island");
  if (wrapper_.agents() > 1 && settings_.islands != wrapper_.agents())
    throw std::logic_error("Engine: one island per agent");
  for (std::size_t i = 0; i < selections.size(); ++i)
    islands_.emplace_back(static_cast<int>(i), settings_.population, std::move(selections[i]));
}

void Engine::SpreadIslands(RankGroup group, ControllerLoader load) {
  if (wrapper_.agents() != 1)
    throw std::logic_error("Engine::SpreadIslands: for environments of one agent");
  load_ = load;
  exchange_.Join(std::move(group), std::move(load));
}

double Engine::EpisodeFitness(const Island& island, std::size_t k,
                              const EpisodeRecord& record) const {
  return settings_.fitness(record) -
         settings_.size_penalty * static_cast<double>(island.pending()[k].controller->size());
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
                                        std::vector<std::vector<Slot>>& slots,
                                        std::int64_t& batch_jobs) {
  std::vector<EvaluationJob> jobs;
  const std::int64_t budget = rules_.Remaining(evaluations);
  const int agents = wrapper_.agents();
  if (agents == 1) {
    // every island's offspring, in island order (this rank's after those of the ranks before
    // it), cut to the remaining budget
    std::int64_t own = 0;
    for (const Island& island : islands_)
      if (exchange_.Owns(island.index()))
        own += static_cast<std::int64_t>(island.Unevaluated().size());
    const std::int64_t allowed = exchange_.AllowedJobs(own, budget, batch_jobs);
    for (Island& island : islands_) {
      if (!exchange_.Owns(island.index())) continue;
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
  batch_jobs = static_cast<std::int64_t>(jobs.size());
  return jobs;
}

BatchCut Engine::Cut(const std::vector<EpisodeRecords>& records,
                     const std::vector<std::vector<Slot>>& slots, std::int64_t evaluations) const {
  BatchCut cut;
  for (std::size_t j = 0; j < records.size(); ++j) {
    if (records[j].size() != slots[j].size())
      throw std::logic_error("Engine: an episode returned " + std::to_string(records[j].size()) +
                             " records for " + std::to_string(slots[j].size()) + " agents");
    cut.episodes = j + 1;
    cut.last_agents = records[j].size();
    for (std::size_t a = 0; a < records[j].size(); ++a) {
      const Slot slot = slots[j][a];
      const EpisodeRecord& record = records[j][a];
      if (slot.index < 0 || !record.took_part) continue;
      ++cut.evaluations;
      const Island& island = islands_[static_cast<std::size_t>(slot.island)];
      const std::size_t k = static_cast<std::size_t>(slot.index);
      cut.solves = rules_.Solves(island.AcceptedFitness(k, EpisodeFitness(island, k, record)),
                                 record.success);
      cut.spends_budget = rules_.SpendsBudget(evaluations + cut.evaluations);
      if (cut.solves || cut.spends_budget) {
        cut.last_agents = a + 1;
        return cut;
      }
    }
  }
  return cut;
}

std::vector<bool> Engine::EvaluatePending(RunSummary& summary, bool& stop) {
  std::vector<std::vector<Slot>> slots;
  std::int64_t batch_jobs = 0;
  const std::vector<EvaluationJob> jobs = Jobs(summary.evaluations, slots, batch_jobs);
  std::vector<EpisodeRecords> records;
  std::optional<Error> failure;
  struct Account {  // the time in the wrapper, also when it throws
    std::chrono::steady_clock::time_point start;
    double& total;
    ~Account() {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  };
  exchange_.CountBatch(jobs.size());
  try {
    Account account{std::chrono::steady_clock::now(), exchange_.evaluating_s()};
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
  rules_.SetTask(environment && environment->has_success_criterion(),
                 environment && environment->has_champion_test());
  const std::int64_t evaluations_before = summary.evaluations;
  const BestSoFar best_before{summary.best_fitness, summary.best_island, summary.best_genome_size};
  // where the batch ends, over every rank in job order: the islands take in what comes before
  const BatchPlan plan =
      exchange_.Plan(Cut(records, slots, evaluations_before), failure.has_value(),
                     failure ? failure->what() : "");
  // ranks but 0: what rank 0 writes of this rank's episodes
  const bool share_rows = !exchange_.leads();
  std::string rows, champion;
  std::int64_t taken = 0;  // this process's evaluations taken in

  for (std::size_t j = 0; j < plan.own.episodes; ++j) {
    if (environment && !share_rows) environment->EpisodeFinished(generation_, records[j]);
    const std::size_t agents =
        j + 1 == plan.own.episodes ? plan.own.last_agents : records[j].size();
    for (std::size_t a = 0; a < agents; ++a) {
      const Slot slot = slots[j][a];
      const EpisodeRecord& record = records[j][a];
      if (slot.index < 0 || !record.took_part) {
        if (share_rows) RankExchange::AppendEpisode(rows, record);
        continue;
      }
      const int island_index = slot.island;
      const std::size_t k = static_cast<std::size_t>(slot.index);
      Island& island = islands_[static_cast<std::size_t>(island_index)];
      island.Accept(k, EpisodeFitness(island, k, record), record.success);
      const Individual& ind = island.pending()[k];
      const double fitness = ind.fitness;
      ++taken;
      if (recorder_.writes() || share_rows) {
        const EvaluationRow row =
            RunRecorder::Row(evaluations_before + taken, island_index, ind, record);
        recorder_.Evaluation(row);
        if (share_rows) RankExchange::AppendRow(rows, row, record);
      }
      if (rules_.ChampionCandidate(fitness)) island.KeepCandidate(ind, settings_.champion_tests);
      if (fitness > summary.best_fitness) {
        summary.best_fitness = fitness;
        summary.best_island = island_index;
        summary.best_genome_size = ind.controller->size();
      }
      if (plan.own.solves && j + 1 == plan.own.episodes && a + 1 == agents) {
        summary.solution = {{"island", island_index},
                            {"individual", ind.id},
                            {"fitness", fitness},
                            {"genome_size", ind.controller->size()}};
        if (share_rows)
          champion = ind.controller->Serialize();
        else
          recorder_.Champion(ind.controller->Serialize());
      }
    }
  }
  // the batch of all ranks: its count, its stop, then the islands that take in offspring
  summary.evaluations = evaluations_before + plan.evaluations;
  stop = rules_.AfterBatch(plan, batch_jobs, summary);
  if (!failure && plan.failed) failure.emplace(Error(plan.error));
  std::vector<bool> merged(islands_.size(), false);
  if (!failure && !stop) {
    for (std::size_t i = 0; i < islands_.size(); ++i) {
      if (!exchange_.Owns(static_cast<int>(i)) || !islands_[i].ready()) continue;
      islands_[i].Merge();
      merged[i] = true;
    }
  }
  exchange_.ShareBatch(islands_, summary, merged, rows, taken, evaluations_before, best_before,
                       champion, generation_, recorder_, environment);
  recorder_.Flush();
  if (summary.solved && summary.solved_at_evaluation > evaluations_before) LogSolution(summary);
  if (failure) {
    exchange_.ErrorIsCollective();
    throw *failure;
  }
  return merged;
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
  exchange_.FirstPassedTest(last, solution, champion);
  if (!last.is_null()) summary.champion_test = last;
  if (solution.is_null()) return false;
  rules_.Solved(summary);
  summary.solution = solution;
  recorder_.Champion(champion);
  return true;
}

GenerationStats Engine::Stats(std::int64_t generation, const RunSummary& summary,
                              double seconds) const {
  GenerationStats stats;
  stats.generation = generation;
  stats.evaluations = summary.evaluations;
  stats.best = summary.best_fitness;
  for (const Island& island : islands_) {
    const auto [mean, best] = exchange_.Fitness(island);
    stats.island_mean.push_back(mean);
    stats.island_best.push_back(best);
  }
  stats.evaluations_per_second =
      seconds > 0 ? static_cast<double>(summary.evaluations) / seconds : 0.0;
  return stats;
}

void Engine::WriteBest() {
  Environment* environment = wrapper_.environment();
  if (recorder_.ChangedBest(islands_, [this](int i) { return exchange_.Owns(i); }) && environment)
    environment->BestChanged(exchange_.AllBest(islands_), recorder_.path());
}

void Engine::WriteCheckpoint(const RunSummary& summary) {
  Environment* environment = wrapper_.environment();
  if (environment && !environment->resumable()) return;
  // every island's text on rank 0 (the ranks' collective; in one process only to write it)
  const std::vector<std::string> islands = exchange_.IslandTexts(islands_, recorder_.writes());
  if (!recorder_.writes()) return;
  recorder_.WriteCheckpoint(settings_.seed, generation_, summary,
                            environment ? environment->RunState() : nlohmann::json(), islands);
}

void Engine::ValidateFinalists(RunSummary& summary) {
  Environment* environment = wrapper_.environment();
  if (settings_.validated_finalists <= 0 || !environment || !environment->has_validation()) return;
  nlohmann::json list = nlohmann::json::array();
  for (Island& island : islands_) {
    const int i = island.index();
    if (!exchange_.Owns(i) || !island.best()) continue;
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
                                  {"score", FiniteOrNull(chosen_score)},
                                  {"best_ever", finalists[0].id},
                                  {"best_ever_score", FiniteOrNull(best_ever_score)}};
    Logger("engine")->info("validation: {}", entry.dump());
    list.push_back(entry);
  }
  // the entries and chosen bests of every rank to rank 0, which writes them
  if (exchange_.ShareValidation(islands_, list, recorder_) && recorder_.writes())
    environment->BestChanged(exchange_.AllBest(islands_), recorder_.path());
  summary.validation = list;
}

void Engine::Resume(nlohmann::json checkpoint, ControllerLoader load) {
  checkpoint_ = std::move(checkpoint);
  load_ = std::move(load);
}

void Engine::Restore(RunSummary& summary) {
  const std::string source =
      recorder_.writes() ? recorder_.path() + "/checkpoint.json" : "checkpoint";
  Environment* environment = wrapper_.environment();
  if (environment && !environment->resumable())
    throw Error(SourceLocation{source, 0, ""},
                "this environment's episodes carry on from one another: its runs cannot be "
                "resumed");
  const CheckpointState state =
      RunRecorder::ReadCheckpoint(checkpoint_, settings_.seed, islands_.size(), source);
  // every restored controller of the experiment's shape: another one's brain would read
  // and write the wrong number of values
  const ControllerShape want = prototype_.shape();
  const ControllerLoader load_of_shape = [&](const std::string& text, const std::string& where) {
    std::unique_ptr<Evolvable> c = load_(text, where);
    const ControllerShape has = c->shape();
    if (has.inputs != want.inputs || has.outputs != want.outputs)
      throw Error(SourceLocation{source, 0, "islands"},
                  "a controller of " + std::to_string(has.inputs) + " inputs and " +
                      std::to_string(has.outputs) + " outputs, the experiment's have " +
                      std::to_string(want.inputs) + " and " + std::to_string(want.outputs));
    return c;
  };
  for (std::size_t i = 0; i < islands_.size(); ++i)
    if (exchange_.Owns(static_cast<int>(i)))
      islands_[i].Restore(state.islands[i], source, load_of_shape);
  generation_ = state.generation;
  summary.generations = state.generations;
  summary.evaluations = state.evaluations;
  summary.best_fitness = state.best_fitness;
  summary.best_island = state.best_island;
  summary.best_genome_size = state.best_genome_size;
  summary.champion_test = state.champion_test;
  recorder_.Resume(environment ? environment->metric_names() : std::vector<std::string>{},
                   state.files);
  try {
    if (environment) environment->ResumeRun(recorder_.path(), state.environment);
  } catch (const nlohmann::json::exception& e) {
    throw Error(SourceLocation{source, 0, ""}, std::string("malformed checkpoint: ") + e.what());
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
      exchange_.GatherBest(islands_);  // rank 0 keeps the best of every island of the others
      log->info("run resumed at generation {} after {} evaluations: seed {}, {} island(s) of {}",
                generation_, summary.evaluations, settings_.seed, settings_.islands,
                settings_.population);
    } else {
      recorder_.BeginRun(environment ? environment->metric_names() : std::vector<std::string>{});
      if (environment) environment->BeginRun(recorder_.path());
      // generation 0: the initial population of every island
      for (Island& island : islands_)
        if (exchange_.Owns(island.index())) island.Initialize(prototype_, settings_.seed);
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
        generation_done = exchange_.GenerationFull(islands_[i]);
        break;
      }
      if (generation_done || stop) {
        summary.generations = generation_ + 1;
        if (!stop && EndGeneration(generation_, summary)) stop = true;
        const GenerationStats stats = Stats(generation_, summary, seconds());
        if (progress_) progress_(stats);
        recorder_.Generation(stats);
        std::string means;
        for (double m : stats.island_mean) means += fmt::format(" {:.6g}", m);
        log->info("generation {}: evaluations {}, best {:.6g}, mean{}", generation_,
                  summary.evaluations, stats.best, means);
        WriteBest();
        if (!stop) stop = rules_.AfterGeneration(summary);
        if (stop) break;
        if (settings_.migration_interval > 0 && settings_.islands > 1 &&
            (generation_ + 1) % settings_.migration_interval == 0) {
          exchange_.Migrate(islands_, settings_.migrants,
                            MigrationSources(settings_.islands, settings_.migration_topology,
                                             settings_.seed, generation_));
          log->info("generation {}: {} migrant(s) from every island ({})", generation_,
                    settings_.migrants, settings_.migration_topology);
        }
        ++generation_;
        // steady state: births beyond a generation count towards the next one
        for (std::size_t i = 0; i < islands_.size(); ++i)
          if (merged[i] && exchange_.Owns(static_cast<int>(i))) islands_[i].NextGeneration();
      }
      // breed what is evaluated next (an island still waiting for evaluations keeps them)
      for (std::size_t i = 0; i < islands_.size(); ++i)
        if (merged[i] && exchange_.Owns(static_cast<int>(i)))
          islands_[i].Breed(settings_.seed, generation_, Structural(generation_));
      // a generation ended: everything needed to continue from here
      bool interrupted = generation_done && Interrupted();
      bool checkpoint = generation_done && (interrupted || seconds() - last_checkpoint_s_ >=
                                                               settings_.checkpoint_interval_s);
      if (generation_done) exchange_.Decide(checkpoint, interrupted);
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
    // (on rank 0, which holds every island's best)
    if (environment && summary.stop_reason != "interrupted" && exchange_.leads())
      summary.environment = environment->FinishRun(exchange_.AllBest(islands_), recorder_.path());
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
  exchange_.LogTotals();
  Finish(summary, seconds());
  log->info("done: {}", summary.ToJson(settings_.seed).dump());
  return summary;
}

void Engine::Finish(RunSummary& summary, double seconds) {
  summary.wall_time_s = seconds;
  summary.islands.clear();
  for (const Island& island : islands_) {
    RunSummary::IslandBest best;
    if (const Individual* b = exchange_.Best(island)) {
      best.fitness = b->fitness;
      best.individual = b->id;
      best.genome_size = b->controller->size();
    }
    summary.islands.push_back(best);
  }
  if (recorder_.writes()) {
    recorder_.Flush();
    WriteBest();
    recorder_.Summary(summary, settings_.seed);
  }
}

}  // namespace evorof
