#include "experiments/coordinated_pair/coordinated_pair_environment.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "evorof/common/error.h"
#include "evorof/common/log.h"
#include "evorof/common/options.h"
#include "evorof/common/rng.h"
#include "evorof/genome/text_format.h"
#include "robot3d/sim/state.h"

namespace evorof::coordinated_pair {
namespace {

constexpr int kRobots = 2;
constexpr int kVirtualInputs = 8;

const std::vector<std::string> kMetrics = {"harvests",   "round_trips", "together_s",   "approach",
                                           "collisions", "distance_m",  "cells_visited"};

// Random free start poses of both robots, drawn one after the other from `rng`, then the
// zone active first (A or B, even odds).
struct Start {
  std::vector<robot3d::GroundPose> poses;
  int first = 0;
};
Start DrawStart(const wheeled::WheeledWorld& world, Rng& rng) {
  Start s;
  for (int r = 0; r < world.robots(); ++r) s.poses.push_back(world.RandomFreePose(r, rng, s.poses));
  s.first = rng.Bernoulli(0.5) ? 1 : 0;
  return s;
}

// The pair drives for `seconds` from where it is, zone `first` active first; a fresh brain each.
PairReport DrivePair(wheeled::WheeledWorld& world, const std::vector<robot3d::TargetZone>& zones,
                     double diagonal, const CoordinatedPairSettings& s,
                     std::span<Evolvable* const> controllers, double seconds, int first,
                     wheeled::Trace* trace) {
  const double tick = world.tick_s();
  const long ticks = world.timing().TicksIn(seconds);
  ZoneHarvest harvest(zones, std::max(1L, std::lround(s.dwell_s / tick)), first);
  robot3d::State& state = world.state();
  std::vector<std::unique_ptr<Brain>> brains;
  std::vector<wheeled::PathMeter> paths;
  std::vector<std::int64_t> collisions_before;
  for (int r = 0; r < kRobots; ++r) {
    Evolvable* c = r < static_cast<int>(controllers.size()) ? controllers[r] : nullptr;
    brains.push_back(c ? c->MakeBrain() : nullptr);
    paths.emplace_back(s.replay.cell_m);
    paths.back().Visit(world.Pose(r).position);
    collisions_before.push_back(state.collisions(robot3d::RobotId{r}));
  }
  if (trace) trace->push_back(wheeled::TraceRow(world));
  const int inputs = world.ir_sensors(0) + kVirtualInputs;
  std::vector<double> in(static_cast<std::size_t>(inputs)), out(2);
  std::vector<double> approach(kRobots, 0.0);
  std::vector<Eigen::Vector2d> positions(kRobots), before(kRobots);
  for (int r = 0; r < kRobots; ++r) positions[static_cast<std::size_t>(r)] = world.Pose(r).position;
  long t = 0;
  for (; t < ticks && !state.diverged(); ++t) {
    world.Sense();
    for (int r = 0; r < kRobots; ++r) {
      if (!brains[static_cast<std::size_t>(r)]) {
        world.Drive(r, 0.0, 0.0);
        continue;
      }
      PairInputs(world, r, harvest, diagonal, in);
      brains[static_cast<std::size_t>(r)]->Step(tick, in, out);
      world.Drive(r, out[0], out[1]);
    }
    world.Tick();
    if (state.diverged()) break;
    before = positions;
    for (int r = 0; r < kRobots; ++r) {
      const auto k = static_cast<std::size_t>(r);
      positions[k] = world.Pose(r).position;
      paths[k].Visit(positions[k]);
      // the approach to the zone active during this tick (before a harvest switches it)
      approach[k] +=
          TickApproach(harvest.active_zone(), before[k], positions[k], world.top_speed(r) * tick);
    }
    harvest.Tick(positions);
    if (trace) trace->push_back(wheeled::TraceRow(world));
  }
  PairReport report;
  report.first = first;
  report.harvests = harvest.harvests();
  report.sequence = harvest.sequence();
  report.round_trips = harvest.round_trips();
  report.progress_fraction =
      static_cast<double>(harvest.progress()) / static_cast<double>(harvest.dwell_ticks());
  report.together_s = static_cast<double>(harvest.together_ticks()) * tick;
  report.minutes = static_cast<double>(t) * tick / 60.0;
  report.diverged = state.diverged();
  for (int r = 0; r < kRobots; ++r) {
    PairReport::Robot robot;
    robot.approach = approach[static_cast<std::size_t>(r)] / static_cast<double>(std::max(1L, t));
    robot.collisions =
        state.collisions(robot3d::RobotId{r}) - collisions_before[static_cast<std::size_t>(r)];
    robot.distance_m = paths[static_cast<std::size_t>(r)].distance_m();
    robot.cells_visited = paths[static_cast<std::size_t>(r)].cells_visited();
    robot.fitness =
        PairFitness(report.harvests, report.progress_fraction, robot.approach, s.shaping);
    report.robots.push_back(robot);
  }
  return report;
}

}  // namespace

CoordinatedPairSettings ReadCoordinatedPairSettings(ConfigSection& c,
                                                    const EnvironmentContext& context) {
  CoordinatedPairSettings s;
  s.seed = static_cast<std::int64_t>(DeriveSeed(context.run_seed, "coordinated-pair") >> 1);
  ReadFields(s, c);
  return s;
}

ZoneHarvest::ZoneHarvest(std::vector<robot3d::TargetZone> zones, long dwell_ticks, int first)
    : zones_(std::move(zones)), dwell_ticks_(std::max(1L, dwell_ticks)), active_(first) {}

bool ZoneHarvest::Tick(std::span<const Eigen::Vector2d> positions) {
  const robot3d::TargetZone& zone = active_zone();
  const bool together =
      !positions.empty() && std::all_of(positions.begin(), positions.end(), [&](const auto& p) {
        return robot3d::InZone(robot3d::GroundPose{p, 0.0}, zone);
      });
  if (!together) return false;
  ++together_;
  if (++progress_ < dwell_ticks_) return false;
  sequence_.push_back(active_);
  progress_ = 0;
  active_ = (active_ + 1) % static_cast<int>(zones_.size());
  return true;
}

double TickApproach(const robot3d::TargetZone& zone, const Eigen::Vector2d& before,
                    const Eigen::Vector2d& after, double top_step_m) {
  if (robot3d::InZone(robot3d::GroundPose{after, 0.0}, zone)) return 1.0;
  const double closer = (before - zone.center).norm() - (after - zone.center).norm();
  return std::clamp(closer / top_step_m, -1.0, 1.0);
}

double PairFitness(int harvests, double progress_fraction, double approach, double shaping) {
  return static_cast<double>(harvests) + std::clamp(progress_fraction, 0.0, 1.0) +
         shaping * std::clamp(approach, 0.0, 1.0);
}

void PairInputs(const wheeled::WheeledWorld& world, int robot, const ZoneHarvest& zones,
                double diagonal, std::span<double> out) {
  const int n_ir = world.ir_sensors(robot);
  world.ReadIr(robot, out.first(static_cast<std::size_t>(n_ir)));
  const robot3d::GroundPose me = world.Pose(robot);
  const Eigen::Vector2d points[] = {world.Pose(1 - robot).position, zones.active_zone().center,
                                    zones.zone(0).center, zones.zone(1).center};
  std::size_t k = static_cast<std::size_t>(n_ir);
  for (const Eigen::Vector2d& p : points) {
    const robot3d::RangeBearing rb = robot3d::Sight(me, p);
    out[k++] = std::clamp(rb.distance / diagonal, 0.0, 1.0);
    out[k++] = rb.bearing / std::numbers::pi;
  }
}

CoordinatedPairEnvironment::CoordinatedPairEnvironment(CoordinatedPairSettings settings,
                                                       std::string file)
    : settings_(std::move(settings)), file_(std::move(file)) {
  world_ = std::make_unique<wheeled::WheeledWorld>(
      std::vector<std::string>{settings_.robot0, settings_.robot1}, settings_.arena,
      settings_.world, static_cast<std::uint64_t>(settings_.seed), file_);
  if (world_->ir_sensors(0) != world_->ir_sensors(1))
    throw Error(SourceLocation{file_, 0, "environment.robot1"},
                settings_.robot1 + " has " + std::to_string(world_->ir_sensors(1)) +
                    " IR sensors, robot0 " + std::to_string(world_->ir_sensors(0)) +
                    ": one controller shape needs as many");
  const robot3d::Arena& arena = world_->arena();
  if (arena.targets.size() < 2)
    throw Error(SourceLocation{file_, 0, "environment.arena"},
                (settings_.arena.empty() ? std::string("flat ground") : settings_.arena) +
                    ": needs two `target` zones (A and B)");
  zones_ = {arena.targets[0], arena.targets[1]};
  const Eigen::Vector4d extent = robot3d::ArenaExtent(arena);
  diagonal_ = std::hypot(extent[2] - extent[0], extent[3] - extent[1]);
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(settings_.seed), "start"));
  world_->Place(DrawStart(*world_, rng).poses);
}

