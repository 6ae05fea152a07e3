// Engine::SpreadIslands: a run shared by ranks that each own some islands gives the run
// directory of one process. The ranks here are threads of this test joined by in-memory
// collectives (the MPI job's are tested by tests/evorof/app/cli_mpi_test.sh).

#include <barrier>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "evorof/engine/engine.h"
#include "tests/common/scratch_dir.h"
#include "tests/evorof/engine/test_evolvable.h"

namespace evorof {
namespace {

using testing::LoadVector;
using testing::SphereEnvironment;
using testing::VectorEvolvable;

// collectives between `size` threads: every call is one step all of them take
class ThreadGroup {
 public:
  explicit ThreadGroup(int size)
      : size_(size), slots_(static_cast<std::size_t>(size)), sync_(size) {}

  RankGroup For(int rank) {
    RankGroup group;
    group.rank = rank;
    group.size = size_;
    group.name = "thread " + std::to_string(rank);
    group.all_gather = [this, rank](const std::string& text) { return Exchange(rank, text); };
    group.gather = [this, rank](const std::string& text) {
      std::vector<std::string> all = Exchange(rank, text);
      return rank == 0 ? all : std::vector<std::string>{};
    };
    group.broadcast = [this, rank](const std::string& text) { return Exchange(rank, text)[0]; };
    group.error_is_collective = [] {};
    return group;
  }

 private:
  std::vector<std::string> Exchange(int rank, const std::string& text) {
    slots_[static_cast<std::size_t>(rank)] = text;
    sync_.arrive_and_wait();
    std::vector<std::string> all = slots_;
    sync_.arrive_and_wait();
    return all;
  }

  int size_;
  std::vector<std::string> slots_;
  std::barrier<> sync_;
};

// the sphere with a metric, a count of the episodes it was told of and what FinishRun got
class CountingSphere : public SphereEnvironment {
 public:
  CountingSphere(std::uint64_t failing_seed, bool champion_test)
      : SphereEnvironment(3), failing_seed_(failing_seed), champion_test_(champion_test) {}
  bool has_champion_test() const override { return champion_test_; }
  bool has_validation() const override { return true; }
  double Validate(Evolvable& controller, std::uint64_t seed) override {
    std::vector<double> out(3, 0.0);
    controller.MakeBrain()->Step(0.0, {}, out);
    return -std::abs(out[1] + 0.3) + static_cast<double>(seed % 7) * 1e-9;
  }
  ChampionReport ChampionTest(Evolvable& controller, std::uint64_t seed) override {
    ChampionReport report;
    report.details["value"] = SphereEnvironment::RunEpisode(controller, seed).reported;
    report.passed = report.details["value"].get<double>() > -0.01;
    return report;
  }
  std::vector<std::string> metric_names() const override { return {"first"}; }
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override {
    if (failing_seed_ != 0 && seed == failing_seed_)
      throw Error(SourceLocation{"env", 1, ""}, "broken");
    EpisodeRecord record = SphereEnvironment::RunEpisode(controller, seed);
    std::vector<double> out(3, 0.0);
    controller.MakeBrain()->Step(0.0, {}, out);
    record.metrics.push_back({"first", out[0]});
    return record;
  }
  void EpisodeFinished(std::int64_t, const EpisodeRecords&) override { ++episodes; }
  nlohmann::json FinishRun(std::span<Evolvable* const> best, const std::string&) override {
    int present = 0;
    for (Evolvable* b : best) present += b ? 1 : 0;
    return {{"best_present", present}};
  }
  int episodes = 0;

