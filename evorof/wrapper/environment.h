#pragma once
// Environments: what a controller is evaluated in.
//
// An environment states its input and output counts and runs one episode of a
// controller, returning its fitness. In-process environments (the built-in
// tasks, and later robot3d organisms) implement Environment and are registered
// by name; the plain wrapper runs them. The external wrapper speaks to a child
// process instead (docs/external-protocol.md).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/common/config_section.h"
#include "evorof/control/evolvable.h"

namespace evorof {

/// What one episode measured, handed to the fitness function.
struct EpisodeRecord {
  long steps = 0;              ///< control steps survived / run
  long max_steps = 0;          ///< the episode's length limit
  std::vector<double> errors;  ///< per-case absolute output errors (classification tasks)
  double damping_sum = 0.0;    ///< sum of |x|+|x'|+|th1|+|th1'| over the last 100 steps
  double reported = 0.0;       ///< the fitness the environment itself reports
  bool success = false;        ///< the task's own success criterion was met
};

/// The outcome of one evaluation.
struct EpisodeResult {
  double fitness = 0.0;
  bool success = false;  ///< the task's own success criterion was met
};

/// The extra test a task's champion must pass to count as a solution
/// (e.g. the double-pole generalization test).
struct ChampionReport {
  bool passed = false;
  nlohmann::json details;  ///< what was measured, written into summary.json
};

class Environment {
 public:
  virtual ~Environment() = default;

  /// The registered type name ("xor", "pole_double_markov", ...).
  virtual std::string type() const = 0;
  /// Inputs and outputs of the controller this environment drives.
  virtual ControllerShape shape() const = 0;
  /// Runs one episode of `controller` (Reset() is the environment's job);
  /// `seed` fixes everything random in the episode.
  virtual EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) = 0;
  /// The fitness function used when [fitness] function is not given.
  virtual std::string default_fitness() const = 0;
  /// True when RunEpisode() sets EpisodeRecord::success meaningfully.
  virtual bool has_success_criterion() const { return false; }
  /// True when a champion must also pass ChampionTest() to solve the task.
  virtual bool has_champion_test() const { return false; }
  /// The champion test; only called when has_champion_test().
  virtual ChampionReport ChampionTest(Evolvable& controller, std::uint64_t seed);
};

/// Makes an environment from the experiment's [environment] table; the maker
/// reads its own keys, the caller calls Finish().
using EnvironmentMaker = std::function<std::unique_ptr<Environment>(ConfigSection& config)>;

/// The registry of in-process environments, by name. The built-in tasks are
/// registered on first use; other libraries add theirs with Register().
class EnvironmentRegistry {
 public:
  static EnvironmentRegistry& Instance();

  void Register(const std::string& type, EnvironmentMaker maker);
  bool Has(const std::string& type) const;
  std::vector<std::string> Types() const;
  /// Throws evorof::Error naming `type` when it is not registered.
  std::unique_ptr<Environment> Make(const std::string& type, ConfigSection& config) const;

 private:
  EnvironmentRegistry();
  std::vector<std::pair<std::string, EnvironmentMaker>> entries_;
};

}  // namespace evorof
