// The organism commands of build/bin/evorof (`run` of an organism experiment file and
// `replay-organism`): exit codes, the summary as the last stdout line, the replay.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/common/last_json_line.h"
#include "tests/common/scratch_dir.h"

namespace {

std::string Cli() {
  const char* bin = std::getenv("EVOROF_BIN");
  return std::string(bin ? bin : "build/bin") + "/evorof";
}

// runs `args`, returns the exit code; stdout into `out`
int RunCli(const std::string& args, std::string& out) {
  // a fresh directory: test programs of other checkouts may run at the same time
  const test_support::ScratchDir scratch("organism_cli_test");
  const std::string file = scratch / "stdout";
  const int status = std::system((Cli() + " " + args + " > " + file + " 2>/dev/null").c_str());
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return WEXITSTATUS(status);
}

nlohmann::json LastLine(const std::string& text) { return evorof::testing::LastJsonLine(text); }

const std::string kSmall =
    "experiments/caterpillar_cpg.toml --quiet "
    "--set environment.morphology=tests/experiments/data/chain2.urdf "
    "--set evolution.population=3 --set stop.max_generations=2 --set environment.ticks=60";

TEST(OrganismCli, RunThenReplay) {
  const test_support::ScratchDir scratch("organism_cli_run");
  const std::string dir = scratch / "run";
  std::string out;
  ASSERT_EQ(RunCli("run " + kSmall + " --seed 4 --out " + dir, out), 0) << out;
  const nlohmann::json summary = LastLine(out);
  EXPECT_EQ(summary["seed"], 4);
  EXPECT_EQ(summary["modules"], 2);
  EXPECT_EQ(summary["generations"], 2);
  ASSERT_EQ(RunCli("replay-organism " + dir + " --csv " + dir + "/replay.csv", out), 0) << out;
  const nlohmann::json replay = LastLine(out);
  EXPECT_EQ(replay["displacement_m"], summary["best_displacement_m"]);
  // the replay's hinge column of module 0 equals the run's hinges.csv column
  std::ifstream a(dir + "/hinges.csv"), b(dir + "/replay.csv");
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  EXPECT_EQ(lb, la + ",com.x,com.y,com.z");  // one naming: hinges.csv, com.csv, robot3d run
  int rows = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    EXPECT_EQ(la.substr(0, la.find(',', la.find(',') + 1)),
              lb.substr(0, lb.find(',', lb.find(',') + 1)));
    ++rows;
  }
  EXPECT_EQ(rows, 61);
  // a longer replay
  ASSERT_EQ(RunCli("replay-organism " + dir + " --duration 1.0", out), 0);
  EXPECT_EQ(LastLine(out)["ticks"], 200);
}

TEST(OrganismCli, BadInputIsExitCodeTwo) {
  const test_support::ScratchDir scratch("organism_cli_bad");
  std::string out;
  EXPECT_EQ(RunCli("run " + kSmall + " --set environment.bogus=1 --out " + scratch / "run", out),
            2);
  EXPECT_EQ(RunCli("run no/such/file.toml", out), 2);
  EXPECT_EQ(RunCli("replay-organism /no/such/run", out), 2);
  EXPECT_EQ(RunCli("replay-organism /tmp --duration -1", out), 2);
}

// a replay refuses what a run refuses: a failing module the morphology does not have, keys
// that no setting reads (misspelt), at any level of the file
TEST(OrganismCli, AReplayRefusesWhatARunRefuses) {
  const test_support::ScratchDir scratch("organism_cli_replay_bad");
  const std::string dir = scratch / "run";
  std::string out;
  ASSERT_EQ(RunCli("run " + kSmall + " --seed 4 --out " + dir, out), 0) << out;
  std::ifstream in(dir + "/best/organism.json");
  const nlohmann::json organism = nlohmann::json::parse(in);
  auto replay = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = organism;
    edit(j);
    const std::string file = scratch / "edited.json";
    std::ofstream(file) << j.dump();
    return RunCli("replay-organism " + file, out);
  };
  EXPECT_EQ(replay([](nlohmann::json&) {}), 0);
  EXPECT_EQ(replay([](nlohmann::json& j) { j["settings"]["failure_module"] = 99; }), 2);
  EXPECT_EQ(replay([](nlohmann::json& j) { j["settings"]["failure_module"] = 2; }), 2);
  EXPECT_EQ(replay([](nlohmann::json& j) { j["settings"]["failure_module"] = 1; }), 0);
  EXPECT_EQ(replay([](nlohmann::json& j) { j["modulez"] = 1; }), 2);
  EXPECT_EQ(replay([](nlohmann::json& j) { j["settings"]["tikcs"] = 60; }), 2);
  EXPECT_EQ(replay([](nlohmann::json& j) { j["settings"]["simulation"]["sed"] = 1; }), 2);
}

}  // namespace
