#pragma once
// XOR (Stanley & Miikkulainen 2002, sec. 4.1): two binary inputs, one output.

#include "evorof/wrapper/environment.h"

namespace evorof {

/// The four XOR cases, each presented after Reset() for one step. The record
/// holds |target - output| per case; success: every output on the correct
/// side of 0.5. Default fitness: xor_neat, (4 - sum |error|)^2.
class XorTask : public SingleAgentEnvironment {
 public:
  explicit XorTask(ConfigSection& config);

  std::string type() const override { return "xor"; }
  ControllerShape shape() const override { return {2, 1}; }
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override;
  std::string default_fitness() const override { return "xor_neat"; }
  bool has_success_criterion() const override { return true; }
};

}  // namespace evorof
