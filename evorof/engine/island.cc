#include "evorof/engine/island.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/common/rng.h"

namespace evorof {
namespace {

constexpr const char* kIslandHeader = "evorof-island 2";

void WriteMember(std::ostringstream& out, const Individual& ind) {
  const std::string genome = ind.controller->Serialize();
  out << "member " << ind.id << ' ' << ind.generation << ' ';
  if (ind.parents.empty()) out << '-';
  for (std::size_t p = 0; p < ind.parents.size(); ++p) out << (p ? ";" : "") << ind.parents[p];
  out << ' ' << OptionNumber(ind.fitness) << ' ' << (ind.evaluated ? 1 : 0) << ' '
      << (ind.success ? 1 : 0) << ' ' << ind.evaluations << ' ' << (ind.reevaluation ? 1 : 0) << ' '
      << genome.size() << '\n'
      << genome;
}

// reads Serialize() text line by line; genomes by their byte counts
class IslandReader {
 public:
  IslandReader(const std::string& text, std::string source)
      : text_(text), source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& message) const {
    throw Error(SourceLocation{source_, line_, ""}, message);
  }
  std::string Line() {
    if (at_ >= text_.size()) Fail("unexpected end of the island text");
    const std::size_t end = text_.find('\n', at_);
    if (end == std::string::npos) Fail("unterminated line");
    ++line_;
    std::string line = text_.substr(at_, end - at_);
    at_ = end + 1;
    return line;
  }
  // "key value" with an integer value
  long long Field(const std::string& key) {
    std::istringstream in(Line());
    std::string word;
    long long value = 0;
    if (!(in >> word >> value) || word != key || !(in >> std::ws).eof())
      Fail("expected '" + key + " <integer>'");
    return value;
  }
  Individual Member(const ControllerLoader& load) {
    std::istringstream in(Line());
    std::string word, parents, fitness;
    Individual ind;
    int evaluated = 0, success = 0, reevaluation = 0;
    long long bytes = -1;
    if (!(in >> word >> ind.id >> ind.generation >> parents >> fitness >> evaluated >> success >>
          ind.evaluations >> reevaluation >> bytes) ||
        word != "member" || ind.evaluations < 0 || bytes < 0 ||
        static_cast<std::size_t>(bytes) > text_.size() - at_)
      Fail(
          "expected 'member <id> <generation> <parents> <fitness> <evaluated> <success> "
          "<evaluations> <reevaluation> <bytes>'");
    if (parents != "-") {
      std::istringstream list(parents);
      std::string id;
      while (std::getline(list, id, ';')) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(id.c_str(), &end, 10);
        if (id.empty() || *end != '\0') Fail("bad parent list '" + parents + "'");
        ind.parents.push_back(v);
      }
    }
    char* end = nullptr;
    ind.fitness = std::strtod(fitness.c_str(), &end);
    if (fitness.empty() || *end != '\0') Fail("bad fitness '" + fitness + "'");
    ind.evaluated = evaluated != 0;
    ind.success = success != 0;
    ind.reevaluation = reevaluation != 0;
    const std::string genome = text_.substr(at_, static_cast<std::size_t>(bytes));
    const std::string where = source_ + " (line " + std::to_string(line_) + ")";
    ind.controller = load(genome, where);
    at_ += static_cast<std::size_t>(bytes);
    for (char c : genome)
      if (c == '\n') ++line_;
    return ind;
  }
  bool AtEnd() const { return at_ >= text_.size(); }
  // "key <bytes>" and that many bytes after it
  std::string Block(const std::string& key) {
    const long long bytes = Field(key);
    if (bytes < 0 || static_cast<std::size_t>(bytes) > text_.size() - at_)
      Fail("bad byte count after '" + key + "'");
    std::string block = text_.substr(at_, static_cast<std::size_t>(bytes));
    at_ += block.size();
    for (char c : block)
      if (c == '\n') ++line_;
    return block;
  }
  const std::string& source() const { return source_; }
  std::vector<Individual> Members(const std::string& key, const ControllerLoader& load) {
    const long long n = Field(key);
    if (n < 0 || n > 100000000) Fail("bad member count");
    std::vector<Individual> list;
    for (long long k = 0; k < n; ++k) list.push_back(Member(load));
    return list;
  }

