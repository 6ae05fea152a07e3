#include "experiments/collision_avoidance/collision_avoidance_environment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "evorof/common/error.h"
#include "evorof/common/log.h"
#include "evorof/common/options.h"
#include "evorof/common/rng.h"
#include "evorof/genome/text_format.h"
#include "robot3d/sim/csv_columns.h"
#include "robot3d/sim/state.h"

namespace evorof::collision_avoidance {
namespace {

const std::vector<std::string> kMetrics = {
    "collisions",   "collisions_per_min", "distance_m",  "cells_visited", "speed",
    "straightness", "clearance",          "exploration", "righted",       "life_s"};

// `controller` drives the robot of `world` for `seconds` from where it is, scored after
// `unscored_s`; a fresh brain (the controller's state is its own, the robot's is the world's)
DriveReport DriveController(wheeled::WheeledWorld& world, Evolvable& controller, double cell_m,
                            double collision_factor, double unscored_s, double seconds,
                            wheeled::Trace* trace) {
  const std::unique_ptr<Brain> brain = controller.MakeBrain();
  const double tick = world.tick_s();
  const long ticks = world.timing().TicksIn(seconds);
  const long unscored = std::min(ticks - 1, std::lround(unscored_s / tick));
  const int n_ir = world.ir_sensors(0);
  std::vector<double> in(static_cast<std::size_t>(n_ir)), out(2);
  robot3d::State& state = world.state();
  const std::int64_t collisions_before = state.collisions(robot3d::RobotId{0});
  DriveReport r;
  wheeled::PathMeter path(cell_m);
  auto visit = [&] {
    path.Visit(world.Pose(0).position);
    if (trace) trace->push_back(wheeled::TraceRow(world));
  };
  visit();
  double fitness = 0, speed = 0, straight = 0, clear = 0;
  long t = 0;
  for (; t < ticks && !state.diverged(); ++t) {
    world.Sense();
    world.ReadIr(0, in);
    brain->Step(tick, in, out);
    world.Drive(0, out[0], out[1]);
    world.Tick();
    if (state.diverged()) break;
    visit();
    if (t < unscored) continue;
    world.Sense();  // what the robot sees after the tick: the clearance it kept
    world.ReadIr(0, in);
    const double max_ir = in.empty() ? 0.0 : *std::max_element(in.begin(), in.end());
    const auto [left, right] = world.WheelSpeeds(0);
    const double forward = world.ForwardSpeed(0) / world.top_speed(0);
    double v = 0, s = 0, c = 0;
    const double f =
        CollisionAvoidanceEnvironment::TickFitness(forward, left - right, max_ir, &v, &s, &c);
    // a tick in contact with a wall or another robot scores nothing (docs/applications.md)
    if (!state.colliding(robot3d::RobotId{0})) fitness += f;
    speed += v;
    straight += s;
    clear += c;
  }
  const double scored = static_cast<double>(std::max(1L, t - unscored));
  r.distance_m = path.distance_m();
  r.cells_visited = path.cells_visited();
  // new ground per metre driven: 1 on a straight path, small when shuttling or circling
  r.exploration = path.exploration();
  r.fitness = fitness / scored * r.exploration;
  r.speed = speed / scored;
  r.straightness = straight / scored;
  r.clearance = clear / scored;
  r.collisions = state.collisions(robot3d::RobotId{0}) - collisions_before;
  // every collision event takes its share of what the drive earned (docs/applications.md)
  r.fitness *= std::pow(collision_factor, static_cast<double>(r.collisions));
  r.minutes = static_cast<double>(t) * tick / 60.0;
  r.diverged = state.diverged();
  return r;
}

}  // namespace

CollisionAvoidanceSettings ReadCollisionAvoidanceSettings(ConfigSection& c,
                                                          const EnvironmentContext& context) {
  CollisionAvoidanceSettings s;
  s.seed = static_cast<std::int64_t>(DeriveSeed(context.run_seed, "collision-avoidance") >> 1);
  ReadFields(s, c);
  return s;
}

double CollisionAvoidanceEnvironment::TickFitness(double forward, double difference, double max_ir,
                                                  double* speed, double* straightness,
                                                  double* clearance) {
  const double v = std::clamp(forward, 0.0, 1.0);  // forwards only
  const double dv = std::clamp(0.5 * std::abs(difference), 0.0, 1.0);
  const double i = std::clamp(max_ir, 0.0, 1.0);
  const double s = 1.0 - std::sqrt(dv), c = 1.0 - i;
  if (speed) *speed = v;
  if (straightness) *straightness = s;
  if (clearance) *clearance = c;
  return v * s * c;
}

CollisionAvoidanceEnvironment::CollisionAvoidanceEnvironment(CollisionAvoidanceSettings settings,
                                                             std::string file)
    : settings_(std::move(settings)), file_(std::move(file)) {
  world_ = std::make_unique<wheeled::WheeledWorld>(
      std::vector<std::string>{settings_.robot}, settings_.arena, settings_.world,
      static_cast<std::uint64_t>(settings_.seed), file_);
  if (world_->ir_sensors(0) == 0)
    throw Error(SourceLocation{file_, 0, "environment.robot"},
                settings_.robot + ": no IR sensors to avoid collisions with");
  // the robot's first pose: a free one drawn from the environment's seed
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(settings_.seed), "start"));
  const robot3d::GroundPose start = world_->RandomFreePose(0, rng);
  world_->Place({&start, 1});
}

