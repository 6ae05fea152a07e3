// The engine's islands spread over the ranks of an MPI job (Engine::SpreadIslands): each
// rank breeds, evaluates and migrates the islands IslandOwner gives it; the batch plan, the
// rows and bests rank 0 writes, the migrants and the gathered bests travel as the frames of
// rank_messages.h. The serial path and the steps both share are in engine.cc.

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "evorof/common/options.h"
#include "evorof/engine/engine.h"
#include "evorof/engine/rank_messages.h"
#include "evorof/wrapper/parallel_plain_wrapper.h"

namespace evorof {

int IslandOwner(int island, int islands, int ranks) {
  if (islands <= 0 || ranks <= 0 || island < 0 || island >= islands)
    throw std::logic_error("IslandOwner: bad arguments");
  return static_cast<int>(static_cast<long long>(island) * ranks / islands);
}

void Engine::SpreadIslands(RankGroup group, ControllerLoader load) {
  if (wrapper_.agents() != 1)
    throw std::logic_error("Engine::SpreadIslands: for environments of one agent");
  if (group.size < 1 || group.rank < 0 || group.rank >= group.size || !group.all_gather ||
      !group.gather || !group.broadcast)
    throw std::logic_error("Engine::SpreadIslands: an incomplete rank group");
  group_ = std::move(group);
  // every exchange counted and timed (the log's last line)
  auto timed = [this](std::function<std::vector<std::string>(const std::string&)> f) {
    return [this, f](const std::string& text) {
      const auto start = std::chrono::steady_clock::now();
      std::vector<std::string> all = f(text);
      exchange_s_ +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      bytes_sent_ += static_cast<long long>(text.size());
      ++messages_;
      return all;
    };
  };
  group_.all_gather = timed(group_.all_gather);
  group_.gather = timed(group_.gather);
  auto broadcast = group_.broadcast;
  group_.broadcast = [this, broadcast](const std::string& text) {
    const auto start = std::chrono::steady_clock::now();
    std::string root = broadcast(text);
    exchange_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (group_.rank == 0) bytes_sent_ += static_cast<long long>(text.size());
    ++messages_;
    return root;
  };
  load_ = std::move(load);
  spread_ = true;
  shared_.assign(islands_.size(), IslandState{});
  remote_best_.clear();
  remote_best_.resize(islands_.size());
}

bool Engine::Owns(int island) const {
  return !spread_ || IslandOwner(island, settings_.islands, group_.size) == group_.rank;
}

Engine::BatchPlan Engine::PlanBatch(const std::vector<EpisodeRecords>& records,
                                    const std::vector<std::vector<Slot>>& slots, bool failed,
                                    const std::string& error, bool needs_success,
                                    bool has_champion_test) {
  // this rank's episodes: the first that would solve the task, and the evaluations
  long long solve = -1, counted = 0, counted_to_solve = 0;
  for (std::size_t j = 0; j < records.size() && solve < 0; ++j) {
    for (std::size_t a = 0; a < records[j].size() && a < slots[j].size(); ++a) {
      const Slot slot = slots[j][a];
      const EpisodeRecord& record = records[j][a];
      if (slot.index < 0 || !record.took_part) continue;
      ++counted;
      const Island& island = islands_[static_cast<std::size_t>(slot.island)];
      const std::size_t k = static_cast<std::size_t>(slot.index);
      const double fitness = island.AcceptedFitness(k, EpisodeFitness(island, k, record));
      if (Solves(fitness, record.success, needs_success, has_champion_test)) {
        solve = static_cast<long long>(j);
        counted_to_solve = counted;
        break;
      }
    }
  }
  // one line of counts, then the error's text as it is
  const std::string line = std::to_string(records.size()) + ' ' + std::to_string(solve) + ' ' +
                           std::to_string(counted) + ' ' + std::to_string(counted_to_solve) +
                           (failed ? " 1\n" : " 0\n") + error;
  const std::vector<std::string> parts = group_.all_gather(line);
  if (static_cast<int>(parts.size()) != group_.size)
    throw std::logic_error("Engine: a batch message from " + std::to_string(parts.size()) +
                           " ranks of " + std::to_string(group_.size));
  // in rank order (job order): everything up to the first solving episode or failure
  BatchPlan plan;
  bool ended = false;
  for (std::size_t r = 0; r < parts.size(); ++r) {
    const std::size_t end = parts[r].find('\n');
    std::istringstream in(parts[r].substr(0, end));
    long long usable = 0, first = -1, n = 0, n_to_first = 0;
    int rank_failed = 0;
    if (end == std::string::npos || !(in >> usable >> first >> n >> n_to_first >> rank_failed))
      throw std::runtime_error("Engine: a malformed batch message from rank " + std::to_string(r));
    const std::string rank_error = parts[r].substr(end + 1);
    long long take = 0;
    if (!ended) {
      if (first >= 0) {
        take = first + 1;
        plan.evaluations += n_to_first;
        plan.solved = true;
        ended = true;
      } else {
        take = usable;
        plan.evaluations += n;
      }
      if (rank_failed) ended = true;
    }
    if (rank_failed && plan.error.empty())
      plan.error = rank_error.empty() ? "an evaluation failed" : rank_error;
    if (static_cast<int>(r) == group_.rank) plan.take = static_cast<std::size_t>(take);
  }
  return plan;
}

void Engine::ShareBatch(RunSummary& summary, std::vector<bool>& merged, const std::string& rows,
                        std::int64_t own_evaluations, std::int64_t evaluations_before,
                        const BestSoFar& best_before, const std::string& champion) {
  // to every rank: this rank's best of the run so far, its solution, its islands' states
  std::string light = OptionNumber(summary.best_fitness) + ' ' +
                      std::to_string(summary.best_island) + ' ' +
                      std::to_string(summary.best_genome_size) + '\n';
  // to rank 0: this rank's episodes and rows, its islands' new best members, the solution
  std::string heavy = rows;
  for (Island& island : islands_) {
    const int i = island.index();
    if (!Owns(i)) continue;
    const auto [mean, best] = MeanAndBest(island.population());
    const std::size_t u = static_cast<std::size_t>(i);
    light.append("island ").append(std::to_string(i)).append(merged[u] ? " 1 " : " 0 ");
    light.append(island.GenerationFull() ? "1 " : "0 ").append(OptionNumber(mean));
    light.append(" ").append(OptionNumber(best)).append("\n");
    if (group_.rank != 0 && island.TakeBestChanged()) AppendBest(heavy, island, true);
  }
  if (!summary.solution.is_null() && summary.solved_at_evaluation > evaluations_before)
    light.append("solution ").append(summary.solution.dump()).append("\n");
  if (!champion.empty()) AppendFrame(heavy, "champion", champion);

  const std::vector<std::string> parts = group_.gather(heavy);
  const std::vector<std::string> lights = group_.all_gather(light);

  Environment* environment = wrapper_.environment();
  bool changed = false;
  if (group_.rank == 0) {
    // every rank's episodes and rows after rank 0's own, in rank order (job order)
    std::int64_t evaluation = evaluations_before + own_evaluations;
    for (std::size_t r = 1; r < parts.size(); ++r) {
      for (const RankFrame& frame : ReadFrames(parts[r])) {
        if (frame.tag == "episode" || frame.tag.rfind("row ", 0) == 0) {
          const EpisodeRecord record = ParallelPlainWrapper::DecodeRecord(frame.text);
          if (environment) environment->EpisodeFinished(generation_, {record});
          if (frame.tag == "episode" || !directory_) continue;
          EvaluationRow row = DecodeRow(frame.tag);
          row.evaluation = ++evaluation;
          row.metrics = &record.metrics;
          directory_->AppendEvaluation(row);
        } else if (TakeBest(frame.tag, frame.text)) {
          changed = true;
        } else if (frame.tag == "champion") {
          if (directory_) directory_->WriteChampion(frame.text);
        }
      }
    }
    for (Island& island : islands_) {
      if (!Owns(island.index()) || !island.TakeBestChanged()) continue;
      if (directory_) directory_->WriteBest(island.index(), island.best()->controller->Serialize());
      changed = true;
    }
  }
  // the run's best: the first strictly better in rank order, as one process finds it
  summary.best_fitness = best_before.fitness;
  summary.best_island = best_before.island;
  summary.best_genome_size = best_before.genome_size;
  for (std::size_t r = 0; r < lights.size(); ++r) {
    std::istringstream in(lights[r]);
    std::string fitness, line;
    int island = -1;
    std::size_t size = 0;
    if (!(in >> fitness >> island >> size))
      throw std::runtime_error("Engine: a malformed batch message from rank " + std::to_string(r));
    const double f = std::strtod(fitness.c_str(), nullptr);
    if (f > summary.best_fitness) {
      summary.best_fitness = f;
      summary.best_island = island;
      summary.best_genome_size = size;
    }
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.rfind("solution ", 0) == 0) {
        summary.solution = nlohmann::json::parse(line.substr(9));
        continue;
      }
      std::istringstream fields(line);
      std::string word, mean, best;
      int i = -1, m = 0, full = 0;
      if (!(fields >> word >> i >> m >> full >> mean >> best) || word != "island" || i < 0 ||
          i >= settings_.islands)
        throw std::runtime_error("Engine: a malformed island state from rank " + std::to_string(r));
      IslandState& state = shared_[static_cast<std::size_t>(i)];
      state.merged = m != 0;
      state.generation_full = full != 0;
      state.mean = std::strtod(mean.c_str(), nullptr);
      state.best = std::strtod(best.c_str(), nullptr);
      merged[static_cast<std::size_t>(i)] = state.merged;
    }
  }
  if (changed && environment && directory_) environment->BestChanged(AllBest(), directory_->path());
}

