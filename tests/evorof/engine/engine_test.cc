#include "evorof/engine/engine.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "tests/common/csv_rows.h"
#include "tests/common/scratch_dir.h"
#include "tests/evorof/engine/test_evolvable.h"

namespace evorof {
namespace {

using testing::PairEnvironment;
using testing::SphereEnvironment;
using testing::VectorEvolvable;

std::vector<std::unique_ptr<Selection>> Selections(const std::string& scheme, int islands,
                                                   int population, const std::string& keys = "") {
  toml::table config = toml::parse(keys);
  ConfigSection section(&config, "t.toml", "selection", nullptr);
  std::vector<std::unique_ptr<Selection>> selections;
  for (int i = 0; i < islands; ++i)
    selections.push_back(MakeSelection(scheme, section, population));
  return selections;
}

EngineSettings Settings(std::uint64_t seed = 5) {
  EngineSettings s;
  s.seed = seed;
  s.population = 20;
  s.max_evaluations = 2000;
  s.fitness = FitnessByName("reported");
  return s;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(EngineTest, GenerationalImprovesTheSphereAndStopsAtTheBudget) {
  PlainWrapper wrapper(std::make_unique<SphereEnvironment>(5));
  VectorEvolvable prototype(5);
  Engine engine(Settings(), Selections("generational", 1, 20), wrapper, prototype, nullptr);
  const RunSummary summary = engine.Run();
  EXPECT_EQ(summary.evaluations, 2000);
  EXPECT_EQ(summary.stop_reason, "max_evaluations");
  // generation 0 evaluates 20, every later one 19 (the elite keeps its fitness)
  EXPECT_EQ(summary.generations, 1 + (2000 - 20 + 18) / 19);
  EXPECT_FALSE(summary.solved);
  // random vectors in [-1,1]^5 score about -2.4; evolution gets close to 0
  EXPECT_GT(summary.best_fitness, -0.01);
  ASSERT_NE(engine.best(0), nullptr);
  EXPECT_DOUBLE_EQ(engine.best(0)->fitness, summary.best_fitness);
}

TEST(EngineTest, TournamentImprovesTheSphere) {
  PlainWrapper wrapper(std::make_unique<SphereEnvironment>(5));
  VectorEvolvable prototype(5);
  Engine engine(Settings(), Selections("tournament", 1, 20, "tournament_size = 3"), wrapper,
                prototype, nullptr);
  const RunSummary summary = engine.Run();
  EXPECT_EQ(summary.evaluations, 2000);
  EXPECT_EQ(summary.generations, 100);  // population-sized steps
  EXPECT_GT(summary.best_fitness, -0.01);
}

TEST(EngineTest, SteadyStateGenerationsArePopulationSizedWithSeveralOffspringPerStep) {
  PlainWrapper wrapper(std::make_unique<SphereEnvironment>(3));
  VectorEvolvable prototype(3);
  EngineSettings s = Settings();
  s.population = 10;
  s.max_evaluations = 1000;
  Engine engine(s, Selections("tournament", 1, 10, "offspring = 3"), wrapper, prototype, nullptr);
  const RunSummary summary = engine.Run();
  EXPECT_EQ(summary.evaluations, 1000);
  // 10 initial + 990 offspring in steps of 3: generation ends carry the surplus over
  EXPECT_GE(summary.generations, 99);
  EXPECT_LE(summary.generations, 101);
}

TEST(EngineTest, StopsAtTheFirstCriterionReached) {
  PlainWrapper wrapper(std::make_unique<SphereEnvironment>(3));
  VectorEvolvable prototype(3);
  EngineSettings s = Settings();
  s.fitness_threshold = -0.05;
  Engine engine(s, Selections("generational", 1, 20), wrapper, prototype, nullptr);
  const RunSummary solved = engine.Run();
  EXPECT_TRUE(solved.solved);
  EXPECT_EQ(solved.stop_reason, "fitness_threshold");
  EXPECT_EQ(solved.solved_at_evaluation, solved.evaluations);
  EXPECT_GE(solved.best_fitness, -0.05);
  EXPECT_LT(solved.evaluations, 2000);

  s.fitness_threshold = 1.0;  // unreachable
  s.max_generations = 7;
  Engine by_generations(s, Selections("generational", 1, 20), wrapper, prototype, nullptr);
  const RunSummary g = by_generations.Run();
  EXPECT_FALSE(g.solved);
  EXPECT_EQ(g.stop_reason, "max_generations");
  EXPECT_EQ(g.generations, 7);
  EXPECT_EQ(g.evaluations, 20 + 6 * 19);
}

TEST(EngineTest, IslandsEvolveApartAndEachWritesItsBest) {
  PlainWrapper wrapper(std::make_unique<SphereEnvironment>(4));
  VectorEvolvable prototype(4);
  EngineSettings s = Settings();
  s.islands = 3;
  s.population = 10;
  s.max_evaluations = 600;
  const test_support::ScratchDir scratch("evorof_engine_test_islands");
  const std::string dir = scratch / "run";
  {
    RunDirectory directory(dir);
    Engine engine(s, Selections("generational", 3, 10, "elites = 0"), wrapper, prototype,
                  &directory);
    const RunSummary summary = engine.Run();
    EXPECT_EQ(summary.generations, 20);
    ASSERT_EQ(summary.islands.size(), 3u);
  }
  for (int i = 0; i < 3; ++i) {
    const std::string genome = ReadFile(dir + "/best/island-" + std::to_string(i) + ".genome");
    EXPECT_EQ(genome.rfind("vector ", 0), 0u) << genome;
  }
  // every row names an island; each island has 10 rows per generation
  std::istringstream csv(ReadFile(dir + "/fitness.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "evaluation,generation,island,individual,parents,fitness,genome_size");
  int rows = 0, per_island[3] = {0, 0, 0};
  while (std::getline(csv, line)) {
    ++rows;
    std::stringstream cells(line);
    std::string evaluation, generation, island;
    std::getline(cells, evaluation, ',');
    std::getline(cells, generation, ',');
    std::getline(cells, island, ',');
    EXPECT_EQ(std::stoi(evaluation), rows);
    ++per_island[std::stoi(island)];
  }
  EXPECT_EQ(rows, 600);
  EXPECT_EQ(per_island[0], 200);
  EXPECT_EQ(per_island[2], 200);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir + "/summary.json"));
  EXPECT_EQ(summary["evaluations"], 600);
  EXPECT_EQ(summary["seed"], 5);
  EXPECT_EQ(summary["islands"].size(), 3u);
}

TEST(EngineTest, SameSeedSameFitnessFileOtherSeedOther) {
  auto run = [](std::uint64_t seed, const std::string& scheme) {
    PlainWrapper wrapper(std::make_unique<SphereEnvironment>(4));
    VectorEvolvable prototype(4);
    EngineSettings s = Settings(seed);
    s.islands = 2;
    s.max_evaluations = 500;
    const test_support::ScratchDir scratch("evorof_engine_test_determinism");
    const std::string dir = scratch / "run";
    {
      RunDirectory directory(dir);
      Engine engine(s, Selections(scheme, 2, 20, scheme == "tournament" ? "mating = true" : ""),
                    wrapper, prototype, &directory);
      engine.Run();
    }
    const std::string csv = ReadFile(dir + "/fitness.csv");
    return csv;
  };
  for (const std::string scheme : {"generational", "tournament"}) {
    const std::string a = run(11, scheme), b = run(11, scheme), c = run(12, scheme);
    EXPECT_EQ(a, b) << scheme;
    EXPECT_NE(a, c) << scheme;
  }
}

TEST(EngineTest, MigrationChangesTheRunAndStaysDeterministic) {
  auto run = [](int interval) {
    PlainWrapper wrapper(std::make_unique<SphereEnvironment>(4));
    VectorEvolvable prototype(4);
    EngineSettings s = Settings(21);
    s.islands = 3;
    s.population = 10;
    s.max_evaluations = 600;
    s.migration_interval = interval;
    const test_support::ScratchDir scratch("evorof_engine_test_migration");
    const std::string dir = scratch / "run";
    {
      RunDirectory directory(dir);
      Engine engine(s, Selections("generational", 3, 10), wrapper, prototype, &directory);
      engine.Run();
    }
    const std::string csv = ReadFile(dir + "/fitness.csv");
    return csv;
  };
  const std::string off = run(0), every_two = run(2);
  EXPECT_NE(off, every_two);
  EXPECT_EQ(every_two, run(2));
  // migrants are not evaluated again: the same number of rows
  EXPECT_EQ(std::count(off.begin(), off.end(), '\n'),
            std::count(every_two.begin(), every_two.end(), '\n'));
}

TEST(EngineTest, EpisodeSeedsComeFromIslandGenerationAndIndividual) {
  auto environment = std::make_unique<SphereEnvironment>(2);
  SphereEnvironment* sphere = environment.get();
  PlainWrapper wrapper(std::move(environment));
  VectorEvolvable prototype(2);
  EngineSettings s = Settings(99);
  s.population = 4;
  s.max_evaluations = 8;
  Engine engine(s, Selections("generational", 1, 4), wrapper, prototype, nullptr);
  engine.Run();
  ASSERT_EQ(sphere->seeds.size(), 8u);
  EXPECT_EQ(sphere->seeds[0], StreamSeed(99, 0, 0, 0, SeedPurpose::kEpisode));
  EXPECT_EQ(sphere->seeds[3], StreamSeed(99, 0, 0, 3, SeedPurpose::kEpisode));
  // generation 1: the elite is kept, the new children are individuals 4, 5, 6
  EXPECT_EQ(sphere->seeds[4], StreamSeed(99, 0, 1, 4, SeedPurpose::kEpisode));
  EXPECT_EQ(sphere->seeds[6], StreamSeed(99, 0, 1, 6, SeedPurpose::kEpisode));
}

// records whether each generation's children were bred with structural mutation
class PhaseProbe : public SphereEnvironment {
 public:
  PhaseProbe() : SphereEnvironment(1) {}
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override {
    const auto& v = dynamic_cast<const VectorEvolvable&>(controller);
    if (!v.mutations.empty()) last_flags.push_back(v.mutations.back());
    return SphereEnvironment::RunEpisode(controller, seed);
  }
  std::vector<bool> last_flags;
};

TEST(EngineTest, EantPhasesAlternateExploitationAndExploration) {
  auto environment = std::make_unique<PhaseProbe>();
  PhaseProbe* probe = environment.get();
  PlainWrapper wrapper(std::move(environment));
  VectorEvolvable prototype(1);
  EngineSettings s = Settings();
  s.population = 3;
  s.max_generations = 8;
  s.max_evaluations = 1000;
  s.exploitation_generations = 2;
  s.exploration_generations = 1;
  Engine engine(s, Selections("generational", 1, 3, "elites = 0\nmating = false"), wrapper,
                prototype, nullptr);
  engine.Run();
  // generations 1..7: weights, weights, structure, weights, weights, structure, weights
  const std::vector<bool> expected = {false, false, true, false, false, true, false};
  ASSERT_EQ(probe->last_flags.size(), 7u * 3u);
  for (std::size_t g = 0; g < expected.size(); ++g)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(probe->last_flags[g * 3 + k], expected[g]) << g;

  // off by default: always structural
  auto environment2 = std::make_unique<PhaseProbe>();
  PhaseProbe* probe2 = environment2.get();
  PlainWrapper wrapper2(std::move(environment2));
  s.exploitation_generations = 0;
  Engine engine2(s, Selections("generational", 1, 3, "elites = 0"), wrapper2, prototype, nullptr);
  engine2.Run();
  for (bool flag : probe2->last_flags) EXPECT_TRUE(flag);
}

// a task with its own success criterion and a champion test
class GatedSphere : public SphereEnvironment {
 public:
  GatedSphere() : SphereEnvironment(2) {}
  bool has_champion_test() const override { return true; }
  ChampionReport ChampionTest(Evolvable& controller, std::uint64_t seed) override {
    ++tests;
    const EpisodeRecord record = RunEpisode(controller, seed);
    ChampionReport report;
    report.passed = record.reported > -0.001;
    report.details["value"] = record.reported;
    return report;
  }
  int tests = 0;
};

TEST(EngineTest, ChampionTestDecidesWhenTheTaskHasOne) {
  auto environment = std::make_unique<GatedSphere>();
  GatedSphere* gated = environment.get();
  PlainWrapper wrapper(std::move(environment));
  VectorEvolvable prototype(2, 0.05);
  EngineSettings s = Settings();
  s.fitness_threshold = -0.5;  // a necessary condition; the champion test decides
  s.max_evaluations = 20000;
  Engine engine(s, Selections("generational", 1, 20), wrapper, prototype, nullptr);
  const RunSummary summary = engine.Run();
  EXPECT_TRUE(summary.solved);
  EXPECT_GT(summary.best_fitness, -0.001);
  EXPECT_GT(gated->tests, 1);
  EXPECT_EQ(summary.champion_test["passed"], true);
  EXPECT_EQ((summary.evaluations - 20) % 19, 0);  // solved at the end of a generation
}

// the sphere with a validation that prefers a first output near -0.5 (evolution: near 0.5)
class ValidatedSphere : public SphereEnvironment {
 public:
  ValidatedSphere() : SphereEnvironment(2) {}
  bool has_validation() const override { return true; }
  double Validate(Evolvable& controller, std::uint64_t seed) override {
    std::vector<double> out(2, 0.0);
    controller.MakeBrain()->Step(0.0, {}, out);
    validation_seeds.push_back(seed);
    ++validations;
    return -std::abs(out[0] + 0.5);
  }
  int validations = 0;
  std::vector<std::uint64_t> validation_seeds;
};

TEST(EngineTest, ValidatedFinalistsChooseEachIslandsBest) {
  auto environment = std::make_unique<ValidatedSphere>();
  ValidatedSphere* validated = environment.get();
  PlainWrapper wrapper(std::move(environment));
  VectorEvolvable prototype(2);
  EngineSettings s = Settings();
  s.islands = 2;
  s.population = 10;
  s.max_evaluations = 200;
  s.validated_finalists = 4;
  const test_support::ScratchDir scratch("evorof_engine_test_validation");
  const std::string dir = scratch / "run";
  {
    RunDirectory directory(dir);
    Engine engine(s, Selections("generational", 2, 10), wrapper, prototype, &directory);
    const RunSummary summary = engine.Run();
    ASSERT_EQ(summary.validation.size(), 2u);
    // per island: the best ever and the population's best 4 (the best ever among them, or not)
    EXPECT_GE(validated->validations, 8);
    EXPECT_LE(validated->validations, 10);
    for (int i = 0; i < 2; ++i) {
      const nlohmann::json& v = summary.validation[static_cast<std::size_t>(i)];
      EXPECT_EQ(v["island"], i);
      const Individual* best = engine.best(i);
      ASSERT_NE(best, nullptr);
      // the island's best is the chosen finalist: its score is the highest of them
      EXPECT_EQ(v["individual"].get<std::uint64_t>(), best->id);
      EXPECT_GE(v["score"].get<double>(), v["best_ever_score"].get<double>());
      std::vector<double> out(2, 0.0);
      best->controller->MakeBrain()->Step(0.0, {}, out);
      EXPECT_DOUBLE_EQ(v["score"].get<double>(), -std::abs(out[0] + 0.5));
      // every other top-4 member of the population scores no higher
      for (const Individual& ind : engine.islands()[static_cast<std::size_t>(i)].Emigrants(4)) {
        std::vector<double> o(2, 0.0);
        ind.controller->MakeBrain()->Step(0.0, {}, o);
        EXPECT_LE(-std::abs(o[0] + 0.5), v["score"].get<double>());
      }
      // best/ holds the chosen
      EXPECT_EQ(ReadFile(dir + "/best/island-" + std::to_string(i) + ".genome"),
                best->controller->Serialize());
    }
    // the seeds are the finalists' own: purpose 7 of their island, generation and id
    EXPECT_EQ(validated->validation_seeds[0],
              StreamSeed(s.seed, 0, summary.generations - 1,
                         summary.validation[0]["best_ever"].get<std::uint64_t>(),
                         SeedPurpose::kValidate));
  }
  const nlohmann::json written = nlohmann::json::parse(ReadFile(dir + "/summary.json"));
  EXPECT_EQ(written["validation"].size(), 2u);
}

// an environment that fails after some evaluations (like a broken external process)
class FailingSphere : public SphereEnvironment {
 public:
  FailingSphere() : SphereEnvironment(2) {}
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override {
    if (++calls > 45) throw Error(SourceLocation{"env", 3, "line 'obs nan'"}, "broken");
    return SphereEnvironment::RunEpisode(controller, seed);
  }
  int calls = 0;
};

TEST(EngineTest, AnErrorStopsTheRunAfterFlushingWhatWasDone) {
  PlainWrapper wrapper(std::make_unique<FailingSphere>());
  VectorEvolvable prototype(2);
  const test_support::ScratchDir scratch("evorof_engine_test_error");
  const std::string dir = scratch / "run";
  {
    RunDirectory directory(dir);
    Engine engine(Settings(), Selections("generational", 1, 20), wrapper, prototype, &directory);
    EXPECT_THROW(engine.Run(), Error);
  }
  std::istringstream csv(ReadFile(dir + "/fitness.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 45);  // every evaluation that finished before the failure
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir + "/summary.json"));
  EXPECT_EQ(summary["stop_reason"], "error");
  EXPECT_NE(summary["error"].get<std::string>().find("broken"), std::string::npos);
}

using testing::CsvRows;

TEST(EngineTest, SeveralAgentsEvolveOneIslandEachFromSharedEpisodes) {
  auto owned = std::make_unique<PairEnvironment>();
  PairEnvironment* pair = owned.get();
  PlainWrapper wrapper(std::move(owned));
  VectorEvolvable prototype(2);
  EngineSettings settings = Settings();
  settings.islands = 2;
  settings.population = 8;
  settings.max_generations = 30;
  settings.max_evaluations = 1000000;
  const test_support::ScratchDir scratch("evorof_engine_test_pair");
  const std::string dir = scratch / "run";
  RunSummary summary;
  {
    RunDirectory directory(dir);
    Engine engine(settings, Selections("generational", 2, 8), wrapper, prototype, &directory);
    summary = engine.Run();
    ASSERT_EQ(engine.islands().size(), 2u);
  }
  EXPECT_EQ(summary.stop_reason, "max_generations");
  // one episode per pair of offspring: 8 + 29 * 7 episodes, two evaluations each
  EXPECT_EQ(pair->finished.size(), 8u + 29 * 7);
  EXPECT_EQ(summary.evaluations, 2 * (8 + 29 * 7));
  EXPECT_EQ(pair->finished.back().first, 29);
  EXPECT_EQ(pair->best_seen, 2);
  EXPECT_EQ(summary.ToJson(5)["pair_best_count"], 2);
  // both objectives are reachable together: each island learns its part
  EXPECT_GT(summary.islands[0].fitness, -0.01);
  EXPECT_GT(summary.islands[1].fitness, -0.01);
  // fitness.csv: the rows of an episode follow each other, agents in order, metrics at the end
  const auto rows = CsvRows(dir + "/fitness.csv");
  ASSERT_EQ(rows[0].size(), 9u);
  EXPECT_EQ(rows[0][7], "own");
  EXPECT_EQ(rows[0][8], "other");
  EXPECT_EQ(rows[1][2], "0");
  EXPECT_EQ(rows[2][2], "1");
  EXPECT_EQ(rows[1][7], rows[2][8]);  // agent 0's own output is what agent 1 saw
  // generations.csv: a row per island and generation
  EXPECT_EQ(CsvRows(dir + "/generations.csv").size(), 1u + 30 * 2);
  EXPECT_TRUE(std::filesystem::exists(dir + "/best/island-1.genome"));
}

TEST(EngineTest, AnAgentThatStopsTakingPartLeavesItsIslandWaiting) {
  PlainWrapper wrapper(std::make_unique<PairEnvironment>(/*decline_after=*/5));
  VectorEvolvable prototype(2);
  EngineSettings settings = Settings();
  settings.islands = 2;
  settings.population = 4;
  settings.max_generations = 6;
  settings.max_evaluations = 1000000;
  const test_support::ScratchDir scratch("evorof_engine_test_decline");
  const std::string dir = scratch / "run";
  RunSummary summary;
  {
    RunDirectory directory(dir);
    Engine engine(settings, Selections("generational", 2, 4), wrapper, prototype, &directory);
    summary = engine.Run();
    // island 1 evaluated the first 4 episodes' members and one of generation 1, then waits
    EXPECT_EQ(engine.islands()[1].Unevaluated().size(), 2u);
  }
  std::map<std::string, int> per_island;
  for (const auto& row : CsvRows(dir + "/fitness.csv"))
    if (row[0] != "evaluation") ++per_island[row[2]];
  EXPECT_EQ(per_island["0"], 4 + 5 * 3);
  EXPECT_EQ(per_island["1"], 5);
  EXPECT_EQ(summary.generations, 6);
}

TEST(EngineTest, EveryAgentDecliningStopsTheRun) {
  // one agent whose controller never takes part
  class Idle : public SphereEnvironment {
   public:
    Idle() : SphereEnvironment(1) {}
    EpisodeRecord RunEpisode(Evolvable&, std::uint64_t) override {
      EpisodeRecord r;
      r.took_part = false;
      return r;
    }
  };
  PlainWrapper wrapper(std::make_unique<Idle>());
  VectorEvolvable prototype(1);
  Engine engine(Settings(), Selections("tournament", 1, 20), wrapper, prototype, nullptr);
  const RunSummary summary = engine.Run();
  EXPECT_EQ(summary.stop_reason, "no_agents");
  EXPECT_EQ(summary.evaluations, 0);
}

}  // namespace
}  // namespace evorof
