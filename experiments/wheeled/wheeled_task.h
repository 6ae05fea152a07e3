#pragma once
// What the wheeled tasks (collision avoidance, the coordinated pair) share besides their
// world: the path of a robot (distance, ground cells), trajectories as the CSV that
// tools/plot_trajectory reads, and the replay test of the best controllers that
// `evorof replay-run` runs on any of them (WheeledTask).

#include <cstdint>
#include <functional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "evorof/control/evolvable.h"

namespace evorof::wheeled {

class WheeledWorld;

/// The median of `v` (0 when empty; the mean of the middle two when even).
double Median(std::vector<double> v);

/// One robot's path on the ground: its length and the distinct cell_m x cell_m cells it
/// visited (cell (floor(x / cell_m), floor(y / cell_m))).
class PathMeter {
 public:
  explicit PathMeter(double cell_m) : cell_m_(cell_m) {}
  /// The robot is at `position` now (the first call starts the path).
  void Visit(const Eigen::Vector2d& position);
  double distance_m() const { return distance_m_; }
  int cells_visited() const { return static_cast<int>(cells_.size()); }
  /// min(1, cells_visited * cell_m / distance_m): new ground per metre driven
  double exploration() const;

 private:
  double cell_m_;
  double distance_m_ = 0.0;
  bool started_ = false;
  Eigen::Vector2d last_ = Eigen::Vector2d::Zero();
  std::set<std::pair<long, long>> cells_;
};

/// A trajectory: one row per control tick, t then x and y of robot 0, 1, ...
using Trace = std::vector<std::vector<double>>;
/// A trace as CSV: columns t, com.x, com.y for one robot; t, r0.com.x, r0.com.y, r1.com.x,
/// ... for several (what tools/plot_trajectory reads).
std::string TrajectoryCsv(const Trace& trace, int robots);
/// The row of `world`'s robots now: t, x0, y0, x1, y1, ...
std::vector<double> TraceRow(const WheeledWorld& world);

/// What a replay test drives (docs/applications.md).
struct ReplayRequest {
  std::string arena;  ///< an arena file; `""`: the task's
  double seconds = 60.0;
  int starts = 10;
  std::uint64_t seed = 1;        ///< of the start poses and the simulator
  Trace* first_trace = nullptr;  ///< the first start's trajectory
  /// called with the world, placed at the first start, before it drives (e.g. a recorder)
  std::function<void(WheeledWorld&)> before_first;
};

/// The longest drive of a replay start (s) and the most starts: `replay_s`, `replay_starts`
/// and evorof replay-run's --duration and --starts.
constexpr double kMaxReplaySeconds = 36000.0;
constexpr int kMaxReplayStarts = 10000;

/// The keys of the replay test every wheeled task shares, declared once
/// (evorof/common/options.h): a task sets its own defaults.
struct ReplaySettings {
  double cell_m = 0.25;
  double replay_s = 60.0;
  int replay_starts = 10;

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Number("cell_m", cell_m, 1e-3, 100.0,
             "edge of the ground cells counted by `cells_visited`, m");
    v.Number("replay_s", replay_s, 0.0, kMaxReplaySeconds,
             "at the run's end the best controllers (one per robot) drive this long from each "
             "replay start, s (0: no replay)");
    v.Integer("replay_starts", replay_starts, 1, kMaxReplayStarts,
              "random start poses of the final replay");
  }
  /// The request a task's FinishRun makes (best/replay.json): replay_s, replay_starts, and a
  /// seed derived from the task's simulator seed.
  ReplayRequest Request(std::int64_t seed) const;
};

/// A wheeled task whose best controllers `evorof replay-run` replays.
class WheeledTask {
 public:
  virtual ~WheeledTask() = default;
  /// The request the task's FinishRun makes (best/replay.json).
  virtual ReplayRequest DefaultReplay() const = 0;
  /// The replay test of the controllers (one per robot: controllers[k] drives robot k) in a
  /// world of its own: `starts` drives of `seconds` from random free start poses drawn from
  /// the seed. Returns the JSON that best/replay.json and replay-run print.
  virtual nlohmann::json Replay(std::span<Evolvable* const> controllers,
                                const ReplayRequest& request) const = 0;
  /// The task's world (its arena, its tick).
  virtual const WheeledWorld& task_world() const = 0;
  /// Physics steps per control tick.
  virtual int steps_per_tick() const = 0;
};

/// The end of a wheeled run: the task's default replay of `best` (one controller per robot)
/// with the first start traced; with a run directory, best/replay.json and
/// best/trajectory.csv. Returns the replay's JSON, and in `out` the replay (`replay`) and its
/// figures named by `keys`, as summary.json shows them.
nlohmann::json ReplayBest(const WheeledTask& task, std::span<Evolvable* const> best,
                          const std::string& run_directory, std::span<const char* const> keys,
                          nlohmann::json& out);

}  // namespace evorof::wheeled