CoordinatedPairEnvironment::~CoordinatedPairEnvironment() = default;

ControllerShape CoordinatedPairEnvironment::shape() const {
  return {world_->ir_sensors(0) + kVirtualInputs, 2, world_->tick_s()};
}

std::vector<std::string> CoordinatedPairEnvironment::metric_names() const { return kMetrics; }

PairReport CoordinatedPairEnvironment::Drive(std::span<Evolvable* const> controllers,
                                             double seconds, int first, wheeled::Trace* trace) {
  return DrivePair(*world_, zones_, diagonal_, settings_, controllers, seconds, first, trace);
}

EpisodeRecords CoordinatedPairEnvironment::RunEpisode(std::span<Evolvable* const> controllers,
                                                      std::uint64_t seed) {
  // the means of `starts` episodes from random free start poses drawn from the seed
  Rng rng(DeriveSeed(seed, "start"));
  const double n = settings_.starts;
  std::vector<PairReport::Robot> mean(kRobots);
  double harvests = 0, round_trips = 0, together = 0, minutes = 0;
  bool diverged = false;
  for (int k = 0; k < settings_.starts && !diverged; ++k) {
    const Start start = DrawStart(*world_, rng);
    world_->Place(start.poses);
    const PairReport one = Drive(controllers, settings_.episode_s, start.first);
    harvests += one.harvests / n;
    round_trips += one.round_trips / n;
    together += one.together_s / n;
    minutes += one.minutes;
    diverged = one.diverged;
    for (std::size_t r = 0; r < mean.size(); ++r) {
      mean[r].fitness += one.robots[r].fitness / n;
      mean[r].approach += one.robots[r].approach / n;
      mean[r].collisions += one.robots[r].collisions;
      mean[r].distance_m += one.robots[r].distance_m / n;
      mean[r].cells_visited += one.robots[r].cells_visited;
    }
  }
  if (diverged)
    Logger("coordinated_pair")->warn("simulation diverged ({})", world_->state().divergence());
  const double tick = world_->tick_s();
  EpisodeRecords records;
  for (std::size_t r = 0; r < mean.size(); ++r) {
    EpisodeRecord record;
    record.took_part = r < controllers.size() && controllers[r] != nullptr;
    record.max_steps = std::max(1L, std::lround(n * settings_.episode_s / tick));
    record.steps = std::lround(minutes * 60.0 / tick);
    record.reported = diverged ? 0.0 : mean[r].fitness;
    const double values[] = {harvests,
                             round_trips,
                             together,
                             mean[r].approach,
                             static_cast<double>(mean[r].collisions),
                             mean[r].distance_m,
                             std::round(mean[r].cells_visited / n)};
    for (std::size_t k = 0; k < kMetrics.size(); ++k)
      record.metrics.push_back({kMetrics[k], values[k]});
    records.push_back(std::move(record));
  }
  return records;
}

