#include "evorof/engine/rank_exchange.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "evorof/common/log.h"
#include "evorof/common/options.h"
#include "evorof/engine/rank_messages.h"
#include "evorof/wrapper/parallel_plain_wrapper.h"

namespace evorof {

int IslandOwner(int island, int islands, int ranks) {
  if (islands <= 0 || ranks <= 0 || island < 0 || island >= islands)
    throw std::logic_error("IslandOwner: bad arguments");
  return static_cast<int>(static_cast<long long>(island) * ranks / islands);
}

RankExchange::RankExchange(int islands) : islands_(islands) {}

void RankExchange::Join(RankGroup group, ControllerLoader load) {
  if (group.size < 1 || group.rank < 0 || group.rank >= group.size || !group.all_gather ||
      !group.gather || !group.broadcast)
    throw std::logic_error("RankExchange::Join: an incomplete rank group");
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
  joined_ = true;
  shared_.assign(static_cast<std::size_t>(islands_), IslandState{});
  remote_best_.clear();
  remote_best_.resize(static_cast<std::size_t>(islands_));
}

bool RankExchange::Owns(int island) const {
  return !joined_ || IslandOwner(island, islands_, group_.size) == group_.rank;
}

std::int64_t RankExchange::AllowedJobs(std::int64_t own, std::int64_t budget,
                                       std::int64_t& jobs) {
  if (!joined_) {
    jobs = std::min(own, budget);
    return budget;
  }
  // this rank's islands: after those of the ranks before it
  const std::vector<std::string> counts = group_.all_gather(std::to_string(own));
  std::int64_t before = 0, all = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    const std::int64_t n = std::atoll(counts[r].c_str());
    if (static_cast<int>(r) < group_.rank) before += n;
    all += n;
  }
  jobs = std::min(all, budget);
  return std::max<std::int64_t>(0, budget - before);
}

BatchPlan RankExchange::Plan(const BatchCut& cut, bool failed, const std::string& error) {
  BatchPlan plan;
  if (!joined_) {
    plan.own = cut;
    plan.evaluations = cut.evaluations;
    plan.solved = cut.solves;
    plan.failed = failed;
    if (failed) plan.error = error.empty() ? "an evaluation failed" : error;
    return plan;
  }
  // one line of this rank's cut, then the error's text as it is
  const std::string line = std::to_string(cut.episodes) + ' ' + std::to_string(cut.last_agents) +
                           ' ' + std::to_string(cut.evaluations) + (cut.solves ? " 1" : " 0") +
                           (cut.spends_budget ? " 1" : " 0") + (failed ? " 1\n" : " 0\n") + error;
  const std::vector<std::string> parts = group_.all_gather(line);
  if (static_cast<int>(parts.size()) != group_.size)
    throw std::logic_error("RankExchange: a batch message from " + std::to_string(parts.size()) +
                           " ranks of " + std::to_string(group_.size));
  // in rank order (job order): everything up to the first solving evaluation or failure
  bool ended = false;
  for (std::size_t r = 0; r < parts.size(); ++r) {
    const std::size_t end = parts[r].find('\n');
    std::istringstream in(parts[r].substr(0, end));
    BatchCut rank_cut;
    int solves = 0, spends = 0, rank_failed = 0;
    long long episodes = 0, agents = 0;
    if (end == std::string::npos ||
        !(in >> episodes >> agents >> rank_cut.evaluations >> solves >> spends >> rank_failed) ||
        episodes < 0 || agents < 0)
      throw std::runtime_error("RankExchange: a malformed batch message from rank " +
                               std::to_string(r));
    rank_cut.episodes = static_cast<std::size_t>(episodes);
    rank_cut.last_agents = static_cast<std::size_t>(agents);
    rank_cut.solves = solves != 0;
    rank_cut.spends_budget = spends != 0;
    const std::string rank_error = parts[r].substr(end + 1);
    if (!ended) {
      plan.evaluations += rank_cut.evaluations;
      if (static_cast<int>(r) == group_.rank) plan.own = rank_cut;
      if (rank_cut.solves) {
        plan.solved = true;
        ended = true;
      }
      if (rank_failed) ended = true;
    }
    if (rank_failed) {
      plan.failed = true;
      if (plan.error.empty()) plan.error = rank_error.empty() ? "an evaluation failed" : rank_error;
    }
  }
  return plan;
}

void RankExchange::AppendRow(std::string& rows, const EvaluationRow& row,
                             const EpisodeRecord& record) {
  AppendFrame(rows, EncodeRow(row), ParallelPlainWrapper::EncodeRecord(record));
}

void RankExchange::AppendEpisode(std::string& rows, const EpisodeRecord& record) {
  AppendFrame(rows, "episode", ParallelPlainWrapper::EncodeRecord(record));
}