 private:
  const std::string& text_;
  std::string source_;
  std::size_t at_ = 0;
  int line_ = 0;
};

}  // namespace

std::string SerializeMembers(const std::vector<Individual>& members) {
  std::ostringstream out;
  out << "members " << members.size() << '\n';
  for (const Individual& ind : members) WriteMember(out, ind);
  return out.str();
}

std::vector<Individual> DeserializeMembers(const std::string& text, const std::string& source,
                                           const ControllerLoader& load) {
  IslandReader in(text, source);
  return in.Members("members", load);
}

Island::Island(int index, int size, std::unique_ptr<Selection> selection)
    : index_(index), size_(size), selection_(std::move(selection)) {}

void Island::Initialize(const Evolvable& prototype, std::uint64_t run_seed) {
  pending_.clear();
  for (int k = 0; k < size_; ++k) {
    Individual ind;
    ind.controller = prototype.Clone();
    ind.id = next_id_++;
    Rng rng(StreamSeed(run_seed, index_, 0, ind.id, SeedPurpose::kInitialize));
    ind.controller->Initialize(rng);
    pending_.push_back(std::move(ind));
  }
  births_in_generation_ = size_;
}

std::vector<std::size_t> Island::Unevaluated() const {
  std::vector<std::size_t> list;
  for (std::size_t k = 0; k < pending_.size(); ++k)
    if (!pending_[k].evaluated) list.push_back(k);
  return list;
}

double Island::AcceptedFitness(std::size_t k, double fitness) const {
  const Individual& ind = pending_.at(k);
  if (std::isnan(fitness)) fitness = -std::numeric_limits<double>::infinity();
  // a re-evaluated member: the mean of all its evaluations (-inf stays -inf)
  const double n = ind.reevaluation ? ind.evaluations : 0;
  return n > 0 && std::isfinite(ind.fitness) && std::isfinite(fitness)
             ? (ind.fitness * n + fitness) / (n + 1)
             : (n > 0 ? std::min(ind.fitness, fitness) : fitness);
}

bool Island::Accept(std::size_t k, double fitness, bool success) {
  Individual& ind = pending_.at(k);
  ind.fitness = AcceptedFitness(k, fitness);
  ind.evaluations = (ind.reevaluation ? ind.evaluations : 0) + 1;
  ind.evaluated = true;
  ind.success = success;
  if (ind.reevaluation && best_.controller && best_.id == ind.id) {
    // the best's estimate changed; Merge() looks for a better member if it fell
    best_ = ind.Copy();
    best_.reevaluation = false;
    best_changed_ = true;
    best_revised_ = true;
    return true;
  }
  if (best_.controller && !BestBefore(ind, best_, selection_->best_evaluations())) return false;
  best_ = ind.Copy();
  best_.reevaluation = false;
  best_changed_ = true;
  return true;
}

bool Island::ready() const {
  return std::all_of(pending_.begin(), pending_.end(),
                     [](const Individual& ind) { return ind.evaluated; });
}

void Island::Merge() {
  if (population_.empty())
    population_ = std::move(pending_);
  else
    selection_->Merge(population_, std::move(pending_));
  pending_.clear();
  if (best_revised_ && !population_.empty()) {
    // the best's mean fell: a member may now rank above it
    const int evaluations = selection_->best_evaluations();
    // the first by BestBefore, the earliest birth among equals
    const Individual& top = *std::min_element(
        population_.begin(), population_.end(), [&](const Individual& a, const Individual& b) {
          return BestBefore(a, b, evaluations) || (!BestBefore(b, a, evaluations) && a.id < b.id);
        });
    if (BestBefore(top, best_, evaluations)) best_ = top.Copy();
    best_changed_ = true;
  }
  best_revised_ = false;
}