void CoordinatedPairEnvironment::BeginRun(const std::string& run_directory) {
  episodes_ = 0;
  evaluations_ = 0;
  first_round_trip_ = -1;
  if (run_directory.empty()) return;
  pair_csv_.Begin(run_directory + "/pair.csv",
                  "episode,evaluations,generation,harvests,round_trips,together_s,fitness0,"
                  "fitness1,collisions0,collisions1");
}

void CoordinatedPairEnvironment::EpisodeFinished(std::int64_t generation,
                                                 const EpisodeRecords& records) {
  const std::int64_t episode = episodes_++;
  for (const EpisodeRecord& r : records) evaluations_ += r.took_part ? 1 : 0;
  if (records.size() < 2) return;
  const EpisodeRecord& a = records[0];
  if (first_round_trip_ < 0 && a.metric("round_trips") > 0) first_round_trip_ = evaluations_;
  if (!pair_csv_.is_open()) return;
  std::string row = std::to_string(episode);
  for (const std::string& cell :
       {std::to_string(evaluations_), std::to_string(generation), FormatExact(a.metric("harvests")),
        FormatExact(a.metric("round_trips")), FormatExact(a.metric("together_s")),
        FormatExact(a.reported), FormatExact(records[1].reported),
        FormatExact(a.metric("collisions")), FormatExact(records[1].metric("collisions"))})
    row.append(",").append(cell);
  pair_csv_.Append(row);
}