void RankExchange::ShareBatch(std::vector<Island>& islands, RunSummary& summary,
                              std::vector<bool>& merged, const std::string& rows,
                              std::int64_t own_evaluations, std::int64_t evaluations_before,
                              const BestSoFar& best_before, const std::string& champion,
                              std::int64_t generation, RunRecorder& recorder,
                              Environment* environment) {
  auto owns = [this](int i) { return Owns(i); };
  if (!joined_) {
    // an improvement is on disk at once, not only at the end of its generation
    if (recorder.ChangedBest(islands, owns) && environment)
      environment->BestChanged(AllBest(islands), recorder.path());
    return;
  }
  // to every rank: this rank's best of the run so far, its solution, its islands' states
  std::string light = OptionNumber(summary.best_fitness) + ' ' +
                      std::to_string(summary.best_island) + ' ' +
                      std::to_string(summary.best_genome_size) + '\n';
  // to rank 0: this rank's episodes and rows, its islands' new best members, the solution
  std::string heavy = rows;
  for (Island& island : islands) {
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

  bool changed = false;
  if (group_.rank == 0) {
    // every rank's episodes and rows after rank 0's own, in rank order (job order)
    std::int64_t evaluation = evaluations_before + own_evaluations;
    for (std::size_t r = 1; r < parts.size(); ++r) {
      for (const RankFrame& frame : ReadFrames(parts[r])) {
        if (frame.tag == "episode" || frame.tag.rfind("row ", 0) == 0) {
          const EpisodeRecord record = ParallelPlainWrapper::DecodeRecord(frame.text);
          if (environment) environment->EpisodeFinished(generation, {record});
          if (frame.tag == "episode" || !recorder.writes()) continue;
          EvaluationRow row = DecodeRow(frame.tag);
          row.evaluation = ++evaluation;
          row.metrics = &record.metrics;
          recorder.Evaluation(row);
        } else if (TakeBest(frame.tag, frame.text, recorder)) {
          changed = true;
        } else if (frame.tag == "champion") {
          recorder.Champion(frame.text);
        }
      }
    }
    if (recorder.ChangedBest(islands, owns)) changed = true;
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
      throw std::runtime_error("RankExchange: a malformed batch message from rank " +
                               std::to_string(r));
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
          i >= islands_)
        throw std::runtime_error("RankExchange: a malformed island state from rank " +
                                 std::to_string(r));
      IslandState& state = shared_[static_cast<std::size_t>(i)];
      state.merged = m != 0;
      state.generation_full = full != 0;
      state.mean = std::strtod(mean.c_str(), nullptr);
      state.best = std::strtod(best.c_str(), nullptr);
      merged[static_cast<std::size_t>(i)] = state.merged;
    }
  }
  if (changed && environment && recorder.writes())
    environment->BestChanged(AllBest(islands), recorder.path());
}

