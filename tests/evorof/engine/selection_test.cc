#include "evorof/engine/selection.h"

#include <algorithm>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "tests/evorof/engine/test_evolvable.h"

namespace evorof {
namespace {

using testing::VectorEvolvable;

// a population of `n` evaluated individuals with fitness equal to their id
std::vector<Individual> Population(int n) {
  std::vector<Individual> population;
  for (int i = 0; i < n; ++i) {
    Individual ind;
    ind.controller = std::make_unique<VectorEvolvable>(3);
    ind.id = static_cast<std::uint64_t>(i);
    ind.fitness = static_cast<double>(i);
    ind.evaluated = true;
    population.push_back(std::move(ind));
  }
  return population;
}

ConfigSection Section(const toml::table& table) {
  return ConfigSection(&table, "t.toml", "selection", nullptr);
}

TEST(GenerationalSelectionTest, ElitesSurviveAndParentsComeFromTheBestFraction) {
  toml::table config = toml::parse("parent_fraction = 0.5\nelites = 2\ncrossover_rate = 0.5\n");
  ConfigSection section = Section(config);
  auto selection = MakeSelection("generational", section, 10);
  section.Finish();
  EXPECT_TRUE(selection->generational());
  std::vector<Individual> population = Population(10);
  std::uint64_t next_id = 10;
  BreedContext context{42, 0, 1, true, &next_id};
  std::vector<Individual> offspring = selection->Breed(population, context);
  ASSERT_EQ(offspring.size(), 8u);
  bool some_crossover = false, some_clone = false;
  for (const Individual& child : offspring) {
    EXPECT_EQ(child.generation, 1);
    EXPECT_GE(child.id, 10u);
    ASSERT_FALSE(child.parents.empty());
    for (std::uint64_t parent : child.parents)
      EXPECT_GE(parent, 5u) << "parent outside the best half";
    const auto& v = dynamic_cast<const VectorEvolvable&>(*child.controller);
    EXPECT_EQ(v.mutations.size(), 1u);
    (child.parents.size() == 2 ? some_crossover : some_clone) = true;
    if (child.parents.size() == 2) {
      EXPECT_NE(child.parents[0], child.parents[1]);
    }
  }
  EXPECT_TRUE(some_crossover);
  EXPECT_TRUE(some_clone);
  EXPECT_EQ(next_id, 18u);
  for (Individual& child : offspring) child.fitness = -1.0;
  selection->Merge(population, std::move(offspring));
  ASSERT_EQ(population.size(), 10u);
  // the two elites (fitness 9 and 8) are kept unchanged
  EXPECT_EQ(population[0].id, 9u);
  EXPECT_EQ(population[1].id, 8u);
  EXPECT_DOUBLE_EQ(population[0].fitness, 9.0);
}

TEST(GenerationalSelectionTest, WithoutMatingEveryChildHasOneParent) {
  toml::table config = toml::parse("mating = false\nparent_fraction = 0.2\n");
  ConfigSection section = Section(config);
  auto selection = MakeSelection("generational", section, 20);
  std::vector<Individual> population = Population(20);
  std::uint64_t next_id = 20;
  BreedContext context{7, 0, 1, true, &next_id};
  for (const Individual& child : selection->Breed(population, context)) {
    ASSERT_EQ(child.parents.size(), 1u);
    EXPECT_GE(child.parents[0], 16u);
    EXPECT_FALSE(dynamic_cast<const VectorEvolvable&>(*child.controller).crossed);
  }
}

TEST(TournamentSelectionTest, OffspringReplacesTheWorstOnlyWhenFitter) {
  toml::table config = toml::parse("tournament_size = 3\n");
  ConfigSection section = Section(config);
  auto selection = MakeSelection("tournament", section, 6);
  section.Finish();
  EXPECT_FALSE(selection->generational());
  std::vector<Individual> population = Population(6);
  std::uint64_t next_id = 6;
  BreedContext context{1, 0, 1, false, &next_id};
  std::vector<Individual> offspring = selection->Breed(population, context);
  ASSERT_EQ(offspring.size(), 1u);
  EXPECT_EQ(offspring[0].parents.size(), 1u);
  EXPECT_EQ(dynamic_cast<const VectorEvolvable&>(*offspring[0].controller).mutations,
            std::vector<bool>{false});
  // worse than the worst (fitness 0): discarded
  offspring[0].fitness = -5.0;
  selection->Merge(population, std::move(offspring));
  std::set<std::uint64_t> ids;
  for (const Individual& ind : population) ids.insert(ind.id);
  EXPECT_EQ(ids, (std::set<std::uint64_t>{0, 1, 2, 3, 4, 5}));
  // fitter than the worst: replaces individual 0
  offspring = selection->Breed(population, context);
  offspring[0].fitness = 2.5;
  const std::uint64_t child_id = offspring[0].id;
  selection->Merge(population, std::move(offspring));
  ids.clear();
  for (const Individual& ind : population) ids.insert(ind.id);
  EXPECT_EQ(ids, (std::set<std::uint64_t>{child_id, 1, 2, 3, 4, 5}));
}

TEST(TournamentSelectionTest, TournamentFavoursTheFitAndMatingTakesTwoParents) {
  toml::table config = toml::parse("tournament_size = 4\nmating = true\n");
  ConfigSection section = Section(config);
  auto selection = MakeSelection("tournament", section, 10);
  std::vector<Individual> population = Population(10);
  std::uint64_t next_id = 10;
  double parent_sum = 0.0;
  int parents = 0;
  for (int step = 0; step < 200; ++step) {
    BreedContext context{3, 0, step, true, &next_id};
    std::vector<Individual> offspring = selection->Breed(population, context);
    ASSERT_EQ(offspring[0].parents.size(), 2u);
    EXPECT_NE(offspring[0].parents[0], offspring[0].parents[1]);
    for (std::uint64_t p : offspring[0].parents) {
      parent_sum += static_cast<double>(p);
      ++parents;
    }
  }
  // uniform choice would average 4.5; the best of 4 draws averages about 7
  EXPECT_GT(parent_sum / parents, 6.0);
}

// the sphere's fitness (its negated value) of a vector controller
double SphereFitness(const Individual& ind) {
  double sum = 0.0;
  for (double g : dynamic_cast<const VectorEvolvable&>(*ind.controller).genes()) sum += g * g;
  return -sum;
}

TEST(CmaEsSelectionTest, ExploitationSearchesTheBestsParametersAndExplorationMutates) {
  toml::table config = toml::parse("elites = 1\nsigma = 0.3\n");
  ConfigSection section = Section(config);
  auto selection = MakeSelection("cma_es", section, 8);
  section.Finish();
  std::vector<Individual> population = Population(8);
  for (Individual& ind : population) {
    Rng rng(ind.id + 1);
    ind.controller->Initialize(rng);
    ind.fitness = SphereFitness(ind);
  }
  std::uint64_t next_id = 8;
  const std::uint64_t best_id = Ranked(population).front()->id;
  double start = Ranked(population).front()->fitness, best = start;
  for (std::int64_t g = 1; g <= 80; ++g) {
    BreedContext context{7, 0, g, false, &next_id};
    std::vector<Individual> offspring = selection->Breed(population, context);
    ASSERT_EQ(offspring.size(), 7u);  // population - elites
    for (Individual& child : offspring) {
      // the best's structure with the parameters CMA-ES asked for: nothing mutated
      EXPECT_TRUE(dynamic_cast<const VectorEvolvable&>(*child.controller).mutations.empty());
      EXPECT_EQ(child.parents, std::vector<std::uint64_t>{best_id});
      child.fitness = SphereFitness(child);
      child.evaluated = true;
      best = std::max(best, child.fitness);
    }
    if (g == 40) {
      // the search's state continues in a scheme made anew (a resumed run's)
      const std::string state = selection->SaveState();
      ASSERT_FALSE(state.empty());
      toml::table again = toml::parse("elites = 1\nsigma = 0.3\n");
      ConfigSection s2 = Section(again);
      auto restored = MakeSelection("cma_es", s2, 8);
      restored->RestoreState(state, "island text", [](const std::string& text,
                                                      const std::string&) {
        std::istringstream in(text);
        std::string word;
        std::vector<double> genes;
        double v = 0;
        in >> word;
        while (in >> v) genes.push_back(v);
        return std::unique_ptr<Evolvable>(std::make_unique<VectorEvolvable>(genes));
      });
      EXPECT_EQ(restored->SaveState(), state);
      selection = std::move(restored);
    }
    selection->Merge(population, std::move(offspring));
    ASSERT_EQ(population.size(), 8u);
  }
  // 3-D sphere from about -1: CMA-ES reaches 1e-8 well within 80 generations of 7
  EXPECT_GT(best, -1e-8) << "started at " << start;
  // an exploration generation breeds as generational does: mutation, structural
  BreedContext context{7, 0, 81, true, &next_id};
  std::vector<Individual> offspring = selection->Breed(population, context);
  ASSERT_EQ(offspring.size(), 7u);
  for (const Individual& child : offspring)
    EXPECT_EQ(dynamic_cast<const VectorEvolvable&>(*child.controller).mutations,
              std::vector<bool>{true});
  EXPECT_TRUE(selection->SaveState().empty()) << "the phase ended with the exploration";
  EXPECT_THROW(selection->RestoreState("{", "island text", nullptr), Error);
}

TEST(CmaEsSelectionTest, AStalledSearchStartsAgainWithTwiceTheStepSize) {
  toml::table config = toml::parse("elites = 1\nsigma = 0.3\nrestart_generations = 3\n");
  ConfigSection section = Section(config);
  auto selection = MakeSelection("cma_es", section, 6);
  section.Finish();
  std::vector<Individual> population = Population(6);  // the best: fitness 5
  std::uint64_t next_id = 6;
  auto sigma = [&] {
    return nlohmann::json::parse(selection->SaveState())
        .at("searches").at(0).at("search").at("sigma").get<double>();
  };
  for (std::int64_t g = 1; g <= 3; ++g) {
    BreedContext context{7, 0, g, false, &next_id};
    std::vector<Individual> offspring = selection->Breed(population, context);
    if (g == 1) {
      EXPECT_DOUBLE_EQ(sigma(), 0.3);
    }
    for (Individual& child : offspring) {
      child.fitness = 1.0;  // never better than the phase's best (5)
      child.evaluated = true;
    }
    selection->Merge(population, std::move(offspring));
  }
  EXPECT_EQ(nlohmann::json::parse(selection->SaveState()),
            nlohmann::json({{"restarts", 1}, {"explore", false}}));
  BreedContext context{7, 0, 4, false, &next_id};
  selection->Breed(population, context);
  EXPECT_DOUBLE_EQ(sigma(), 0.6);
}

TEST(CmaEsSelectionTest, AStalledSearchCanEndThePhaseWithAGenerationOfExploration) {
  toml::table config =
      toml::parse("elites = 1\nrestart_generations = 2\non_stall = \"explore\"\n");
  ConfigSection section = Section(config);
  auto selection = MakeSelection("cma_es", section, 6);
  section.Finish();
  std::vector<Individual> population = Population(6);  // the best: fitness 5
  std::uint64_t next_id = 6;
  for (std::int64_t g = 1; g <= 4; ++g) {
    BreedContext context{7, 0, g, false, &next_id};  // exploitation by the [evolution] phases
    std::vector<Individual> offspring = selection->Breed(population, context);
    ASSERT_EQ(offspring.size(), 5u);
    const std::vector<bool> mutations =
        dynamic_cast<const VectorEvolvable&>(*offspring[0].controller).mutations;
    if (g == 3) {
      // stalled after two generations: one generation of structural mutation
      EXPECT_EQ(mutations, std::vector<bool>{true}) << g;
    } else {
      EXPECT_TRUE(mutations.empty()) << g << ": a search's child is not mutated";
    }
    for (Individual& child : offspring) {
      child.fitness = 1.0;  // never better than the phase's best
      child.evaluated = true;
    }
    selection->Merge(population, std::move(offspring));
  }
}

TEST(SelectionTest, UnknownSchemeAndBadKeys) {
  toml::table config = toml::parse("elites = 10\n");
  ConfigSection section = Section(config);
  try {
    MakeSelection("generational", section, 10);
    FAIL() << "elites = population accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("selection.elites"), std::string::npos) << e.what();
  }
  toml::table empty;
  ConfigSection section2 = Section(empty);
  EXPECT_THROW(MakeSelection("roulette", section2, 10), Error);
}

}  // namespace
}  // namespace evorof
