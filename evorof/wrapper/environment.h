#pragma once
// Environments: what controllers are evaluated in.
//
// An episode runs the controllers of N agents together -- one for XOR or a
// pole, one per module for an organism, two for a pair of robots -- and
// returns one record per agent: what the agent measured (its objective and
// named metrics). In-process environments implement Environment and are
// registered by name; the plain wrappers run them, in this process or in
// forked workers. The external wrapper speaks to a child process instead
// (docs/external-protocol.md, one agent).

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/common/config_section.h"
#include "evorof/common/error.h"
#include "evorof/common/registry.h"
#include "evorof/control/evolvable.h"

namespace evorof {

/// A named number an episode measured for one agent (e.g. "displacement_m").
struct Metric {
  std::string name;  ///< letters, digits, '_' and '.'
  double value = 0.0;
  bool operator==(const Metric&) const = default;
};

/// What one episode measured for one agent, handed to the fitness function.
struct EpisodeRecord {
  long steps = 0;              ///< control steps survived / run
  long max_steps = 0;          ///< the episode's length limit
  std::vector<double> errors;  ///< per-case absolute output errors (classification tasks)
  double damping_sum = 0.0;    ///< sum of |x|+|x'|+|th1|+|th1'| over the last 100 steps
  double reported = 0.0;       ///< the objective the environment itself reports
  bool success = false;        ///< the task's own success criterion was met
  /// false: the agent took no part (e.g. its module had failed); the engine
  /// does not count the evaluation and offers the controller again later
  bool took_part = true;
  std::vector<Metric> metrics;  ///< named measurements, in the environment's metric_names() order

  /// The metric called `name`; NaN when absent.
  double metric(const std::string& name) const;
};

/// The records of one episode, one per agent.
using EpisodeRecords = std::vector<EpisodeRecord>;

/// The extra test a task's champion must pass to count as a solution
/// (e.g. the double-pole generalization test).
struct ChampionReport {
  bool passed = false;
  nlohmann::json details;  ///< what was measured, written into summary.json
};

class Environment {
 public:
  virtual ~Environment() = default;

  /// The registered type name ("xor", "pole_double_markov", "organism", ...).
  virtual std::string type() const = 0;
  /// Inputs, outputs and control tick of every agent's controller.
  virtual ControllerShape shape() const = 0;
  /// Agents per episode (each gets its own controller); the engine runs one
  /// island per agent when this is more than one.
  virtual int agents() const { return 1; }
  /// Runs one episode with controllers[a] on agent a (null: the agent takes
  /// no part); returns one record per agent. Resetting the controllers is the
  /// environment's job; `seed` fixes everything random in the episode.
  virtual EpisodeRecords RunEpisode(std::span<Evolvable* const> controllers,
                                    std::uint64_t seed) = 0;
  /// The names of the metrics every record carries, in order (fitness.csv columns).
  virtual std::vector<std::string> metric_names() const { return {}; }
  /// The fitness function used when [fitness] function is not given.
  virtual std::string default_fitness() const = 0;
  /// The controller type used when [controller] type is not given (one CheckController
  /// accepts).
  virtual std::string default_controller() const { return "ann"; }
  /// True when RunEpisode() sets EpisodeRecord::success meaningfully.
  virtual bool has_success_criterion() const { return false; }
  /// True when a champion must also pass ChampionTest() to solve the task.
  virtual bool has_champion_test() const { return false; }
  /// The champion test of one agent's controller; only called when has_champion_test().
  virtual ChampionReport ChampionTest(Evolvable& controller, std::uint64_t seed);
  /// True when Validate can score a controller apart from evolution.
  virtual bool has_validation() const { return false; }
  /// A score of `controller` from episodes of its own, drawn from `seed` (higher is better):
  /// at the run's end it chooses each island's best among its finalists (`[evolution]
  /// validated_finalists`, docs/configuration.md). Throws std::logic_error unless
  /// has_validation().
  virtual double Validate(Evolvable& controller, std::uint64_t seed);
  /// True when an episode starts where the last one ended (no reset between
  /// episodes): then they run one after the other in one process.
  virtual bool carries_state() const { return false; }
  /// Throws evorof::Error when `prototype` cannot drive this environment
  /// (e.g. a controller type it needs); `where` names the configuration key.
  virtual void CheckController(const Evolvable& prototype, const SourceLocation& where) const;

  // the run around the episodes (called by the engine in its own process)
  /// Before the first episode; `run_directory` is empty when nothing is written.
  virtual void BeginRun(const std::string& run_directory);
  /// After every episode, in the order the engine counts them.
  virtual void EpisodeFinished(std::int64_t generation, const EpisodeRecords& records);
  /// After the last generation with the best controller of every island (one
  /// per agent; null: none): what the environment reports on them, merged into
  /// summary.json; files it writes go into `run_directory` (when not empty).
  virtual nlohmann::json FinishRun(std::span<Evolvable* const> best,
                                   const std::string& run_directory);
  /// At a generation's end when the best controller of an island changed (the
  /// best of every island, as for FinishRun): files that keep the best current
  /// while the run goes (e.g. best/organism.json).
  virtual void BestChanged(std::span<Evolvable* const> best, const std::string& run_directory);

  // checkpoints (docs/run-directory.md, "Checkpoint and resume")
  /// True when a run can be continued from a checkpoint: false when episodes
  /// carry on from one another (the simulated world is not saved).
  virtual bool resumable() const { return !carries_state(); }
  /// What the environment needs to continue the run later, at a checkpoint
  /// (e.g. how many episodes it has recorded, the length of its own files).
  virtual nlohmann::json RunState() { return nullptr; }
  /// Instead of BeginRun when a run continues from a checkpoint holding `state`
  /// (RunState's); throws evorof::Error when the run directory does not fit it.
  virtual void ResumeRun(const std::string& run_directory, const nlohmann::json& state);
};

/// An environment of one agent: implements RunEpisode for one controller.
class SingleAgentEnvironment : public Environment {
 public:
  /// Runs one episode of `controller`.
  virtual EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) = 0;
  EpisodeRecords RunEpisode(std::span<Evolvable* const> controllers, std::uint64_t seed) final;
};

/// What an environment may take from the rest of the experiment.
struct EnvironmentContext {
  std::uint64_t run_seed = 1;  ///< [run] seed: derive the environment's own streams from it
};

/// Makes an environment from the experiment's [environment] table; the maker
/// reads its own keys, the caller calls Finish().
using EnvironmentMaker = std::function<std::unique_ptr<Environment>(
    ConfigSection& config, const EnvironmentContext& context)>;

/// The registry of in-process environments, by name ("external" is not one: the
/// experiment loader handles it). The built-in tasks are registered on first use;
/// executables add theirs with Register() (experiments/environments.h).
class EnvironmentRegistry : public Registry<EnvironmentMaker> {
 public:
  static EnvironmentRegistry& Instance();

  /// The environment `type` made from `config`; throws evorof::Error at `config`'s `type`
  /// key, listing the known types, when `type` is not registered.
  std::unique_ptr<Environment> Make(const std::string& type, ConfigSection& config,
                                    const EnvironmentContext& context = {}) const;

 private:
  EnvironmentRegistry();
};

}  // namespace evorof
