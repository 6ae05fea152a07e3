#pragma once
// Collision avoidance (the paper's application VI.A, Fig. 5): a wheeled robot
// (an Active Wheel by default) in a maze learns to drive without touching the
// walls and to wander, its controller seeing only its IR sensors.
//
// On-line and on-board (the default, mode = "on-line"): one island on the robot;
// the robot is never reset between evaluations: each new controller takes over
// where the previous one left the robot, first for `recovery_s` unscored (it may
// start against a wall), then for `evaluation_s` scored. Off-line: each
// evaluation starts from a fresh start pose drawn from the evaluation's seed in
// the arena's free space. docs/applications.md documents the task, its fitness
// and the outputs (collisions.csv, best/trajectory.csv, best/replay.json).

#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "evorof/engine/row_file.h"
#include "evorof/wrapper/environment.h"
#include "experiments/wheeled/wheeled_task.h"
#include "experiments/wheeled/wheeled_world.h"

namespace evorof::collision_avoidance {

/// The [environment] keys of type = "collision_avoidance", declared once.
struct CollisionAvoidanceSettings {
  std::string robot = "models/activewheel.urdf";
  std::string arena = "models/arenas/maze.arena";
  std::string mode = "on-line";
  double evaluation_s = 8.0;
  double recovery_s = 2.0;
  int starts = 1;
  double collision_factor = 0.5;
  double validation_s = 30.0;
  int validation_starts = 5;
  wheeled::ReplaySettings replay;
  wheeled::WheeledWorldSettings world;
  std::int64_t seed = 1;

  bool online() const { return mode == "on-line"; }

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Text("robot", robot, "a URDF path with drive wheels (continuous joints) and IR sensors");
    v.Text("arena", arena, "the arena file (docs/robot3d.md); `\"\"`: flat ground");
    v.Choice("mode", mode, {"on-line", "off-line"},
             "on-line: never reset, each controller carries on from the last; off-line: each "
             "evaluation from a random start pose");
    v.Number("evaluation_s", evaluation_s, 0.02, 3600.0, "scored simulated time per evaluation, s");
    v.Number("recovery_s", recovery_s, 0.0, 3600.0,
             "on-line: unscored time of each new controller before its evaluation, s");
    v.Integer("starts", starts, 1, 1000,
              "off-line: drives of `evaluation_s` from as many random start poses per evaluation "
              "(its fitness and metrics: their means; collisions: their sum)");
    v.Number("collision_factor", collision_factor, 0.0, 1.0,
             "every collision event of a drive multiplies its fitness by this (0: a drive with a "
             "collision scores nothing)");
    v.Number("validation_s", validation_s, 0.0, 36000.0,
             "the validation of a finalist (`[evolution] validated_finalists`): drives of this "
             "long in the task's arena, s (0: no validation)");
    v.Integer("validation_starts", validation_starts, 1, 10000,
              "... from as many random start poses, drawn from the finalist's own seed; its "
              "score: minus the collisions per minute over all drives, plus a thousandth of the "
              "median cells visited (no collision first, then the most ground)");
    replay.Fields(v);
    world.Fields(v);
    v.Integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max(),
              "simulator seed (ODE, IR noise, start poses); default derived from `run.seed`");
  }
};

/// Reads the keys (the caller reads `type` and `workers` and calls Finish()).
CollisionAvoidanceSettings ReadCollisionAvoidanceSettings(ConfigSection& config,
                                                          const EnvironmentContext& context);