CollisionAvoidanceEnvironment::~CollisionAvoidanceEnvironment() = default;

ControllerShape CollisionAvoidanceEnvironment::shape() const {
  return {world_->ir_sensors(0), 2, world_->tick_s()};
}

std::vector<std::string> CollisionAvoidanceEnvironment::metric_names() const { return kMetrics; }

DriveReport CollisionAvoidanceEnvironment::Drive(Evolvable& controller, double unscored_s,
                                                 double seconds, wheeled::Trace* trace) {
  return DriveController(*world_, controller, settings_.replay.cell_m, settings_.collision_factor,
                         unscored_s, seconds, trace);
}

EpisodeRecord CollisionAvoidanceEnvironment::RunEpisode(Evolvable& controller, std::uint64_t seed) {
  double unscored = 0.0;
  DriveReport d;
  if (settings_.online()) {
    unscored = settings_.recovery_s;
    d = Drive(controller, unscored, unscored + settings_.evaluation_s);
  } else {
    // the mean of `starts` drives from random start poses (collisions and time: their sums)
    Rng rng(DeriveSeed(seed, "start"));
    const double n = settings_.starts;
    for (int k = 0; k < settings_.starts && !d.diverged; ++k) {
      const robot3d::GroundPose start = world_->RandomFreePose(0, rng);
      world_->Place({&start, 1});
      const DriveReport one = Drive(controller, 0.0, settings_.evaluation_s);
      d.fitness += one.fitness / n;
      d.speed += one.speed / n;
      d.straightness += one.straightness / n;
      d.clearance += one.clearance / n;
      d.exploration += one.exploration / n;
      d.distance_m += one.distance_m / n;
      d.cells_visited += one.cells_visited;
      d.collisions += one.collisions;
      d.minutes += one.minutes;
      d.diverged = one.diverged;
    }
    d.cells_visited = static_cast<int>(std::lround(d.cells_visited / n));
  }
  bool righted = false;
  if (settings_.online()) {
    life_s_ += d.minutes * 60.0;
    // a robot that tipped over is put back on its wheels where it lies, as the experimenter
    // would (docs/applications.md)
    if (!d.diverged && !world_->Upright(0)) {
      const robot3d::GroundPose here = world_->Pose(0);
      world_->Place({&here, 1});
      righted = true;
    }
  }
  EpisodeRecord r;
  const double tick = world_->tick_s();
  const double drives = settings_.online() ? 1.0 : settings_.starts;
  r.max_steps = std::max(1L, std::lround(drives * (unscored + settings_.evaluation_s) / tick));
  r.steps = std::lround(d.minutes * 60.0 / tick);
  r.reported = d.fitness;
  if (d.diverged) {
    Logger("collision_avoidance")->warn("simulation diverged ({})", world_->state().divergence());
    r.reported = 0.0;
    // a broken world cannot carry on: the robot starts again from a free pose
    Rng rng(DeriveSeed(seed, "restart"));
    const robot3d::GroundPose start = world_->RandomFreePose(0, rng);
    world_->Place({&start, 1});
  }
  const double values[] = {static_cast<double>(d.collisions),
                           d.collisions_per_min(),
                           d.distance_m,
                           static_cast<double>(d.cells_visited),
                           d.speed,
                           d.straightness,
                           d.clearance,
                           d.exploration,
                           righted ? 1.0 : 0.0,
                           life_s_};
  for (std::size_t k = 0; k < kMetrics.size(); ++k) r.metrics.push_back({kMetrics[k], values[k]});
  return r;
}

void CollisionAvoidanceEnvironment::BeginRun(const std::string& run_directory) {
  evaluations_ = 0;
  if (run_directory.empty()) return;
  collisions_csv_.Begin(run_directory + "/collisions.csv",
                        "evaluation,generation,life_s,collisions,collisions_per_min,distance_m,"
                        "cells_visited,fitness");
}

void CollisionAvoidanceEnvironment::EpisodeFinished(std::int64_t generation,
                                                    const EpisodeRecords& records) {
  const std::int64_t evaluation = evaluations_++;
  if (!collisions_csv_.is_open() || records.empty()) return;
  const EpisodeRecord& r = records[0];
  collisions_csv_.Append(
      std::to_string(evaluation) + ',' + std::to_string(generation) + ',' +
      FormatExact(r.metric("life_s")) + ',' + FormatExact(r.metric("collisions")) + ',' +
      FormatExact(r.metric("collisions_per_min")) + ',' + FormatExact(r.metric("distance_m")) +
      ',' + FormatExact(r.metric("cells_visited")) + ',' + FormatExact(r.reported));
}

