#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/common/function_controller.h"

#include "evorof/common/error.h"
#include "evorof/common/rng.h"
#include "evorof/fitness/fitness.h"
#include "evorof/tasks/pole_physics.h"
#include "evorof/tasks/pole_tasks.h"
#include "evorof/tasks/xor_task.h"

namespace evorof {
namespace {

using testing::FunctionController;

FunctionController Constant(ControllerShape shape, double value) {
  return FunctionController(shape, [value](auto, std::span<double> out) { out[0] = value; });
}

ConfigSection Empty() {
  static const toml::table empty;
  return ConfigSection(&empty, "t.toml", "environment", nullptr);
}

// the double-pole equations of REFERENCES.md written out once more, independently
DoublePole::State ReferenceDerivatives(double force, const DoublePole::State& s) {
  const double g = -9.8, mup = 0.000002, M = 1.0;
  const double m[2] = {0.1, 0.01}, l[2] = {0.5, 0.05};
  double fi[2], mi[2], temp[2];
  for (int i = 0; i < 2; ++i) {
    const double th = s[2 + 2 * i], thd = s[3 + 2 * i];
    const double ml = l[i] * m[i];
    temp[i] = mup * thd / ml;
    fi[i] =
        ml * thd * thd * std::sin(th) + 0.75 * m[i] * std::cos(th) * (temp[i] + g * std::sin(th));
    mi[i] = m[i] * (1 - 0.75 * std::cos(th) * std::cos(th));
  }
  DoublePole::State d{};
  d[0] = s[1];
  d[1] = (force + fi[0] + fi[1]) / (mi[0] + mi[1] + M);
  for (int i = 0; i < 2; ++i) {
    d[2 + 2 * i] = s[3 + 2 * i];
    d[3 + 2 * i] =
        -0.75 * (d[1] * std::cos(s[2 + 2 * i]) + g * std::sin(s[2 + 2 * i]) + temp[i]) / l[i];
  }
  return d;
}

TEST(DoublePoleTest, AccelerationsFollowTheReferenceEquations) {
  Rng rng(1);
  for (int k = 0; k < 200; ++k) {
    DoublePole::State s;
    for (double& v : s) v = rng.Uniform(-0.6, 0.6);
    const double force = rng.Uniform(-10, 10);
    DoublePole::State d{};
    DoublePole::Derivatives(force, s, d);
    const DoublePole::State r = ReferenceDerivatives(force, s);
    for (int i : {1, 3, 5}) EXPECT_NEAR(d[i], r[i], 1e-12 * (1 + std::abs(r[i]))) << i;
  }
}

// classical RK4 of the reference equations: `steps` steps of `h` seconds
DoublePole::State ReferenceRk4(DoublePole::State y, double force, double h, int steps) {
  auto add = [](const DoublePole::State& a, const DoublePole::State& b, double c) {
    DoublePole::State r;
    for (int i = 0; i < 6; ++i) r[i] = a[i] + c * b[i];
    return r;
  };
  for (int n = 0; n < steps; ++n) {
    const auto k1 = ReferenceDerivatives(force, y);
    const auto k2 = ReferenceDerivatives(force, add(y, k1, h / 2));
    const auto k3 = ReferenceDerivatives(force, add(y, k2, h / 2));
    const auto k4 = ReferenceDerivatives(force, add(y, k3, h));
    for (int i = 0; i < 6; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return y;
}

TEST(DoublePoleTest, OneDecisionIsTwoRk4StepsOfTheEquations) {
  Rng rng(2);
  for (int k = 0; k < 20; ++k) {
    DoublePole pole;
    for (double& v : pole.state) v = rng.Uniform(-0.3, 0.3);
    const double output = rng.Uniform(0, 1);
    const double force = (output - 0.5) * 20.0;
    const DoublePole::State two = ReferenceRk4(pole.state, force, 0.01, 2);
    const DoublePole::State fine = ReferenceRk4(pole.state, force, 0.02 / 2000, 2000);
    pole.Act(output);
    for (int i = 0; i < 6; ++i) {
      // exactly classical RK4 with h = 0.01 s, twice
      EXPECT_NEAR(pole.state[i], two[i], 1e-13 * (1 + std::abs(two[i]))) << i;
      // and close to the exact solution (RK4's error at h = 0.01 on the short pole)
      EXPECT_NEAR(pole.state[i], fine[i], 1e-4) << i;
    }
  }
}

TEST(DoublePoleTest, RestIsAnEquilibriumAndMirroredStatesStayMirrored) {
  DoublePole rest;
  for (int n = 0; n < 1000; ++n) rest.Act(0.5);
  for (double v : rest.state) EXPECT_EQ(v, 0.0);
  DoublePole a, b;
  a.state = {0.3, -0.2, 0.05, 0.1, -0.02, 0.3};
  for (int i = 0; i < 6; ++i) b.state[i] = -a.state[i];
  for (int n = 0; n < 50; ++n) {
    a.Act(0.8);
    b.Act(0.2);
  }
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.state[i], -b.state[i], 1e-12);
}

TEST(DoublePoleTest, FailureBounds) {
  DoublePole pole;
  pole.state = {2.4, 0, 0.628329, 0, -0.628329, 0};
  EXPECT_FALSE(pole.Failed());
  pole.state[0] = -2.4001;
  EXPECT_TRUE(pole.Failed());
  pole.state[0] = 0;
  pole.state[4] = 0.62834;
  EXPECT_TRUE(pole.Failed());
  pole.StandardStart();
  EXPECT_EQ(pole.state[2], 0.07);
  EXPECT_FALSE(pole.Failed());
}

TEST(SinglePoleTest, EulerStepOfBartoSuttonAnderson) {
  SinglePole pole;
  pole.state = {0.1, -0.2, 0.05, 0.3};
  // the equations of Barto, Sutton & Anderson evaluated by hand for this state
  const double total = 1.1, pml = 0.05, force = 10.0;
  const double c = std::cos(0.05), s = std::sin(0.05);
  const double temp = (force + pml * 0.09 * s) / total;
  const double th_acc = (9.8 * s - c * temp) / (0.5 * (1.3333333333333 - 0.1 * c * c / total));
  const double x_acc = temp - pml * th_acc * c / total;
  pole.Step(true);
  // to rounding: a compiler may fold cos and sin of the constant state at compile time
  EXPECT_NEAR(pole.state[0], 0.1 + 0.02 * -0.2, 1e-15);
  EXPECT_NEAR(pole.state[1], -0.2 + 0.02 * x_acc, 1e-15);
  EXPECT_NEAR(pole.state[2], 0.05 + 0.02 * 0.3, 1e-15);
  EXPECT_NEAR(pole.state[3], 0.3 + 0.02 * th_acc, 1e-15);
  pole.state = {0, 0, 0.2094384, 0};
  EXPECT_FALSE(pole.Failed());
  pole.state[2] = 0.2095;
  EXPECT_TRUE(pole.Failed());
}

TEST(XorTaskTest, FourCasesEachAfterAReset) {
  ConfigSection config = Empty();
  XorTask task(config);
  FunctionController exact({2, 1}, [](std::span<const double> in, std::span<double> out) {
    out[0] = (in[0] > 0.5) != (in[1] > 0.5) ? 1.0 : 0.0;
  });
  EpisodeRecord r = task.RunEpisode(exact, 0);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(exact.resets, 4);
  EXPECT_DOUBLE_EQ(XorNeatFitness(r), 16.0);
  FunctionController half = Constant({2, 1}, 0.5);
  r = task.RunEpisode(half, 0);
  EXPECT_FALSE(r.success);
  EXPECT_DOUBLE_EQ(XorNeatFitness(r), 4.0);
  FunctionController close({2, 1}, [](std::span<const double> in, std::span<double> out) {
    out[0] = (in[0] > 0.5) != (in[1] > 0.5) ? 0.6 : 0.4;
  });
  r = task.RunEpisode(close, 0);
  EXPECT_TRUE(r.success);
  EXPECT_NEAR(XorNeatFitness(r), (4 - 1.6) * (4 - 1.6), 1e-12);
  FunctionController broken = Constant({2, 1}, std::nan(""));
  r = task.RunEpisode(broken, 0);
  EXPECT_FALSE(r.success);
  EXPECT_DOUBLE_EQ(XorNeatFitness(r), 0.0);
}

// the perceptron an evolution run found for the Markov double pole (sigmoid, steepness 4.924273)
void MarkovSolution(std::span<const double> in, std::span<double> out) {
  const double w[6] = {-1.0111043827918083, -0.7663180015785553, -4.558148819769658,
                       -6.77764811219758,   1.708700690704581,   1.2212525472178557};
  double sum = 0.28120679642711877;
  for (int i = 0; i < 6; ++i) sum += w[i] * in[i];
  out[0] = 1.0 / (1.0 + std::exp(-4.924273 * sum));
}

TEST(PoleDoubleTaskTest, MarkovInputsSuccessAndFailure) {
  ConfigSection config = Empty();
  PoleDoubleTask task(config, true);
  EXPECT_EQ(task.shape().inputs, 6);
  FunctionController idle = Constant({6, 1}, 0.5);
  EpisodeRecord r = task.RunEpisode(idle, 0);
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.steps, 5);
  EXPECT_LT(r.steps, 200);
  EXPECT_EQ(r.max_steps, 100000);
  ASSERT_FALSE(idle.seen.empty());
  const std::vector<double> first = {0, 0, 0.07 / 0.52, 0, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(idle.seen[0][i], first[i]);
  // the second step sees the state after one 0.02 s decision
  DoublePole pole;
  pole.StandardStart();
  pole.Act(0.5);
  EXPECT_DOUBLE_EQ(idle.seen[1][2], pole.state[2] / 0.52);
  EXPECT_DOUBLE_EQ(idle.seen[1][3], pole.state[3] / 2.0);

  FunctionController solution({6, 1}, MarkovSolution);
  r = task.RunEpisode(solution, 0);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.steps, 100000);
  EXPECT_DOUBLE_EQ(FitnessByName("balance_steps")(r), 100000.0);
}

TEST(PoleDoubleTaskTest, NonMarkovSeesPositionsOnlyAndRecordsDamping) {
  ConfigSection config = Empty();
  PoleDoubleTask task(config, false);
  EXPECT_EQ(task.shape().inputs, 3);
  EXPECT_EQ(task.default_fitness(), "gruau_damping");
  EXPECT_TRUE(task.has_champion_test());
  // a controller that pushes by the pole angles only: survives a while
  FunctionController push({3, 1}, [](std::span<const double> in, std::span<double> out) {
    out[0] = 1.0 / (1.0 + std::exp(-4.9 * (2.0 * in[1] + 0.3 * in[2] + 0.2 * in[0])));
  });
  EpisodeRecord r = task.RunEpisode(push, 0);
  EXPECT_EQ(push.seen[0], (std::vector<double>{0.0, 0.07 / 0.52, 0.0}));
  EXPECT_EQ(push.last_dt_s, 0.02);  // the brain steps with the decision interval
  EXPECT_EQ(r.max_steps, 1000);
  // recompute the damping sum over the last 100 balanced steps independently
  DoublePole pole;
  pole.StandardStart();
  std::vector<double> sums;
  for (long t = 0; t < r.steps; ++t) {
    const double in[3] = {pole.state[0] / 4.8, pole.state[2] / 0.52, pole.state[4] / 0.52};
    double out[1];
    push.OnStep(0.02, in, out);
    pole.Act(std::clamp(out[0], 0.0, 1.0));
    sums.push_back(std::abs(pole.state[0]) + std::abs(pole.state[1]) + std::abs(pole.state[2]) +
                   std::abs(pole.state[3]));
  }
  double expected = 0.0;
  for (std::size_t t = sums.size() >= 100 ? sums.size() - 100 : 0; t < sums.size(); ++t)
    expected += sums[t];
  EXPECT_NEAR(r.damping_sum, expected, 1e-9 * (1 + expected));
  const double t = static_cast<double>(r.steps);
  const double gruau = r.steps > 100 ? 0.1 * t / 1000 + 0.9 * 0.75 / expected : 0.1 * t / 1000;
  EXPECT_NEAR(GruauDampingFitness(r), gruau, 1e-9);
}

TEST(PoleDoubleTaskTest, ChampionTestNeedsTheLongRunThenCountsGeneralization) {
  ConfigSection config = Empty();
  PoleDoubleTask task(config, false);
  FunctionController idle = Constant({3, 1}, 0.5);
  ChampionReport report = task.ChampionTest(idle, 0);
  EXPECT_FALSE(report.passed);
  EXPECT_LT(report.details["long_run_steps"].get<long>(), 200);
  EXPECT_FALSE(report.details.contains("generalization"));
  // doing nothing balances exactly the 5 starts with upright, resting poles and a resting
  // cart (levels 0.5 of x', th1, th1' map to exactly 0; x takes its 5 values)
  EXPECT_EQ(task.Generalization(idle, 1000), 5);

  // the full-state perceptron balances many of the 625 starts; counted start by start
  ConfigSection config2 = Empty();
  PoleDoubleTask markov(config2, true);
  FunctionController solution({6, 1}, MarkovSolution);
  const int balanced = markov.Generalization(solution, 1000);
  EXPECT_EQ(solution.made, 625);  // a fresh brain for every start
  EXPECT_GT(balanced, 0);
  EXPECT_LE(balanced, 625);
}

TEST(PoleSingleTaskTest, RandomStartFromTheSeedAndNeatInputs) {
  ConfigSection config = Empty();
  PoleSingleTask task(config);
  FunctionController a = Constant({4, 1}, 1.0), b = Constant({4, 1}, 1.0),
                     c = Constant({4, 1}, 1.0);
  task.RunEpisode(a, 5);
  task.RunEpisode(b, 5);
  task.RunEpisode(c, 6);
  EXPECT_EQ(a.seen[0], b.seen[0]);
  EXPECT_NE(a.seen[0], c.seen[0]);
  // NEAT's scaling puts the start ranges roughly into [0, 1]
  for (double v : a.seen[0]) {
    EXPECT_GE(v, -0.2);
    EXPECT_LE(v, 1.2);
  }
  toml::table fixed = toml::parse("random_start = false\nmax_steps = 50\n");
  ConfigSection config2(&fixed, "t.toml", "environment", nullptr);
  PoleSingleTask still(config2);
  // bang-bang towards where the pole is falling keeps it up for 50 steps
  FunctionController alternate({4, 1}, [](std::span<const double> in, std::span<double> out) {
    const double theta = in[2] * 0.41 - 0.2094384, theta_dot = in[3] * 2.0 - 1.0;
    out[0] = theta + 0.3 * theta_dot > 0 ? 1.0 : 0.0;
  });
  EpisodeRecord r = still.RunEpisode(alternate, 0);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.steps, 50);
  EXPECT_DOUBLE_EQ(alternate.seen[0][2], 0.2094384 / 0.41);
}

}  // namespace
}  // namespace evorof