void RankExchange::FirstPassedTest(nlohmann::json& last, nlohmann::json& solution,
                                   std::string& champion) {
  if (!joined_) return;
  // in rank order (island order): the tests up to the first that passed
  std::string text;
  if (!last.is_null())
    AppendFrame(text, "test", last.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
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

void RankExchange::Decide(bool& checkpoint, bool& interrupted) {
  if (!joined_) return;
  // rank 0's clock and signals decide for every rank
  const std::string decision =
      group_.broadcast(std::string(checkpoint ? "1" : "0") + (interrupted ? "1" : "0"));
  checkpoint = decision.size() == 2 && decision[0] == '1';
  interrupted = decision.size() == 2 && decision[1] == '1';
}

std::vector<std::string> RankExchange::IslandTexts(const std::vector<Island>& islands,
                                                   bool wanted) {
  std::vector<std::string> texts;
  if (!joined_) {
    if (wanted)
      for (const Island& island : islands) texts.push_back(island.Serialize());
    return texts;
  }
  // every rank's islands to rank 0, in island order
  std::string text;
  for (const Island& island : islands)
    if (Owns(island.index()))
      AppendFrame(text, "island " + std::to_string(island.index()), island.Serialize());
  const std::vector<std::string> parts = group_.gather(text);
  if (group_.rank != 0) return texts;
  texts.resize(islands.size());
  for (const std::string& part : parts)
    for (const RankFrame& frame : ReadFrames(part))
      texts[static_cast<std::size_t>(TagIsland(frame.tag, "island", islands_))] = frame.text;
  for (const std::string& t : texts)
    if (t.empty()) throw std::runtime_error("RankExchange: an island missing from the checkpoint");
  return texts;
}

void RankExchange::Migrate(std::vector<Island>& islands, int migrants,
                           const std::vector<std::vector<int>>& sources) {
  if (!joined_) {
    evorof::Migrate(islands, migrants, sources);
    return;
  }
  // the emigrants of this rank's islands, chosen before any island changes, to every rank
  std::string text;
  for (const Island& island : islands)
    if (Owns(island.index()))
      AppendFrame(text, "island " + std::to_string(island.index()),
                  SerializeMembers(island.Emigrants(migrants)));
  const std::vector<std::string> parts = group_.all_gather(text);
  std::vector<std::string> emigrants(islands.size());
  for (const std::string& part : parts)
    for (const RankFrame& frame : ReadFrames(part))
      emigrants[static_cast<std::size_t>(TagIsland(frame.tag, "island", islands_))] = frame.text;
  for (std::size_t d = 0; d < islands.size() && d < sources.size(); ++d) {
    if (!Owns(static_cast<int>(d))) continue;
    std::vector<Individual> arriving;
    for (int i : sources[d]) {
      std::vector<Individual> list =
          DeserializeMembers(emigrants.at(static_cast<std::size_t>(i)),
                             "the emigrants of island " + std::to_string(i), load_);
      for (Individual& ind : list) arriving.push_back(std::move(ind));
    }
    islands[d].Immigrate(std::move(arriving));
  }
}

bool RankExchange::ShareValidation(std::vector<Island>& islands, nlohmann::json& entries,
                                   RunRecorder& recorder) {
  auto owns = [this](int i) { return Owns(i); };
  if (!joined_) return recorder.ChangedBest(islands, owns);
  std::string shared;  // the validations and chosen bests, to rank 0
  if (group_.rank != 0) {
    for (const nlohmann::json& entry : entries) {
      AppendFrame(shared, "validation", entry.dump());
      AppendBest(shared, islands.at(entry.at("island").get<std::size_t>()), true);
    }
  }
  const std::vector<std::string> parts = group_.gather(shared);
  bool changed = recorder.ChangedBest(islands, owns);
  for (std::size_t r = 1; r < parts.size(); ++r) {
    for (const RankFrame& frame : ReadFrames(parts[r])) {
      if (frame.tag == "validation")
        entries.push_back(nlohmann::json::parse(frame.text));
      else if (TakeBest(frame.tag, frame.text, recorder))
        changed = true;
    }
  }
  return changed;
}

void RankExchange::GatherBest(const std::vector<Island>& islands) {
  if (!joined_) return;
  std::string text;
  for (const Island& island : islands)
    if (Owns(island.index()) && island.best()) AppendBest(text, island, false);
  const std::vector<std::string> parts = group_.gather(text);
  RunRecorder none(nullptr);
  for (std::size_t r = 1; r < parts.size(); ++r)
    for (const RankFrame& frame : ReadFrames(parts[r]))
      if (!TakeBest(frame.tag, frame.text, none))
        throw std::runtime_error("RankExchange: a malformed best between ranks");
}

std::vector<Evolvable*> RankExchange::AllBest(const std::vector<Island>& islands) const {
  std::vector<Evolvable*> best;
  for (const Island& island : islands) {
    const Individual* b = Best(island);
    best.push_back(b ? b->controller.get() : nullptr);
  }
  return best;
}

const Individual* RankExchange::Best(const Island& island) const {
  if (Owns(island.index())) return island.best();
  const std::size_t i = static_cast<std::size_t>(island.index());
  if (i >= remote_best_.size() || !remote_best_[i].controller) return nullptr;
  return &remote_best_[i];
}

std::pair<double, double> RankExchange::Fitness(const Island& island) const {
  if (Owns(island.index())) return MeanAndBest(island.population());
  // another rank's island: as its last batch left it
  const IslandState& state = shared_[static_cast<std::size_t>(island.index())];
  return {state.mean, state.best};
}

bool RankExchange::GenerationFull(const Island& island) const {
  return joined_ ? shared_[static_cast<std::size_t>(island.index())].generation_full
                 : island.GenerationFull();
}

void RankExchange::ErrorIsCollective() const {
  if (joined_ && group_.error_is_collective) group_.error_is_collective();
}

void RankExchange::CountBatch(std::size_t episodes) {
  ++batches_;
  episodes_ += static_cast<long long>(episodes);
}

void RankExchange::LogTotals() const {
  if (!joined_) return;
  Logger("engine")->info(
      "{}: {} batches, {} episodes evaluated here in {:.6f} s, {:.6f} s evaluating and "
      "exchanging in all; {} messages, {} bytes sent by this rank",
      group_.name, batches_, episodes_, evaluating_s_, evaluating_s_ + exchange_s_, messages_,
      bytes_sent_);
}

void RankExchange::AppendBest(std::string& message, const Island& island, bool genome) const {
  std::vector<Individual> one;
  one.push_back(island.best()->Copy());
  const std::string i = std::to_string(island.index());
  AppendFrame(message, "best " + i, SerializeMembers(one));
  if (genome) AppendFrame(message, "genome " + i, island.best()->controller->Serialize());
}

bool RankExchange::TakeBest(const std::string& tag, const std::string& text,
                            RunRecorder& recorder) {
  if (tag.rfind("best ", 0) == 0) {
    const int island = TagIsland(tag, "best", islands_);
    std::vector<Individual> one = DeserializeMembers(text, "rank message", load_);
    if (one.size() != 1) throw std::runtime_error("RankExchange: a malformed best between ranks");
    remote_best_.at(static_cast<std::size_t>(island)) = std::move(one[0]);
    return true;
  }
  if (tag.rfind("genome ", 0) == 0) {
    recorder.Best(TagIsland(tag, "genome", islands_), text);
    return true;
  }
  return false;
}

}  // namespace evorof