nlohmann::json CollisionAvoidanceEnvironment::RunState() {
  return {{"evaluations", evaluations_}, {"collisions_csv_bytes", collisions_csv_.bytes()}};
}

void CollisionAvoidanceEnvironment::ResumeRun(const std::string& run_directory,
                                              const nlohmann::json& state) {
  const std::int64_t evaluations = state.value("evaluations", std::int64_t{-1});
  const std::int64_t bytes = state.value("collisions_csv_bytes", std::int64_t{-1});
  if (evaluations < 0 || bytes < 0)
    throw Error(SourceLocation{run_directory + "/checkpoint.json", 0, "environment"},
                "no collision avoidance state (evaluations, collisions_csv_bytes)");
  if (run_directory.empty() || bytes == 0) {
    BeginRun(run_directory);
  } else {
    collisions_csv_.Resume(run_directory + "/collisions.csv", bytes);
  }
  evaluations_ = evaluations;
}

wheeled::ReplayRequest CollisionAvoidanceEnvironment::DefaultReplay() const {
  return settings_.replay.Request(settings_.seed);
}

nlohmann::json CollisionAvoidanceEnvironment::Replay(std::span<Evolvable* const> controllers,
                                                     const wheeled::ReplayRequest& request) const {
  Evolvable& controller = *controllers[0];
  const std::string arena_file = request.arena.empty() ? settings_.arena : request.arena;
  const double seconds = request.seconds;
  const int starts = request.starts;
  const std::uint64_t seed = request.seed;
  wheeled::WheeledWorld world({settings_.robot}, arena_file, settings_.world, seed, file_);
  Rng rng(DeriveSeed(seed, "replay-starts"));
  std::int64_t collisions = 0;
  double minutes = 0;
  std::vector<double> per_minute, distance, cells;
  nlohmann::json runs = nlohmann::json::array();
  bool diverged = false;
  for (int k = 0; k < starts; ++k) {
    const robot3d::GroundPose start = world.RandomFreePose(0, rng);
    world.Place({&start, 1});
    if (k == 0 && request.before_first) request.before_first(world);
    const DriveReport d =
        DriveController(world, controller, settings_.replay.cell_m, settings_.collision_factor, 0.0,
                        seconds, k == 0 ? request.first_trace : nullptr);
    if (k == 0) world.set_observer(nullptr);
    collisions += d.collisions;
    minutes += d.minutes;
    per_minute.push_back(d.collisions_per_min());
    distance.push_back(d.distance_m);
    cells.push_back(d.cells_visited);
    diverged = diverged || d.diverged;
    runs.push_back({{"x", start.position.x()},
                    {"y", start.position.y()},
                    {"heading", start.heading},
                    {"collisions", d.collisions},
                    {"distance_m", d.distance_m},
                    {"cells_visited", d.cells_visited}});
  }
  nlohmann::json j;
  j["arena"] = arena_file;
  j["duration_s"] = seconds;
  j["starts"] = starts;
  j["seed"] = seed;
  j["collisions"] = collisions;
  j["collisions_per_min"] = minutes > 0 ? static_cast<double>(collisions) / minutes : 0.0;
  j["median_collisions_per_min"] = wheeled::Median(per_minute);
  j["distance_m"] = wheeled::Median(distance);
  j["cells_visited"] = wheeled::Median(cells);
  j["diverged"] = diverged;
  j["runs"] = runs;
  return j;
}

double CollisionAvoidanceEnvironment::Validate(Evolvable& controller, std::uint64_t seed) {
  if (!has_validation())
    throw std::logic_error("CollisionAvoidanceEnvironment::Validate: validation_s is 0");
  wheeled::ReplayRequest request;
  request.seconds = settings_.validation_s;
  request.starts = settings_.validation_starts;
  request.seed = seed;
  Evolvable* one[] = {&controller};
  const nlohmann::json drives = Replay(one, request);
  return -drives.at("collisions_per_min").get<double>() +
         drives.at("cells_visited").get<double>() / 1000.0;
}

nlohmann::json CollisionAvoidanceEnvironment::FinishRun(std::span<Evolvable* const> best,
                                                        const std::string& run_directory) {
  collisions_csv_.Close();
  nlohmann::json out;
  if (best.empty() || best[0] == nullptr || !(settings_.replay.replay_s > 0)) return out;
  static constexpr const char* kKeys[] = {"collisions_per_min", "distance_m", "cells_visited"};
  wheeled::ReplayBest(*this, best.first(1), run_directory, kKeys, out);
  return out;
}

void RegisterCollisionAvoidanceEnvironment(EnvironmentRegistry& registry) {
  registry.Register("collision_avoidance",
                    [](ConfigSection& config, const EnvironmentContext& context) {
                      return std::make_unique<CollisionAvoidanceEnvironment>(
                          ReadCollisionAvoidanceSettings(config, context), config.file());
                    });
}

}  // namespace evorof::collision_avoidance