/// What a controller did over one drive (an evaluation or a replay from one start).
struct DriveReport {
  double fitness = 0.0;  ///< mean per-tick fitness over the scored ticks
  double speed = 0.0;    ///< means of the fitness's three factors over the scored ticks
  double straightness = 0.0;
  double clearance = 0.0;
  std::int64_t collisions = 0;  ///< collision events over the whole drive
  double minutes = 0.0;         ///< simulated time of the whole drive, min
  double distance_m = 0.0;      ///< path length of the robot on the ground
  int cells_visited = 0;        ///< distinct cell_m x cell_m ground cells its position visited
  double exploration = 0.0;     ///< min(1, cells_visited * cell_m / distance_m)
  bool diverged = false;
  double collisions_per_min() const {
    return minutes > 0 ? static_cast<double>(collisions) / minutes : 0.0;
  }
};

class CollisionAvoidanceEnvironment : public SingleAgentEnvironment, public wheeled::WheeledTask {
 public:
  /// Loads the robot and the arena; throws evorof::Error naming the key when they do not fit.
  CollisionAvoidanceEnvironment(CollisionAvoidanceSettings settings, std::string file = "");
  ~CollisionAvoidanceEnvironment() override;

  std::string type() const override { return "collision_avoidance"; }
  /// inputs: the robot's IR activations (1 - distance / range) in model order; outputs: left
  /// and right wheel speed in [-1, 1]
  ControllerShape shape() const override;
  EpisodeRecord RunEpisode(Evolvable& controller, std::uint64_t seed) override;
  std::vector<std::string> metric_names() const override;
  std::string default_fitness() const override { return "reported"; }
  bool carries_state() const override { return settings_.online(); }
  nlohmann::json RunState() override;
  void ResumeRun(const std::string& run_directory, const nlohmann::json& state) override;
  void BeginRun(const std::string& run_directory) override;
  void EpisodeFinished(std::int64_t generation, const EpisodeRecords& records) override;
  nlohmann::json FinishRun(std::span<Evolvable* const> best,
                           const std::string& run_directory) override;
  bool has_validation() const override { return settings_.validation_s > 0; }
  /// validation_starts drives of validation_s from random starts in the task's arena:
  /// -collisions per minute + median cells visited / 1000.
  double Validate(Evolvable& controller, std::uint64_t seed) override;

  /// The fitness of one tick (docs/applications.md): V (1 - sqrt(dV)) (1 - i) with V the
  /// robot's forward ground speed as a fraction of its top speed (clamped to [0, 1]), dV half
  /// the difference of the measured left and right wheel speeds (fractions of the wheel speed)
  /// and i the largest IR activation.
  static double TickFitness(double forward, double difference, double max_ir,
                            double* speed = nullptr, double* straightness = nullptr,
                            double* clearance = nullptr);

  /// `controller` drives for `seconds` in the world as it is; scored after `unscored_s`.
  /// `trace` (when given) gets t, x, y of every tick.
  DriveReport Drive(Evolvable& controller, double unscored_s, double seconds,
                    wheeled::Trace* trace = nullptr);
  /// The replay test of controllers[0] (docs/applications.md): `starts` drives of `seconds`
  /// from random free start poses drawn from the seed, in a world of its own.
  nlohmann::json Replay(std::span<Evolvable* const> controllers,
                        const wheeled::ReplayRequest& request) const override;
  /// The request FinishRun makes (best/replay.json): replay_s, replay_starts, and a seed
  /// derived from the environment's.
  wheeled::ReplayRequest DefaultReplay() const override;
  const wheeled::WheeledWorld& task_world() const override { return *world_; }
  int steps_per_tick() const override { return settings_.world.steps_per_tick; }

  const CollisionAvoidanceSettings& settings() const { return settings_; }
  wheeled::WheeledWorld& world() { return *world_; }

 private:
  CollisionAvoidanceSettings settings_;
  std::string file_;
  std::unique_ptr<wheeled::WheeledWorld> world_;
  double life_s_ = 0.0;  ///< on-line: simulated time since the run began
  RowFile collisions_csv_;
  std::int64_t evaluations_ = 0;
};

/// Registers "collision_avoidance".
void RegisterCollisionAvoidanceEnvironment(EnvironmentRegistry& registry);

}  // namespace evorof::collision_avoidance
