// Experiment checks of the shipped caterpillar experiment (label slow, docs/benchmarks.md):
// fitness rises over the paper-sized run, and an on-line organism keeps moving after a module
// fails.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evorof/engine/run_directory.h"
#include "tests/common/scratch_dir.h"
#include "tests/experiments/organism_run.h"

namespace evorof::locomotion {
namespace {

std::vector<std::vector<double>> Rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    std::string c;
    while (std::getline(cells, c, ',')) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

TEST(LocomotionSlow, CaterpillarFitnessRises) {
  const test_support::ScratchDir scratch("locomotion_slow_rise");
  for (std::uint64_t seed : {1u, 2u}) {
    ExperimentOptions options;
    options.seed = seed;
    Experiment e = testing::Load("experiments/caterpillar_cpg.toml", options);
    const std::string dir = scratch / ("seed" + std::to_string(seed));
    {
      RunDirectory d(dir);
      testing::RunOrganism(std::move(e), &d);
    }
    // mean over modules of the population mean, per generation
    std::map<int, std::vector<double>> means;
    for (const auto& r : Rows(dir + "/generations.csv"))
      means[static_cast<int>(r[0])].push_back(r[3]);
    ASSERT_EQ(means.size(), 30u);
    auto mean_of = [&](int g0, int g1) {
      double s = 0;
      int n = 0;
      for (int g = g0; g < g1; ++g)
        for (double v : means[g]) s += v, ++n;
      return s / n;
    };
    EXPECT_GT(mean_of(25, 30), mean_of(0, 5)) << "seed " << seed;
  }
}

TEST(LocomotionSlow, OnLineOrganismKeepsMovingAfterAFailure) {
  ExperimentOptions options;
  options.seed = 1;
  options.overrides = {"environment.mode=on-line", "environment.settle_ticks=100",
                       "environment.failure_module=2", "environment.failure_window=150"};
  Experiment e = testing::Load("experiments/caterpillar_cpg.toml", options);
  const test_support::ScratchDir scratch("locomotion_slow_failure");
  const std::string dir = scratch / "run";
  {
    RunDirectory d(dir);
    testing::RunOrganism(std::move(e), &d);
  }
  const auto w = Rows(dir + "/windows.csv");
  ASSERT_EQ(w.size(), 300u);  // tournament: 10 x 30 windows
  EXPECT_EQ(w[149][7], 5);
  EXPECT_EQ(w[150][7], 4);
  // net centre-of-mass speed over the windows after the failure (any direction)
  const double dx = w.back()[3] - w[149][3], dy = w.back()[4] - w[149][4];
  const double speed = std::hypot(dx, dy) / (w.back()[2] - w[149][2]);
  EXPECT_GT(speed, 0.002);
}

}  // namespace
}  // namespace evorof::locomotion