nlohmann::json CoordinatedPairEnvironment::RunState() {
  return {{"episodes", episodes_},
          {"evaluations", evaluations_},
          {"first_round_trip_evaluations", first_round_trip_},
          {"pair_csv_bytes", pair_csv_.bytes()}};
}

void CoordinatedPairEnvironment::ResumeRun(const std::string& run_directory,
                                           const nlohmann::json& state) {
  const std::int64_t episodes = state.value("episodes", std::int64_t{-1});
  const std::int64_t evaluations = state.value("evaluations", std::int64_t{-1});
  const std::int64_t bytes = state.value("pair_csv_bytes", std::int64_t{-1});
  if (episodes < 0 || evaluations < 0 || bytes < 0)
    throw Error(SourceLocation{run_directory + "/checkpoint.json", 0, "environment"},
                "no coordinated pair state (episodes, evaluations, pair_csv_bytes)");
  if (run_directory.empty() || bytes == 0) {
    BeginRun(run_directory);
  } else {
    pair_csv_.Resume(run_directory + "/pair.csv", bytes);
  }
  episodes_ = episodes;
  evaluations_ = evaluations;
  first_round_trip_ = state.value("first_round_trip_evaluations", std::int64_t{-1});
}

wheeled::ReplayRequest CoordinatedPairEnvironment::DefaultReplay() const {
  return settings_.replay.Request(settings_.seed);
}

