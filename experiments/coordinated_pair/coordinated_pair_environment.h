#pragma once
// The coordinated pair (the paper's application VI.B, Figs. 6-8): two cubical
// wheeled robots (imitating the Backbone and the Scout) coevolve, one island
// each, to harvest two "power sources" in opposite corners of a pen together. A
// zone is harvested only while both robots are inside it at the same time; once
// harvested, the other zone becomes the active one, so a pair that keeps earning
// shuttles between the corners side by side.
//
// Each robot's controller sees its IR sensors and eight virtual sensors
// (distance and bearing to the other robot, to the active zone, to zone A and to
// zone B). docs/applications.md documents the zone logic, the inputs' scaling,
// the fitness and the outputs (pair.csv, best/trajectory.csv, best/replay.json).

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "evorof/engine/row_file.h"
#include "evorof/wrapper/environment.h"
#include "experiments/wheeled/wheeled_task.h"
#include "experiments/wheeled/wheeled_world.h"
#include "robot3d/world/arena.h"

namespace evorof::coordinated_pair {

/// The [environment] keys of type = "coordinated_pair", declared once.
struct CoordinatedPairSettings {
  std::string robot0 = "models/pair/backbone_cube.urdf";
  std::string robot1 = "models/pair/scout_cube.urdf";
  std::string arena = "models/arenas/pair.arena";
  double episode_s = 30.0;
  double dwell_s = 1.0;
  double shaping = 0.5;
  int starts = 1;
  wheeled::ReplaySettings replay{.replay_s = 30.0};
  wheeled::WheeledWorldSettings world;
  std::int64_t seed = 1;

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Text("robot0", robot0,
           "robot 0 (island 0): a URDF with drive wheels (continuous joints) and IR sensors");
    v.Text("robot1", robot1, "robot 1 (island 1): the same, with as many IR sensors as robot 0");
    v.Text("arena", arena,
           "the arena file (docs/robot3d.md): its first two `target` lines are zones A and B");
    v.Number("episode_s", episode_s, 0.02, 3600.0, "simulated time per episode, s");
    v.Number("dwell_s", dwell_s, 0.02, 3600.0,
             "time both robots must be inside the active zone together (accumulated) for one "
             "harvest, s");
    v.Number("shaping", shaping, 0.0, 1e6,
             "weight of the approach term (each robot's mean approach to the active zone) in "
             "its fitness");
    v.Integer("starts", starts, 1, 1000,
              "episodes of `episode_s` from as many random start poses per evaluation "
              "(fitness and metrics: their means)");
    replay.Fields(v);
    world.Fields(v);
    v.Integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max(),
              "simulator seed (ODE, IR noise, start poses); default derived from `run.seed`");
  }
};

/// Reads the keys (the caller reads `type` and `workers` and calls Finish()).
CoordinatedPairSettings ReadCoordinatedPairSettings(ConfigSection& config,
                                                    const EnvironmentContext& context);

/// The zone logic (docs/applications.md): two zones, A (0) and B (1), `first` active first.
/// Every tick in which all robots are inside the active zone adds one tick to its harvest
/// (accumulated: the ticks need not follow one another); at `dwell_ticks` the zone counts
/// one harvest, its count starts again from 0 and the other zone becomes active.
class ZoneHarvest {
 public:
  ZoneHarvest(std::vector<robot3d::TargetZone> zones, long dwell_ticks, int first = 0);
  /// One control tick with the robots at `positions`; true when it completed a harvest.
  bool Tick(std::span<const Eigen::Vector2d> positions);
  int active() const { return active_; }
  const robot3d::TargetZone& zone(int k) const { return zones_[static_cast<std::size_t>(k)]; }
  const robot3d::TargetZone& active_zone() const { return zone(active_); }
  int harvests() const { return static_cast<int>(sequence_.size()); }
  /// The zones harvested, in order (0: A, 1: B): 0, 1, 0, 1, ...
  const std::vector<int>& sequence() const { return sequence_; }
  /// Ticks towards the active zone's next harvest, in [0, dwell_ticks).
  long progress() const { return progress_; }
  long dwell_ticks() const { return dwell_ticks_; }
  /// Ticks in which all robots were inside the active zone together.
  long together_ticks() const { return together_; }
  /// Round trips completed: the first zone, then the other, then the first again is one
  /// (harvests 1, 2, 3); every further two harvests another.
  int round_trips() const { return harvests() >= 3 ? (harvests() - 1) / 2 : 0; }

 private:
  std::vector<robot3d::TargetZone> zones_;
  long dwell_ticks_;
  int active_;
  long progress_ = 0;
  long together_ = 0;
  std::vector<int> sequence_;
};