 private:
  std::uint64_t failing_seed_;
  bool champion_test_;
};

struct RunSetup {
  std::string selection = "generational";
  std::string selection_keys;
  int islands = 4;
  int population = 12;
  std::int64_t max_evaluations = 700;
  double fitness_threshold = std::numeric_limits<double>::infinity();
  int migration_interval = 2;
  std::string topology = "ring";
  std::uint64_t failing_seed = 0;
  bool champion_test = false;
  int champion_tests = 1;
  int validated_finalists = 0;
  int exploitation_generations = 0;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Outcome {
  std::map<std::string, std::string> files;  ///< run directory files (summary untimed)
  int episodes = 0;                          ///< EpisodeFinished calls on rank 0
  std::string error;
};

// one run on `ranks` threads (0: one process, no SpreadIslands)
Outcome RunOn(int ranks, const RunSetup& setup, const std::string& name) {
  std::string scratch_name = "evorof_spread_test_";
  scratch_name.append(name).append("_").append(std::to_string(ranks));
  const test_support::ScratchDir scratch(scratch_name);
  const std::string dir = scratch / "run";
  EngineSettings s;
  s.seed = 11;
  s.islands = setup.islands;
  s.population = setup.population;
  s.max_evaluations = setup.max_evaluations;
  s.fitness_threshold = setup.fitness_threshold;
  s.migration_interval = setup.migration_interval;
  s.migration_topology = setup.topology;
  s.checkpoint_interval_s = 0.0;
  s.champion_tests = setup.champion_tests;
  s.validated_finalists = setup.validated_finalists;
  s.exploitation_generations = setup.exploitation_generations;
  s.fitness = FitnessByName("reported");
  Outcome outcome;
  std::mutex error_mutex;
  auto rank_run = [&](int rank, RankGroup* group) {
    CountingSphere* environment = nullptr;
    auto owned = std::make_unique<CountingSphere>(setup.failing_seed, setup.champion_test);
    environment = owned.get();
    PlainWrapper wrapper(std::move(owned));
    VectorEvolvable prototype(3);
    std::optional<RunDirectory> directory;
    if (rank == 0) directory.emplace(dir);
    toml::table config = toml::parse(setup.selection_keys);
    ConfigSection section(&config, "t.toml", "selection", nullptr);
    std::vector<std::unique_ptr<Selection>> selections;
    for (int i = 0; i < setup.islands; ++i)
      selections.push_back(MakeSelection(setup.selection, section, setup.population));
    Engine engine(s, std::move(selections), wrapper, prototype, directory ? &*directory : nullptr);
    if (group) engine.SpreadIslands(*group, LoadVector);
    try {
      engine.Run();
    } catch (const Error& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (rank == 0) outcome.error = e.what();
    }
    if (rank == 0) outcome.episodes = environment->episodes;
  };
  if (ranks == 0) {
    rank_run(0, nullptr);
  } else {
    ThreadGroup threads(ranks);
    std::vector<RankGroup> groups;
    for (int r = 0; r < ranks; ++r) groups.push_back(threads.For(r));
    std::vector<std::thread> pool;
    for (int r = 0; r < ranks; ++r)
      pool.emplace_back(rank_run, r, &groups[static_cast<std::size_t>(r)]);
    for (std::thread& t : pool) t.join();
  }
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = std::filesystem::relative(entry.path(), dir).string();
    if (relative.rfind("log", 0) == 0) continue;
    std::string text = Slurp(entry.path().string());
    if (relative == "summary.json") {
      nlohmann::json j = nlohmann::json::parse(text);
      j.erase("wall_time_s");
      text = j.dump();
    }
    outcome.files[relative] = text;
  }
  return outcome;
}

void ExpectSameRun(const Outcome& one, const Outcome& spread, const std::string& what) {
  EXPECT_EQ(one.error, spread.error) << what;
  EXPECT_EQ(one.episodes, spread.episodes) << what;
  ASSERT_FALSE(one.files.empty()) << what;
  for (const auto& [name, text] : one.files) {
    ASSERT_TRUE(spread.files.count(name)) << what << ": no " << name;
    EXPECT_EQ(text, spread.files.at(name)) << what << ": " << name << " differs";
  }
  EXPECT_EQ(one.files.size(), spread.files.size()) << what;
}

TEST(EngineSpreadTest, IslandsOverRanksGiveTheFilesOfOneProcessForEveryTopology) {
  for (const std::string topology : {"ring", "random", "full"}) {
    RunSetup setup;
    setup.topology = topology;
    const Outcome one = RunOn(0, setup, topology);
    EXPECT_TRUE(one.files.count("checkpoint.json"));
    EXPECT_TRUE(one.files.count("best/island-3.genome"));
    EXPECT_EQ(nlohmann::json::parse(one.files.at("summary.json"))["best_present"], 4);
    for (int ranks : {1, 2, 3})
      ExpectSameRun(one, RunOn(ranks, setup, topology),
                    topology + " on " + std::to_string(ranks) + " ranks");
  }
}

TEST(EngineSpreadTest, CmaEsSearchesOverRanksGiveTheFilesOfOneProcess) {
  RunSetup setup;
  setup.selection = "cma_es";
  setup.selection_keys = "sigma = 0.3\nstructures = 2\n";
  setup.exploitation_generations = 4;
  // 48 + 12 x 44 evaluations and 20 of generation 13, an exploitation generation (bred after
  // generation 12's end: the last checkpoint)
  setup.max_evaluations = 596;
  const Outcome one = RunOn(0, setup, "cma_es");
  // the last checkpoint holds every island's search
  EXPECT_NE(one.files.at("checkpoint.json").find("strategy "), std::string::npos);
  for (int ranks : {1, 2, 3})
    ExpectSameRun(one, RunOn(ranks, setup, "cma_es"), "cma_es on " + std::to_string(ranks) + " ranks");
}

TEST(EngineSpreadTest, TheRunStopsAtTheFirstSolvingEvaluationOfAllRanks) {
  RunSetup setup;
  setup.fitness_threshold = -0.05;
  setup.max_evaluations = 100000;
  const Outcome one = RunOn(0, setup, "solve");
  const nlohmann::json summary = nlohmann::json::parse(one.files.at("summary.json"));
  ASSERT_EQ(summary["stop_reason"], "fitness_threshold");
  EXPECT_TRUE(one.files.count("best/champion.genome"));
  // solved by island 1: on rank 0 of 2 and 3 ranks, on rank 1 of 4
  ASSERT_EQ(summary["solution"]["island"], 1);
  for (int ranks : {2, 3, 4}) ExpectSameRun(one, RunOn(ranks, setup, "solve"), "solve");
}

TEST(EngineSpreadTest, ChampionTestsRunOnTheOwnersUntilTheFirstPassInIslandOrder) {
  RunSetup setup;
  setup.champion_test = true;
  setup.champion_tests = 2;
  setup.fitness_threshold = -0.2;  // admits champions to the test, which decides
  setup.max_evaluations = 100000;
  const Outcome one = RunOn(0, setup, "champion");
  const nlohmann::json summary = nlohmann::json::parse(one.files.at("summary.json"));
  ASSERT_EQ(summary["stop_reason"], "fitness_threshold");
  ASSERT_EQ(summary["champion_test"]["passed"], true);
  EXPECT_TRUE(one.files.count("best/champion.genome"));
  for (int ranks : {2, 3, 4}) ExpectSameRun(one, RunOn(ranks, setup, "champion"), "champion");
}

TEST(EngineSpreadTest, FinalistsAreValidatedOnTheirOwnersAsInOneProcess) {
  RunSetup setup;
  setup.validated_finalists = 3;
  const Outcome one = RunOn(0, setup, "validation");
  const nlohmann::json summary = nlohmann::json::parse(one.files.at("summary.json"));
  ASSERT_EQ(summary["validation"].size(), 4u);
  for (int ranks : {2, 3}) ExpectSameRun(one, RunOn(ranks, setup, "validation"), "validation");
}

TEST(EngineSpreadTest, SteadyStateWithReevaluationIsThatOfOneProcess) {
  RunSetup setup;
  setup.selection = "tournament";
  setup.selection_keys = "reevaluation = 0.3\nbest_evaluations = 2";
  setup.max_evaluations = 500;
  const Outcome one = RunOn(0, setup, "steady");
  for (int ranks : {2, 4}) ExpectSameRun(one, RunOn(ranks, setup, "steady"), "steady state");
}

TEST(EngineSpreadTest, AFailedEpisodeStopsEveryRankWhereOneProcessStops) {
  RunSetup setup;
  // an episode of island 2 in generation 3 fails: the rows before it in job order stay
  setup.failing_seed = StreamSeed(11, 2, 3, 40, SeedPurpose::kEpisode);
  const Outcome one = RunOn(0, setup, "failure");
  ASSERT_NE(one.error.find("broken"), std::string::npos) << one.error;
  for (int ranks : {2, 3}) ExpectSameRun(one, RunOn(ranks, setup, "failure"), "failure");
}

TEST(EngineSpreadTest, EachRankOwnsABlockOfIslands) {
  std::vector<int> owners;
  for (int i = 0; i < 8; ++i) owners.push_back(IslandOwner(i, 8, 3));
  EXPECT_EQ(owners, (std::vector<int>{0, 0, 0, 1, 1, 1, 2, 2}));
  EXPECT_EQ(IslandOwner(3, 4, 4), 3);
  EXPECT_EQ(IslandOwner(0, 1, 5), 0);
  EXPECT_THROW(IslandOwner(4, 4, 2), std::logic_error);
}

}  // namespace
}  // namespace evorof