void Engine::GatherBest() {
  std::string text;
  for (const Island& island : islands_)
    if (Owns(island.index()) && island.best()) AppendBest(text, island, false);
  const std::vector<std::string> parts = group_.gather(text);
  for (std::size_t r = 1; r < parts.size(); ++r)
    for (const RankFrame& frame : ReadFrames(parts[r]))
      if (!TakeBest(frame.tag, frame.text))
        throw std::runtime_error("Engine: a malformed best between ranks");
}

void Engine::AppendBest(std::string& message, const Island& island, bool genome) const {
  std::vector<Individual> one;
  one.push_back(island.best()->Copy());
  const std::string i = std::to_string(island.index());
  AppendFrame(message, "best " + i, SerializeMembers(one));
  if (genome) AppendFrame(message, "genome " + i, island.best()->controller->Serialize());
}

bool Engine::TakeBest(const std::string& tag, const std::string& text) {
  if (tag.rfind("best ", 0) == 0) {
    const int island = TagIsland(tag, "best", settings_.islands);
    std::vector<Individual> one = DeserializeMembers(text, "rank message", load_);
    if (one.size() != 1) throw std::runtime_error("Engine: a malformed best between ranks");
    remote_best_.at(static_cast<std::size_t>(island)) = std::move(one[0]);
    return true;
  }
  if (tag.rfind("genome ", 0) == 0) {
    const int island = TagIsland(tag, "genome", settings_.islands);
    if (directory_) directory_->WriteBest(island, text);
    return true;
  }
  return false;
}