bool Island::GenerationFull() const {
  return selection_->generational() || births_in_generation_ >= size_;
}

void Island::NextGeneration() {
  births_in_generation_ = selection_->generational() ? 0 : births_in_generation_ - size_;
}

void Island::Breed(std::uint64_t run_seed, std::int64_t generation, bool structural) {
  BreedContext context{run_seed, index_, generation, structural, &next_id_, births_in_generation_};
  pending_ = selection_->Breed(population_, context);
  births_in_generation_ += static_cast<std::int64_t>(pending_.size());
}

std::vector<Individual> Island::Emigrants(int count) const {
  const auto ranked = Ranked(population_);
  std::vector<Individual> list;
  for (std::size_t k = 0; k < ranked.size() && k < static_cast<std::size_t>(std::max(0, count));
       ++k)
    list.push_back(ranked[k]->Copy());
  return list;
}

void Island::Immigrate(std::vector<Individual> migrants) {
  // the places of the worst members, chosen before the first migrant arrives
  std::vector<std::size_t> places(population_.size());
  for (std::size_t k = 0; k < places.size(); ++k) places[k] = k;
  std::stable_sort(places.begin(), places.end(), [&](std::size_t a, std::size_t b) {
    return RanksBefore(population_[b], population_[a]);
  });
  for (std::size_t k = 0; k < migrants.size() && k < places.size(); ++k) {
    Individual& migrant = migrants[k];
    migrant.parents = {migrant.id};
    migrant.id = next_id_++;
    population_[places[k]] = std::move(migrant);
  }
}

void Island::ChooseBest(const Individual& chosen) {
  best_ = chosen.Copy();
  best_.reevaluation = false;
  best_changed_ = true;
}

bool Island::TakeBestChanged() {
  const bool changed = best_changed_ && best_.controller;
  best_changed_ = false;
  return changed;
}

void Island::KeepCandidate(const Individual& individual, int limit) {
  // the best `limit` evaluations of the generation, best first
  const std::size_t n = static_cast<std::size_t>(std::max(1, limit));
  if (candidates_.size() >= n && !RanksBefore(individual, candidates_.back())) return;
  auto at =
      std::upper_bound(candidates_.begin(), candidates_.end(), individual,
                       [](const Individual& a, const Individual& b) { return RanksBefore(a, b); });
  candidates_.insert(at, individual.Copy());
  if (candidates_.size() > n) candidates_.pop_back();
}

std::vector<Individual> Island::TakeCandidates() {
  std::vector<Individual> list = std::move(candidates_);
  candidates_.clear();
  return list;
}

std::string Island::Serialize() const {
  std::ostringstream out;
  out << kIslandHeader << '\n'
      << "index " << index_ << '\n'
      << "size " << size_ << '\n'
      << "selection " << selection_->name() << '\n'
      << "next_id " << next_id_ << '\n'
      << "births_in_generation " << births_in_generation_ << '\n'
      << "best_changed " << (best_changed_ ? 1 : 0) << '\n';
  out << "population " << population_.size() << '\n';
  for (const Individual& ind : population_) WriteMember(out, ind);
  out << "pending " << pending_.size() << '\n';
  for (const Individual& ind : pending_) WriteMember(out, ind);
  out << "best " << (best_.controller ? 1 : 0) << '\n';
  if (best_.controller) WriteMember(out, best_);
  // the selection scheme's own state, when it keeps one (cma_es during exploitation)
  const std::string state = selection_->SaveState();
  if (!state.empty()) out << "strategy " << state.size() << '\n' << state;
  return out.str();
}