nlohmann::json CoordinatedPairEnvironment::Replay(std::span<Evolvable* const> controllers,
                                                  const wheeled::ReplayRequest& request) const {
  const std::string arena_file = request.arena.empty() ? settings_.arena : request.arena;
  wheeled::WheeledWorld world({settings_.robot0, settings_.robot1}, arena_file, settings_.world,
                              request.seed, file_);
  // the zones and the distance scale of the arena driven in
  const robot3d::Arena& arena = world.arena();
  if (arena.targets.size() < 2)
    throw Error(SourceLocation{arena_file, 0, ""}, "needs two `target` zones (A and B)");
  const std::vector<robot3d::TargetZone> zones = {arena.targets[0], arena.targets[1]};
  const Eigen::Vector4d extent = robot3d::ArenaExtent(arena);
  const double diagonal = std::hypot(extent[2] - extent[0], extent[3] - extent[1]);
  Rng rng(DeriveSeed(request.seed, "replay-starts"));
  std::int64_t collisions = 0;
  double minutes = 0;
  std::vector<double> per_minute, distance, cells, harvests, round_trips;
  nlohmann::json runs = nlohmann::json::array();
  bool diverged = false;
  for (int k = 0; k < request.starts; ++k) {
    const Start start = DrawStart(world, rng);
    const std::vector<robot3d::GroundPose>& starts = start.poses;
    world.Place(starts);
    if (k == 0 && request.before_first) request.before_first(world);
    const PairReport d = DrivePair(world, zones, diagonal, settings_, controllers, request.seconds,
                                   start.first, k == 0 ? request.first_trace : nullptr);
    if (k == 0) world.set_observer(nullptr);
    // per start: both robots' collisions together, their mean distance and cells
    const std::int64_t c = d.robots[0].collisions + d.robots[1].collisions;
    collisions += c;
    minutes += d.minutes;
    per_minute.push_back(d.minutes > 0 ? static_cast<double>(c) / d.minutes : 0.0);
    distance.push_back(0.5 * (d.robots[0].distance_m + d.robots[1].distance_m));
    cells.push_back(0.5 * (d.robots[0].cells_visited + d.robots[1].cells_visited));
    harvests.push_back(d.harvests);
    round_trips.push_back(d.round_trips);
    diverged = diverged || d.diverged;
    nlohmann::json robots = nlohmann::json::array();
    for (int r = 0; r < kRobots; ++r) {
      const PairReport::Robot& robot = d.robots[static_cast<std::size_t>(r)];
      robots.push_back({{"x", starts[static_cast<std::size_t>(r)].position.x()},
                        {"y", starts[static_cast<std::size_t>(r)].position.y()},
                        {"heading", starts[static_cast<std::size_t>(r)].heading},
                        {"collisions", robot.collisions},
                        {"distance_m", robot.distance_m},
                        {"cells_visited", robot.cells_visited},
                        {"fitness", robot.fitness}});
    }
    runs.push_back({{"first_zone", zones[static_cast<std::size_t>(d.first)].name},
                    {"harvests", d.harvests},
                    {"sequence", d.sequence},
                    {"round_trips", d.round_trips},
                    {"together_s", d.together_s},
                    {"robots", robots}});
  }
  nlohmann::json j;
  j["arena"] = arena_file;
  j["duration_s"] = request.seconds;
  j["starts"] = request.starts;
  j["seed"] = request.seed;
  j["collisions"] = collisions;
  j["collisions_per_min"] = wheeled::Median(per_minute);
  j["all_collisions_per_min"] = minutes > 0 ? static_cast<double>(collisions) / minutes : 0.0;
  j["distance_m"] = wheeled::Median(distance);
  j["cells_visited"] = wheeled::Median(cells);
  j["harvests"] = wheeled::Median(harvests);
  j["round_trips"] = wheeled::Median(round_trips);
  j["round_trip_starts"] =
      std::count_if(round_trips.begin(), round_trips.end(), [](double n) { return n >= 1; });
  j["diverged"] = diverged;
  j["runs"] = runs;
  return j;
}

nlohmann::json CoordinatedPairEnvironment::FinishRun(std::span<Evolvable* const> best,
                                                     const std::string& run_directory) {
  pair_csv_.Close();
  nlohmann::json out;
  out["first_round_trip_evaluations"] =
      first_round_trip_ < 0 ? nlohmann::json(nullptr) : nlohmann::json(first_round_trip_);
  if (best.size() < 2 || best[0] == nullptr || best[1] == nullptr ||
      !(settings_.replay.replay_s > 0))
    return out;
  static constexpr const char* kKeys[] = {"harvests", "round_trips", "collisions_per_min",
                                          "distance_m", "cells_visited"};
  wheeled::ReplayBest(*this, best, run_directory, kKeys, out);
  return out;
}

void RegisterCoordinatedPairEnvironment(EnvironmentRegistry& registry) {
  registry.Register("coordinated_pair",
                    [](ConfigSection& config, const EnvironmentContext& context) {
                      return std::make_unique<CoordinatedPairEnvironment>(
                          ReadCoordinatedPairSettings(config, context), config.file());
                    });
}

}  // namespace evorof::coordinated_pair
