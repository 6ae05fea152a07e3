#include "evorof/engine/selection.h"

#include "evorof/engine/cma_es_selection.h"

#include <algorithm>
#include <cmath>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/common/rng.h"

namespace evorof {

Individual MakeChild(const Individual& first, const Individual* second, Rng& rng,
                     BreedContext& context) {
  Individual child;
  if (second) {
    const bool first_fitter = RanksBefore(first, *second);
    const Individual& fitter = first_fitter ? first : *second;
    const Individual& other = first_fitter ? *second : first;
    child.controller = fitter.controller->Crossover(*other.controller, rng);
    child.parents = {fitter.id, other.id};
  } else {
    child.controller = first.controller->Clone();
    child.parents = {first.id};
  }
  child.controller->Mutate(rng, context.structural);
  child.id = (*context.next_id)++;
  child.generation = context.generation;
  return child;
}

bool BestBefore(const Individual& a, const Individual& b, int evaluations) {
  const int ea = std::min(a.evaluations, evaluations), eb = std::min(b.evaluations, evaluations);
  if (ea != eb) return ea > eb;
  return a.fitness > b.fitness;
}

std::vector<const Individual*> Ranked(const std::vector<Individual>& population) {
  std::vector<const Individual*> ranked;
  for (const Individual& i : population) ranked.push_back(&i);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Individual* a, const Individual* b) { return RanksBefore(*a, *b); });
  return ranked;
}

namespace {

class GenerationalSelection : public Selection {
 public:
  explicit GenerationalSelection(const GenerationalOptions& o)
      : parent_fraction_(o.parent_fraction),
        elites_(o.elites),
        mating_(o.mating),
        crossover_rate_(o.crossover_rate) {}

  std::string name() const override { return "generational"; }
  bool generational() const override { return true; }

  std::vector<Individual> Breed(const std::vector<Individual>& population,
                                BreedContext& context) override {
    const auto ranked = Ranked(population);
    const std::size_t size = population.size();
    const std::size_t pool = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::ceil(parent_fraction_ * static_cast<double>(size))), 1, size);
    const std::size_t elites = std::min<std::size_t>(static_cast<std::size_t>(elites_), size);
    std::vector<Individual> offspring;
    for (std::size_t k = elites; k < size; ++k) {
      Rng rng(StreamSeed(context.run_seed, context.island, context.generation, *context.next_id,
                         SeedPurpose::kBreed));
      const Individual& a = *ranked[rng.Below(pool)];
      const Individual* b = nullptr;
      if (mating_ && pool > 1 && rng.Bernoulli(crossover_rate_)) {
        std::size_t j = rng.Below(pool - 1);
        if (ranked[j] == &a) j = pool - 1;
        b = ranked[j];
      }
      offspring.push_back(MakeChild(a, b, rng, context));
    }
    return offspring;
  }

  void Merge(std::vector<Individual>& population, std::vector<Individual> offspring) override {
    const auto ranked = Ranked(population);
    std::vector<Individual> next;
    const std::size_t elites =
        std::min<std::size_t>(static_cast<std::size_t>(elites_), population.size());
    for (std::size_t k = 0; k < elites; ++k) next.push_back(ranked[k]->Copy());
    for (Individual& child : offspring) next.push_back(std::move(child));
    population = std::move(next);
  }

 private:
  double parent_fraction_;
  int elites_;
  bool mating_;
  double crossover_rate_;
};

class TournamentSelection : public Selection {
 public:
  explicit TournamentSelection(const TournamentOptions& o)
      : tournament_size_(o.tournament_size),
        mating_(o.mating),
        offspring_(o.offspring),
        reevaluation_(o.reevaluation),
        best_evaluations_(reevaluation_ > 0 ? o.best_evaluations : 1) {}

  std::string name() const override { return "tournament"; }
  bool generational() const override { return false; }
  int best_evaluations() const override { return best_evaluations_; }

