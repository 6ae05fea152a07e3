#include "evorof/tasks/pole_tasks.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "evorof/common/rng.h"

namespace evorof {

PoleSingleTask::PoleSingleTask(ConfigSection& config)
    : max_steps_(config.Integer("max_steps", 100000, 1, 100000000)),
      random_start_(config.Boolean("random_start", true)) {}

EpisodeRecord PoleSingleTask::RunEpisode(Evolvable& controller, std::uint64_t seed) {
  SinglePole pole;
  if (random_start_) {
    // NEAT 1.2's random start ranges, from the episode seed
    Rng rng(DeriveSeed(seed, "pole-start"));
    pole.state = {static_cast<double>(rng.Below(4800)) / 1000.0 - 2.4,
                  static_cast<double>(rng.Below(2000)) / 1000.0 - 1.0,
                  static_cast<double>(rng.Below(400)) / 1000.0 - 0.2,
                  static_cast<double>(rng.Below(3000)) / 1000.0 - 1.5};
  }
  const std::unique_ptr<Brain> brain = controller.MakeBrain();
  EpisodeRecord record;
  record.max_steps = max_steps_;
  double in[4], out[1];
  while (record.steps < max_steps_) {
    const auto& s = pole.state;
    in[0] = (s[0] + 2.4) / 4.8;
    in[1] = (s[1] + 0.75) / 1.5;
    in[2] = (s[2] + SinglePole::kAngleLimit) / 0.41;
    in[3] = (s[3] + 1.0) / 2.0;
    out[0] = 0.0;
    brain->Step(SinglePole::kTau, in, out);
    if (!std::isfinite(out[0])) break;
    pole.Step(out[0] > 0.5);
    if (pole.Failed()) break;
    ++record.steps;
  }
  record.success = record.steps >= max_steps_;
  return record;
}

PoleDoubleTask::PoleDoubleTask(ConfigSection& config, bool markov)
    : markov_(markov),
      max_steps_(config.Integer("max_steps", markov ? 100000 : 1000, 1, 100000000)) {
  if (!markov_) {
    champion_steps_ = config.Integer("champion_steps", 100000, 1, 100000000);
    generalization_steps_ = config.Integer("generalization_steps", 1000, 1, 100000000);
    generalization_required_ =
        static_cast<int>(config.Integer("generalization_required", 200, 0, 625));
  }
}

long PoleDoubleTask::Balance(Evolvable& controller, DoublePole& pole, long max_steps,
                             double* damping_sum) const {
  const std::unique_ptr<Brain> brain = controller.MakeBrain();
  // |x|+|x'|+|th1|+|th1'| of the last 100 balanced steps, as a ring
  std::vector<double> last(damping_sum ? 100 : 0, 0.0);
  double in[6], out[1];
  long steps = 0;
  while (steps < max_steps) {
    const auto& s = pole.state;
    if (markov_) {
      in[0] = s[0] / 4.8;
      in[1] = s[1] / 2.0;
      in[2] = s[2] / 0.52;
      in[3] = s[3] / 2.0;
      in[4] = s[4] / 0.52;
      in[5] = s[5] / 2.0;
    } else {
      in[0] = s[0] / 4.8;
      in[1] = s[2] / 0.52;
      in[2] = s[4] / 0.52;
    }
    out[0] = 0.5;
    brain->Step(2 * DoublePole::kH, std::span<const double>(in, markov_ ? 6 : 3), out);
    if (!std::isfinite(out[0])) break;
    pole.Act(std::clamp(out[0], 0.0, 1.0));
    if (pole.Failed()) break;
    if (damping_sum) {
      last[static_cast<std::size_t>(steps % 100)] =
          std::abs(pole.state[0]) + std::abs(pole.state[1]) + std::abs(pole.state[2]) +
          std::abs(pole.state[3]);
    }
    ++steps;
  }
  if (damping_sum) {
    *damping_sum = 0.0;
    for (double v : last) *damping_sum += v;
  }
  return steps;
}

EpisodeRecord PoleDoubleTask::RunEpisode(Evolvable& controller, std::uint64_t /*seed*/) {
  DoublePole pole;
  pole.StandardStart();
  EpisodeRecord record;
  record.max_steps = max_steps_;
  record.steps = Balance(controller, pole, max_steps_, markov_ ? nullptr : &record.damping_sum);
  record.success = markov_ && record.steps >= max_steps_;
  return record;
}

int PoleDoubleTask::Generalization(Evolvable& controller, long steps) const {
  static constexpr double kLevels[5] = {0.05, 0.25, 0.5, 0.75, 0.95};
  int balanced = 0;
  for (double a : kLevels) {
    for (double b : kLevels) {
      for (double c : kLevels) {
        for (double d : kLevels) {
          DoublePole pole;
          pole.state = {4.32 * a - 2.16,
                        2.70 * b - 1.35,
                        0.12566304 * c - 0.06283152,
                        0.30019504 * d - 0.15009752,
                        0.0,
                        0.0};
          if (Balance(controller, pole, steps, nullptr) >= steps) ++balanced;
        }
      }
    }
  }
  return balanced;
}

ChampionReport PoleDoubleTask::ChampionTest(Evolvable& controller, std::uint64_t /*seed*/) {
  ChampionReport report;
  DoublePole pole;
  pole.StandardStart();
  const long long_run = Balance(controller, pole, champion_steps_, nullptr);
  report.details["long_run_steps"] = long_run;
  report.details["long_run_required"] = champion_steps_;
  if (long_run < champion_steps_) return report;
  const int generalization = Generalization(controller, generalization_steps_);
  report.details["generalization"] = generalization;
  report.details["generalization_of"] = 625;
  report.details["generalization_required"] = generalization_required_;
  report.passed = generalization >= generalization_required_;
  return report;
}

}  // namespace evorof