void Engine::MigrateSpread(const std::vector<std::vector<int>>& sources) {
  // the emigrants of this rank's islands, chosen before any island changes, to every rank
  std::string text;
  for (const Island& island : islands_)
    if (Owns(island.index()))
      AppendFrame(text, "island " + std::to_string(island.index()),
                  SerializeMembers(island.Emigrants(settings_.migrants)));
  const std::vector<std::string> parts = group_.all_gather(text);
  std::vector<std::string> emigrants(islands_.size());
  for (const std::string& part : parts) {
    for (const RankFrame& frame : ReadFrames(part)) {
      emigrants[static_cast<std::size_t>(TagIsland(frame.tag, "island", settings_.islands))] =
          frame.text;
    }
  }
  for (std::size_t d = 0; d < islands_.size() && d < sources.size(); ++d) {
    if (!Owns(static_cast<int>(d))) continue;
    std::vector<Individual> arriving;
    for (int i : sources[d]) {
      std::vector<Individual> list =
          DeserializeMembers(emigrants.at(static_cast<std::size_t>(i)),
                             "the emigrants of island " + std::to_string(i), load_);
      for (Individual& ind : list) arriving.push_back(std::move(ind));
    }
    islands_[d].Immigrate(std::move(arriving));
  }
}

}  // namespace evorof