  std::vector<Individual> Breed(const std::vector<Individual>& population,
                                BreedContext& context) override {
    std::vector<Individual> offspring;
    for (int k = 0; k < offspring_; ++k) {
      if (reevaluation_ > 0 && !population.empty()) {
        // the slot's own stream: (generation, birth in it) is unique to the slot
        Rng again(StreamSeed(context.run_seed, context.island, context.generation,
                             static_cast<std::uint64_t>(context.births + k),
                             SeedPurpose::kReevaluate));
        if (again.Uniform() < reevaluation_) {
          Individual copy = Tournament(population, again, nullptr).Copy();
          copy.reevaluation = true;
          copy.evaluated = false;
          offspring.push_back(std::move(copy));
          continue;
        }
      }
      Rng rng(StreamSeed(context.run_seed, context.island, context.generation, *context.next_id,
                         SeedPurpose::kBreed));
      const Individual& a = Tournament(population, rng, nullptr);
      const Individual* b =
          mating_ && population.size() > 1 ? &Tournament(population, rng, &a) : nullptr;
      offspring.push_back(MakeChild(a, b, rng, context));
    }
    return offspring;
  }

  void Merge(std::vector<Individual>& population, std::vector<Individual> offspring) override {
    // re-evaluations first: the member takes the mean of its evaluations
    for (Individual& again : offspring) {
      if (!again.reevaluation) continue;
      for (Individual& member : population) {
        if (member.id != again.id) continue;
        member.fitness = again.fitness;
        member.evaluations = again.evaluations;
        member.success = again.success;
      }
    }
    for (Individual& child : offspring) {
      if (child.reevaluation) continue;
      // the worst member: lowest fitness, the latest birth among equals
      auto worst = std::min_element(
          population.begin(), population.end(),
          [](const Individual& a, const Individual& b) { return RanksBefore(b, a); });
      if (worst != population.end() && child.fitness > worst->fitness) *worst = std::move(child);
    }
  }

 private:
  // the best of `tournament_size_` members drawn with replacement (never `exclude`)
  const Individual& Tournament(const std::vector<Individual>& population, Rng& rng,
                               const Individual* exclude) const {
    const Individual* best = nullptr;
    for (int t = 0; t < tournament_size_; ++t) {
      const Individual* candidate = &population[rng.Below(population.size())];
      while (candidate == exclude) candidate = &population[rng.Below(population.size())];
      if (!best || RanksBefore(*candidate, *best)) best = candidate;
    }
    return *best;
  }

  int tournament_size_;
  bool mating_;
  int offspring_;
  double reevaluation_;
  int best_evaluations_;
};

}  // namespace

void Selection::RestoreState(const std::string& text, const std::string& source,
                             const ControllerLoader&) {
  if (!text.empty())
    throw Error(SourceLocation{source, 0, ""},
                "the selection scheme '" + name() + "' keeps no state, the text has some");
}

std::unique_ptr<Selection> MakeGenerationalSelection(const GenerationalOptions& options) {
  return std::make_unique<GenerationalSelection>(options);
}

namespace {

// a key above what the population allows names the key
void CheckAtMost(const ConfigSection& config, const char* key, int value, int max,
                 int population_size) {
  if (value > max)
    throw Error(config.Location(key), "value " + std::to_string(value) + " is out of range [" +
                                          std::to_string(key == std::string("elites") ? 0 : 1) +
                                          ", " + std::to_string(max) + "] for a population of " +
                                          std::to_string(population_size));
}

}  // namespace

SelectionRegistry::SelectionRegistry() : Registry("selection scheme") {
  Register("generational", [](ConfigSection& config, int population_size) {
    GenerationalOptions o;
    ReadFields(o, config);
    CheckAtMost(config, "elites", o.elites, population_size - 1, population_size);
    return std::unique_ptr<Selection>(std::make_unique<GenerationalSelection>(o));
  });
  Register("tournament", [](ConfigSection& config, int population_size) {
    TournamentOptions o;
    ReadFields(o, config);
    CheckAtMost(config, "tournament_size", o.tournament_size, population_size, population_size);
    CheckAtMost(config, "offspring", o.offspring, population_size, population_size);
    return std::unique_ptr<Selection>(std::make_unique<TournamentSelection>(o));
  });
  Register("cma_es", MakeCmaEsSelection);
}

SelectionRegistry& SelectionRegistry::Instance() {
  static SelectionRegistry registry;
  return registry;
}

std::unique_ptr<Selection> MakeSelection(const std::string& name, ConfigSection& config,
                                         int population_size) {
  return SelectionRegistry::Instance().Get(name, config.Location("type"))(config, population_size);
}

}  // namespace evorof
