#pragma once
// Pole-balancing tasks: single pole, double pole with velocities (Markov) and
// without (non-Markov, Gruau's damping fitness and generalization test).

#include "evorof/tasks/pole_physics.h"
#include "evorof/wrapper/environment.h"

namespace evorof {

/// Single pole (Barto, Sutton & Anderson). Inputs as in NEAT 1.2's pole1
/// experiment: (x+2.4)/4.8, (x'+0.75)/1.5, (theta+0.2094384)/0.41,
/// (theta'+1)/2. Output > 0.5 pushes right with 10 N, else left. The start
/// state is random (NEAT's ranges) from the episode seed unless
/// random_start = false. Success: max_steps (default 100,000) balanced.
class PoleSingleTask : public SingleAgentEnvironment {
 public:
  explicit PoleSingleTask(ConfigSection& config);
  std::string type() const override { return "pole_single"; }
  ControllerShape shape() const override { return {4, 1, SinglePole::kTau}; }
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override;
  std::string default_fitness() const override { return "balance_steps"; }
  bool has_success_criterion() const override { return true; }

 private:
  long max_steps_;
  bool random_start_;
};

/// Double pole from the standard start (theta1 = 0.07 rad).
/// Markov: inputs x/4.8, x'/2, th1/0.52, th1'/2, th2/0.52, th2'/2; success
/// when max_steps (default 100,000) are balanced; fitness balance_steps.
/// Non-Markov: inputs x/4.8, th1/0.52, th2/0.52; 1,000-step episodes with
/// Gruau's damping fitness; a champion solves the task when it balances
/// champion_steps (100,000) and then, from 625 starts, balances
/// generalization_steps (1,000) in at least generalization_required (200).
/// The output in [0, 1] sets the force (out - 0.5) * 20 N (clamped to [0, 1];
/// a non-finite output ends the episode as a failure).
class PoleDoubleTask : public SingleAgentEnvironment {
 public:
  PoleDoubleTask(ConfigSection& config, bool markov);
  std::string type() const override {
    return markov_ ? "pole_double_markov" : "pole_double_nonmarkov";
  }
  ControllerShape shape() const override {
    return {markov_ ? 6 : 3, 1, 2 * DoublePole::kH, !markov_};
  }
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override;
  std::string default_fitness() const override {
    return markov_ ? "balance_steps" : "gruau_damping";
  }
  bool has_success_criterion() const override { return markov_; }
  bool has_champion_test() const override { return !markov_; }
  ChampionReport ChampionTest(Evolvable& controller, std::uint64_t seed) override;

  /// Steps balanced from `pole`'s state, at most `max_steps`; when
  /// `damping_sum` is given it receives the sum of |x|+|x'|+|th1|+|th1'| over
  /// the last 100 balanced steps.
  long Balance(Evolvable& controller, DoublePole& pole, long max_steps, double* damping_sum) const;
  /// How many of the 625 generalization starts are balanced for `steps` steps.
  int Generalization(Evolvable& controller, long steps) const;

 private:
  bool markov_;
  long max_steps_;
  long champion_steps_ = 0;
  long generalization_steps_ = 0;
  int generalization_required_ = 0;
};

}  // namespace evorof
