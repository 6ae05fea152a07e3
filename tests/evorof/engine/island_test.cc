#include "evorof/engine/island.h"

#include <set>
#include <stdexcept>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "evorof/common/error.h"
#include "tests/evorof/engine/test_evolvable.h"

namespace evorof {
namespace {

using testing::LoadVector;
using testing::VectorEvolvable;

std::unique_ptr<Selection> Scheme(const std::string& name, int size, const std::string& keys = "") {
  toml::table config = toml::parse(keys);
  ConfigSection section(&config, "t.toml", "selection", nullptr);
  return MakeSelection(name, section, size);
}

// island `index` of `n` members evaluated with fitness offset + birth number
Island Evaluated(int index, int n, double offset, const std::string& scheme = "tournament") {
  Island island(index, n, Scheme(scheme, n));
  island.Initialize(VectorEvolvable(3), 7);
  for (std::size_t k = 0; k < island.pending().size(); ++k)
    island.Accept(k, offset + static_cast<double>(island.pending()[k].id), false);
  island.Merge();
  return island;
}

std::multiset<double> Fitnesses(const Island& island) {
  std::multiset<double> f;
  for (const Individual& ind : island.population()) f.insert(ind.fitness);
  return f;
}

TEST(IslandTest, InitialPopulationAcceptAndBest) {
  Island island(2, 4, Scheme("generational", 4));
  island.Initialize(VectorEvolvable(3), 7);
  ASSERT_EQ(island.pending().size(), 4u);
  EXPECT_EQ(island.Unevaluated().size(), 4u);
  EXPECT_FALSE(island.ready());
  EXPECT_EQ(island.best(), nullptr);
  EXPECT_TRUE(island.Accept(1, 3.0, false));
  EXPECT_FALSE(island.Accept(0, 2.0, false));
  EXPECT_TRUE(island.Accept(2, std::nan(""), false) == false);  // NaN counts as -inf
  EXPECT_EQ(island.pending()[2].fitness, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(island.Unevaluated(), std::vector<std::size_t>{3});
  island.Accept(3, 1.0, true);
  EXPECT_TRUE(island.ready());
  ASSERT_NE(island.best(), nullptr);
  EXPECT_EQ(island.best()->id, 1u);
  EXPECT_TRUE(island.TakeBestChanged());
  EXPECT_FALSE(island.TakeBestChanged());
  island.Merge();
  EXPECT_EQ(island.population().size(), 4u);
  EXPECT_TRUE(island.pending().empty());
  // generational: the elite survives, three children are born in generation 1
  island.Breed(7, 1, true);
  EXPECT_EQ(island.pending().size(), 3u);
  for (const Individual& child : island.pending()) EXPECT_EQ(child.generation, 1);
  EXPECT_EQ(island.next_id(), 7u);
}

TEST(IslandTest, RingMigrationReplacesTheWorstOfTheNextIsland) {
  // island a: fitness 0..4; island b: 10..14; island c: 20..24
  std::vector<Island> islands;
  islands.push_back(Evaluated(0, 5, 0));
  islands.push_back(Evaluated(1, 5, 10));
  islands.push_back(Evaluated(2, 5, 20));
  MigrateRing(islands, 2);
  // a got c's best two (24, 23) in place of its worst (0, 1); b got a's 4 and 3; c got b's
  EXPECT_EQ(Fitnesses(islands[0]), (std::multiset<double>{2, 3, 4, 23, 24}));
  EXPECT_EQ(Fitnesses(islands[1]), (std::multiset<double>{3, 4, 12, 13, 14}));
  EXPECT_EQ(Fitnesses(islands[2]), (std::multiset<double>{13, 14, 22, 23, 24}));
  // migrants are new members of the island they join, descended from the emigrant
  EXPECT_EQ(islands[0].next_id(), 7u);
  for (const Individual& ind : islands[1].population()) {
    if (ind.fitness == 4.0) {
      EXPECT_GE(ind.id, 5u);
      EXPECT_EQ(ind.parents, std::vector<std::uint64_t>{4});
    }
  }
  // one island: nothing moves
  std::vector<Island> alone;
  alone.push_back(Evaluated(0, 3, 0));
  MigrateRing(alone, 1);
  EXPECT_EQ(alone[0].next_id(), 3u);
}

TEST(IslandTest, MigrationTopologies) {
  // ring: from the island before; full: from every other, in island order
  EXPECT_EQ(MigrationSources(3, "ring", 1, 0), (std::vector<std::vector<int>>{{2}, {0}, {1}}));
  EXPECT_EQ(MigrationSources(3, "full", 1, 0),
            (std::vector<std::vector<int>>{{1, 2}, {0, 2}, {0, 1}}));
  EXPECT_EQ(MigrationSources(1, "full", 1, 0), (std::vector<std::vector<int>>{{}}));
  // random: every island sends once, never to itself; the same for the same seed and
  // generation, other destinations for other generations
  std::set<std::vector<std::vector<int>>> seen;
  for (std::int64_t g = 0; g < 20; ++g) {
    const auto sources = MigrationSources(5, "random", 3, g);
    EXPECT_EQ(sources, MigrationSources(5, "random", 3, g));
    std::vector<int> sends(5, 0);
    for (std::size_t d = 0; d < sources.size(); ++d) {
      for (std::size_t k = 0; k < sources[d].size(); ++k) {
        EXPECT_NE(sources[d][k], static_cast<int>(d));
        if (k > 0) {
          EXPECT_LT(sources[d][k - 1], sources[d][k]);
        }
        ++sends[static_cast<std::size_t>(sources[d][k])];
      }
    }
    EXPECT_EQ(sends, std::vector<int>(5, 1));
    seen.insert(sources);
  }
  EXPECT_GT(seen.size(), 10u);
  EXPECT_THROW(MigrationSources(3, "star", 1, 0), std::logic_error);

  // full: island a (0..4) takes the best of b and c (14, 24) in place of its worst two
  std::vector<Island> islands;
  islands.push_back(Evaluated(0, 5, 0));
  islands.push_back(Evaluated(1, 5, 10));
  islands.push_back(Evaluated(2, 5, 20));
  Migrate(islands, 1, MigrationSources(3, "full", 1, 0));
  EXPECT_EQ(Fitnesses(islands[0]), (std::multiset<double>{2, 3, 4, 14, 24}));
  EXPECT_EQ(Fitnesses(islands[1]), (std::multiset<double>{4, 12, 13, 14, 24}));
  EXPECT_EQ(Fitnesses(islands[2]), (std::multiset<double>{4, 14, 22, 23, 24}));
  // more migrants than members: the island is all migrants, the first ones in island order
  std::vector<Island> small;
  small.push_back(Evaluated(0, 2, 0));
  small.push_back(Evaluated(1, 2, 10));
  small.push_back(Evaluated(2, 2, 20));
  Migrate(small, 2, MigrationSources(3, "full", 1, 0));
  EXPECT_EQ(Fitnesses(small[0]), (std::multiset<double>{10, 11}));
}

TEST(IslandTest, TextRoundTripContinuesExactly) {
  for (const char* scheme : {"generational", "tournament"}) {
    Island island = Evaluated(1, 6, 0.5, scheme);
    for (std::int64_t g = 1; g < 4; ++g) {
      island.Breed(9, g, true);
      for (std::size_t k = 0; k < island.pending().size(); ++k)
        island.Accept(k, 0.25 * static_cast<double>(k) - static_cast<double>(g), false);
      island.Merge();
      island.NextGeneration();
    }
    island.Breed(9, 4, true);  // offspring waiting: part of the text too
    island.Accept(0, 1e-300, true);
    const std::string text = island.Serialize();
    Island copy = Island::Deserialize(text, "island.txt", Scheme(scheme, 6), LoadVector);
    EXPECT_EQ(copy.Serialize(), text) << scheme;
    EXPECT_EQ(copy.next_id(), island.next_id());
    EXPECT_EQ(copy.births_in_generation(), island.births_in_generation());
    // both continue alike
    for (Island* i : {&island, &copy}) {
      for (std::size_t k : i->Unevaluated()) i->Accept(k, 2.0, false);
      i->Merge();
      i->Breed(9, 5, true);
    }
    EXPECT_EQ(copy.Serialize(), island.Serialize()) << scheme;
  }
}

TEST(IslandTest, ReevaluationAveragesAMembersEvaluationsAndRevisesTheBest) {
  // every slot a re-evaluation: no child is born, the member keeps its id
  Island island(0, 4, Scheme("tournament", 4, "reevaluation = 1.0"));
  island.Initialize(VectorEvolvable(3), 7);
  for (std::size_t k = 0; k < 4; ++k) island.Accept(k, static_cast<double>(k), false);
  island.Merge();
  ASSERT_EQ(island.best()->id, 3u);
  std::int64_t generation = 1;
  // breeds until member `id` comes up for re-evaluation; the others are evaluated again at
  // their current fitness (their mean stays)
  auto until = [&](std::uint64_t id) {
    for (int s = 0; s < 100; ++s) {
      island.Breed(9, generation++, true);
      EXPECT_EQ(island.pending().size(), 1u);
      EXPECT_TRUE(island.pending()[0].reevaluation);
      if (island.pending()[0].id == id) return;
      island.Accept(0, island.pending()[0].fitness, false);
      island.Merge();
    }
    FAIL() << "member " << id << " never re-evaluated";
  };
  until(3);
  EXPECT_EQ(island.next_id(), 4u);
  EXPECT_EQ(island.pending()[0].evaluations, 1);
  // evaluated at 0: the mean (3 + 0) / 2 falls below member 2's 2, which becomes the best
  island.Accept(0, 0.0, false);
  const double mean = 1.5;
  EXPECT_DOUBLE_EQ(island.pending()[0].fitness, mean);
  EXPECT_EQ(island.pending()[0].evaluations, 2);
  island.Merge();
  ASSERT_EQ(island.population().size(), 4u);
  for (const Individual& m : island.population()) {
    if (m.id == 3) {
      EXPECT_DOUBLE_EQ(m.fitness, mean);
    }
  }
  EXPECT_EQ(island.best()->id, 2u);
  EXPECT_DOUBLE_EQ(island.best()->fitness, 2.0);
  EXPECT_TRUE(island.TakeBestChanged());
  Island copy = Island::Deserialize(island.Serialize(), "island.txt",
                                    Scheme("tournament", 4, "reevaluation = 1.0"), LoadVector);
  EXPECT_EQ(copy.Serialize(), island.Serialize());
  // a high evaluation lifts it back above member 2
  until(3);
  const int n = island.pending()[0].evaluations;
  const double high = 10.0;
  island.Accept(0, high, false);
  EXPECT_DOUBLE_EQ(island.pending()[0].fitness, (mean * n + high) / (n + 1));
  island.Merge();
  EXPECT_EQ(island.best()->id, 3u);
}

TEST(IslandTest, TheBestNeedsBestEvaluationsEvaluationsToOutrankOnceLuckyMembers) {
  Island island(0, 4, Scheme("tournament", 4, "reevaluation = 1.0\nbest_evaluations = 2"));
  island.Initialize(VectorEvolvable(3), 7);
  for (std::size_t k = 0; k < 4; ++k) island.Accept(k, static_cast<double>(k), false);
  island.Merge();
  // nobody has two evaluations yet: the fittest leads
  ASSERT_EQ(island.best()->id, 3u);
  std::int64_t generation = 1;
  // re-evaluates member `id` at `fitness`; the others come up and keep their mean
  auto again = [&](std::uint64_t id, double fitness) {
    for (int s = 0; s < 200; ++s) {
      island.Breed(9, generation++, true);
      ASSERT_TRUE(island.pending()[0].reevaluation);
      if (island.pending()[0].id == id) {
        island.Accept(0, fitness, false);
        island.Merge();
        return;
      }
      // the others are left at one evaluation: this slot is dropped
      island.pending().clear();
      island.Merge();
    }
    FAIL() << "member " << id << " never re-evaluated";
  };
  // member 1, evaluated twice at 1, outranks member 3's single 3
  again(1, 1.0);
  EXPECT_EQ(island.best()->id, 1u);
  EXPECT_EQ(island.best()->evaluations, 2);
  EXPECT_DOUBLE_EQ(island.best()->fitness, 1.0);
  // member 3 evaluated twice at a mean of 2.5 takes the lead back
  again(3, 2.0);
  EXPECT_EQ(island.best()->id, 3u);
  EXPECT_DOUBLE_EQ(island.best()->fitness, 2.5);
  // without re-evaluation the key changes nothing: the fittest single evaluation leads
  Island plain(0, 4, Scheme("tournament", 4, "best_evaluations = 5"));
  plain.Initialize(VectorEvolvable(3), 7);
  for (std::size_t k = 0; k < 4; ++k) plain.Accept(k, static_cast<double>(k), false);
  EXPECT_EQ(plain.best()->id, 3u);
}

TEST(IslandTest, ReevaluationChanceIsTheShareOfSlots) {
  Island island(0, 10, Scheme("tournament", 10, "reevaluation = 0.25"));
  island.Initialize(VectorEvolvable(3), 7);
  for (std::size_t k = 0; k < 10; ++k) island.Accept(k, static_cast<double>(k), false);
  island.Merge();
  int again = 0;
  const int steps = 2000;
  for (int s = 0; s < steps; ++s) {
    island.Breed(9, 1 + s / 10, true);
    again += island.pending()[0].reevaluation ? 1 : 0;
    island.Accept(0, -1.0, false);
    island.Merge();
    if (island.GenerationFull()) island.NextGeneration();
  }
  EXPECT_NEAR(static_cast<double>(again) / steps, 0.25, 0.03);
  EXPECT_EQ(island.next_id(), 10u + static_cast<std::uint64_t>(steps - again));
}

TEST(IslandTest, BadTextIsAnErrorNamingTheLine) {
  const std::string text = Evaluated(0, 2, 0).Serialize();
  auto load = [&](const std::string& t, const std::string& scheme = "tournament") {
    try {
      Island::Deserialize(t, "island.txt", Scheme(scheme, 2), LoadVector);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(load("nonsense\n").find("island.txt:1"), std::string::npos);
  EXPECT_NE(load(text, "generational").find("'tournament'"), std::string::npos);
  EXPECT_NE(load(text.substr(0, text.size() / 2)).find("island.txt"), std::string::npos);
  std::string bad = text;
  bad.replace(bad.find("next_id 2"), 9, "next_id x");
  EXPECT_NE(load(bad).find("island.txt:5"), std::string::npos);
  // any byte sequence: an error, never a crash
  for (std::size_t cut = 0; cut < text.size(); cut += 7) {
    std::string flipped = text;
    flipped[cut] = static_cast<char>(flipped[cut] ^ 0x5a);
    try {
      Island::Deserialize(flipped, "island.txt", Scheme("tournament", 2), LoadVector);
    } catch (const Error&) {
    }
  }
}

}  // namespace
}  // namespace evorof
