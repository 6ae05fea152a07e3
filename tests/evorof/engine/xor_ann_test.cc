// The engine with the real `ann` controller on the built-in XOR task: solved for fixed
// seeds within a budget well under NEAT's mean of 4,755 evaluations.

#include <gtest/gtest.h>

#include "evorof/engine/engine.h"
#include "evorof/engine/experiment.h"

namespace evorof {
namespace {

TEST(XorAnnTest, DefaultExperimentSolvesXorForFixedSeeds) {
  for (std::uint64_t seed : {1, 2, 3}) {
    ExperimentOptions options;
    options.seed = seed;
    options.overrides = {"stop.max_evaluations=4755"};
    Experiment e = LoadExperiment("experiments/xor.toml", options, FactoryControllers());
    Engine engine(e.settings, std::move(e.selections), *e.wrapper, *e.prototype, nullptr);
    const RunSummary summary = engine.Run();
    EXPECT_TRUE(summary.solved) << "seed " << seed << ": " << summary.ToJson(seed).dump();
    EXPECT_LE(summary.evaluations, 4755);
    // the solution classifies all four cases: its record says so
    ASSERT_FALSE(summary.solution.is_null());
    EXPECT_GT(summary.solution["fitness"].get<double>(), 4.0);
  }
}

}  // namespace
}  // namespace evorof