/// One robot's approach in one tick (docs/applications.md): 1 when it ends the tick inside
/// the zone; else how much closer to the zone's centre it got, as a fraction of the step it
/// makes at top speed (`top_step_m`), clamped to [-1, 1].
double TickApproach(const robot3d::TargetZone& zone, const Eigen::Vector2d& before,
                    const Eigen::Vector2d& after, double top_step_m);

/// The fitness of one robot over one episode (docs/applications.md): harvests plus the
/// fraction of the next one (progress / dwell ticks) -- shared by the pair -- plus
/// `shaping` times the robot's own approach (its mean TickApproach to the active zone,
/// clamped to [0, 1]).
double PairFitness(int harvests, double progress_fraction, double approach, double shaping);

/// The controller inputs of robot `robot` (docs/applications.md): its IR activations in the
/// model's order, then the distance (/ `diagonal`, clamped to [0, 1]) and bearing (/ pi, in
/// (-1, 1]) to the other robot, to the active zone's centre, to zone A's and to zone B's.
/// `out` has ir_sensors(robot) + 8 entries; the IR rays are those of the last Sense().
void PairInputs(const wheeled::WheeledWorld& world, int robot, const ZoneHarvest& zones,
                double diagonal, std::span<double> out);

/// What the pair did over one episode (or one replay start).
struct PairReport {
  int first = 0;  ///< the zone active first (0: A, 1: B)
  int harvests = 0;
  std::vector<int> sequence;  ///< the zones harvested, in order
  int round_trips = 0;
  double progress_fraction = 0.0;  ///< towards the next harvest at the end, in [0, 1)
  double together_s = 0.0;         ///< time both were inside the active zone
  double minutes = 0.0;
  bool diverged = false;
  struct Robot {
    double approach = 0.0;  ///< mean TickApproach to the active zone
    std::int64_t collisions = 0;
    double distance_m = 0.0;
    int cells_visited = 0;
    double fitness = 0.0;
  };
  std::vector<Robot> robots;
};

class CoordinatedPairEnvironment : public Environment, public wheeled::WheeledTask {
 public:
  /// Loads the robots and the arena; throws evorof::Error naming the key when they do not fit.
  CoordinatedPairEnvironment(CoordinatedPairSettings settings, std::string file = "");
  ~CoordinatedPairEnvironment() override;

  std::string type() const override { return "coordinated_pair"; }
  /// inputs: PairInputs (the IR sensors and eight virtual sensors); outputs: left and right
  /// wheel speed in [-1, 1]
  ControllerShape shape() const override;
  int agents() const override { return 2; }
  EpisodeRecords RunEpisode(std::span<Evolvable* const> controllers, std::uint64_t seed) override;
  std::vector<std::string> metric_names() const override;
  std::string default_fitness() const override { return "reported"; }
  nlohmann::json RunState() override;
  void ResumeRun(const std::string& run_directory, const nlohmann::json& state) override;
  void BeginRun(const std::string& run_directory) override;
  void EpisodeFinished(std::int64_t generation, const EpisodeRecords& records) override;
  nlohmann::json FinishRun(std::span<Evolvable* const> best,
                           const std::string& run_directory) override;

  /// The controllers (null: that robot stands still) drive the pair for `seconds` in the
  /// world as it is, zone `first` (0: A, 1: B) active first. `trace` (when given) gets every
  /// tick's positions.
  PairReport Drive(std::span<Evolvable* const> controllers, double seconds, int first = 0,
                   wheeled::Trace* trace = nullptr);

  nlohmann::json Replay(std::span<Evolvable* const> controllers,
                        const wheeled::ReplayRequest& request) const override;
  wheeled::ReplayRequest DefaultReplay() const override;
  const wheeled::WheeledWorld& task_world() const override { return *world_; }
  int steps_per_tick() const override { return settings_.world.steps_per_tick; }

  const CoordinatedPairSettings& settings() const { return settings_; }
  wheeled::WheeledWorld& world() { return *world_; }
  /// The diagonal of the arena's extent (robot3d::ArenaExtent), m: the distance inputs' scale.
  double diagonal() const { return diagonal_; }
  /// Zones A and B: the arena's first two `target` lines.
  const std::vector<robot3d::TargetZone>& zones() const { return zones_; }

 private:
  CoordinatedPairSettings settings_;
  std::string file_;
  std::unique_ptr<wheeled::WheeledWorld> world_;
  std::vector<robot3d::TargetZone> zones_;
  double diagonal_ = 1.0;
  RowFile pair_csv_;
  std::int64_t episodes_ = 0;
  std::int64_t evaluations_ = 0;
  std::int64_t first_round_trip_ = -1;  ///< evaluations up to the first round trip; -1: none
};

/// Registers "coordinated_pair".
void RegisterCoordinatedPairEnvironment(EnvironmentRegistry& registry);

}  // namespace evorof::coordinated_pair
