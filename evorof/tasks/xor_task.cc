#include "evorof/tasks/xor_task.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace evorof {

XorTask::XorTask(ConfigSection& /*config*/) {}

EpisodeRecord XorTask::RunEpisode(Evolvable& controller, std::uint64_t /*seed*/) {
  static constexpr std::array<std::array<double, 3>, 4> kCases = {
      {{0, 0, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 0}}};
  EpisodeRecord record;
  record.max_steps = 4;
  record.success = true;
  const std::unique_ptr<Brain> brain = controller.MakeBrain();
  for (const auto& c : kCases) {
    const double in[2] = {c[0], c[1]};
    double out[1] = {0.0};
    brain->Reset();
    brain->Step(0.0, in, out);
    // a non-finite output is as wrong as an output can be
    const double error = std::isfinite(out[0]) ? std::abs(c[2] - out[0]) : 1.0;
    record.errors.push_back(std::min(error, 1.0));
    if (!(std::isfinite(out[0]) && (out[0] > 0.5) == (c[2] > 0.5))) record.success = false;
    ++record.steps;
  }
  return record;
}

}  // namespace evorof