Island Island::Deserialize(const std::string& text, const std::string& source,
                           std::unique_ptr<Selection> selection, const ControllerLoader& load) {
  IslandReader in(text, source);
  if (in.Line() != kIslandHeader) in.Fail(std::string("expected '") + kIslandHeader + "'");
  const long long index = in.Field("index");
  const long long size = in.Field("size");
  if (index < 0 || index > 1 << 20 || size < 1 || size > 100000000) in.Fail("bad index or size");
  Island island(static_cast<int>(index), static_cast<int>(size), std::move(selection));
  {
    const std::string line = in.Line();
    if (line != "selection " + island.selection_->name())
      in.Fail("the island was bred by '" + line.substr(std::min<std::size_t>(10, line.size())) +
              "', the configuration says '" + island.selection_->name() + "'");
  }
  const long long next_id = in.Field("next_id");
  if (next_id < 0) in.Fail("bad next_id");
  island.next_id_ = static_cast<std::uint64_t>(next_id);
  island.births_in_generation_ = in.Field("births_in_generation");
  island.best_changed_ = in.Field("best_changed") != 0;
  island.population_ = in.Members("population", load);
  island.pending_ = in.Members("pending", load);
  std::vector<Individual> best = in.Members("best", load);
  if (best.size() > 1) in.Fail("more than one best member");
  if (!best.empty()) island.best_ = std::move(best[0]);
  const std::string state = in.AtEnd() ? std::string() : in.Block("strategy");
  if (!in.AtEnd()) in.Fail("unexpected text after the island");
  island.selection_->RestoreState(state, in.source(), load);
  return island;
}

void Island::Restore(const std::string& text, const std::string& source,
                     const ControllerLoader& load) {
  const int index = index_, size = size_;
  Island restored = Deserialize(text, source, std::move(selection_), load);
  if (restored.index_ != index || restored.size_ != size) {
    selection_ = std::move(restored.selection_);
    throw Error(SourceLocation{source, 0, "island " + std::to_string(index)},
                "the text is of island " + std::to_string(restored.index_) + " of " +
                    std::to_string(restored.size_) + " members, the configuration has island " +
                    std::to_string(index) + " of " + std::to_string(size));
  }
  *this = std::move(restored);
}

void MigrateRing(std::vector<Island>& islands, int migrants) {
  Migrate(islands, migrants, MigrationSources(static_cast<int>(islands.size()), "ring", 0, 0));
}

std::vector<std::vector<int>> MigrationSources(int islands, const std::string& topology,
                                               std::uint64_t run_seed, std::int64_t generation) {
  const std::size_t n = static_cast<std::size_t>(std::max(0, islands));
  std::vector<std::vector<int>> sources(n);
  if (n < 2) return sources;
  if (topology == "ring") {
    for (std::size_t d = 0; d < n; ++d) sources[d] = {static_cast<int>((d + n - 1) % n)};
  } else if (topology == "full") {
    for (std::size_t d = 0; d < n; ++d)
      for (std::size_t i = 0; i < n; ++i)
        if (i != d) sources[d].push_back(static_cast<int>(i));
  } else if (topology == "random") {
    Rng rng(StreamSeed(run_seed, 0, generation, 0, SeedPurpose::kMigrate));
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t d = static_cast<std::size_t>(rng.Below(n - 1));
      if (d >= i) ++d;  // any island but itself
      sources[d].push_back(static_cast<int>(i));
    }
  } else {
    throw std::logic_error("MigrationSources: unknown topology '" + topology + "'");
  }
  return sources;
}

void Migrate(std::vector<Island>& islands, int migrants,
             const std::vector<std::vector<int>>& sources) {
  const std::size_t n = islands.size();
  if (n < 2 || migrants <= 0) return;
  // the emigrants of every island, chosen before anything moves
  std::vector<std::vector<Individual>> emigrants(n);
  for (std::size_t i = 0; i < n; ++i) emigrants[i] = islands[i].Emigrants(migrants);
  for (std::size_t d = 0; d < n && d < sources.size(); ++d) {
    std::vector<Individual> arriving;
    for (int i : sources[d])
      for (const Individual& ind : emigrants.at(static_cast<std::size_t>(i)))
        arriving.push_back(ind.Copy());
    islands[d].Immigrate(std::move(arriving));
  }
}

}  // namespace evorof
