// The coordinated_pair environment (docs/applications.md): the zone logic and the fitness
// against hand-computed cases, the virtual sensors' scaling with the robots placed by hand,
// a harvest in the simulated world, robot-robot collisions, the episode records, the replay,
// the keys table and bad input.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/engine/experiment.h"
#include "experiments/coordinated_pair/coordinated_pair_environment.h"
#include "experiments/environments.h"
#include "robot3d/sim/state.h"
#include "tests/common/docs_block.h"
#include "tests/common/error_of.h"
#include "tests/common/function_controller.h"
#include "tests/experiments/wheeled_task_test.h"

namespace evorof::coordinated_pair {
namespace {

using test_support::ErrorOf;
using testing::FunctionController;
using testing::Wheels;

Experiment Build(const std::string& environment_keys) {
  RegisterExperimentEnvironments();
  return testing::BuildTask("coordinated_pair", environment_keys, "pair.toml");
}

CoordinatedPairEnvironment& Env(Experiment& e) {
  return dynamic_cast<CoordinatedPairEnvironment&>(*e.wrapper->environment());
}

robot3d::TargetZone Zone(const char* name, double x, double y, double r) {
  robot3d::TargetZone z;
  z.name = name;
  z.center = {x, y};
  z.radius = r;
  return z;
}

TEST(CoordinatedPair, ZoneHarvestByHand) {
  // A at the origin, B at (1, 1), both 0.3 m; three ticks together make a harvest
  ZoneHarvest h({Zone("A", 0, 0, 0.3), Zone("B", 1, 1, 0.3)}, 3);
  const Eigen::Vector2d in_a(0.1, 0), rim_a(0.3, 0), out(0.5, 0.5), in_b(1.1, 0.9);
  auto tick = [&](Eigen::Vector2d p0, Eigen::Vector2d p1) {
    const Eigen::Vector2d both[] = {p0, p1};
    return h.Tick(both);
  };
  EXPECT_EQ(h.active(), 0);         // A first
  EXPECT_FALSE(tick(in_a, rim_a));  // both in A (the rim counts): 1 of 3
  EXPECT_EQ(h.progress(), 1);
  EXPECT_FALSE(tick(in_a, out));  // one outside: nothing, but nothing lost either
  EXPECT_EQ(h.progress(), 1);
  EXPECT_FALSE(tick(in_b, in_b));  // both in B, which is not active: nothing
  EXPECT_FALSE(tick(in_a, in_a));  // 2 of 3 (accumulated, not consecutive)
  EXPECT_TRUE(tick(in_a, in_a));   // 3 of 3: A harvested, B active
  EXPECT_EQ(h.harvests(), 1);
  EXPECT_EQ(h.active(), 1);
  EXPECT_EQ(h.progress(), 0);
  EXPECT_EQ(h.round_trips(), 0);
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(tick(in_a, in_a));  // A is empty now
  EXPECT_EQ(h.harvests(), 1);
  for (int k = 0; k < 3; ++k) tick(in_b, in_b);  // B harvested: A again
  EXPECT_EQ(h.harvests(), 2);
  EXPECT_EQ(h.active(), 0);
  EXPECT_EQ(h.round_trips(), 0);
  for (int k = 0; k < 3; ++k) tick(in_a, in_a);  // A, B, A: one round trip
  EXPECT_EQ(h.round_trips(), 1);
  EXPECT_EQ(h.sequence(), (std::vector<int>{0, 1, 0}));
  for (int k = 0; k < 3; ++k) tick(in_b, in_b);  // four harvests: still one
  EXPECT_EQ(h.round_trips(), 1);
  for (int k = 0; k < 3; ++k) tick(in_a, in_a);  // five: two
  EXPECT_EQ(h.round_trips(), 2);
  EXPECT_EQ(h.together_ticks(), 3 + 3 + 3 + 3 + 3);  // the five A ticks after the first don't
  // B first: B, A, B is the round trip
  ZoneHarvest b({Zone("A", 0, 0, 0.3), Zone("B", 1, 1, 0.3)}, 1, 1);
  const Eigen::Vector2d at_a[] = {in_a, in_a}, at_b[] = {in_b, in_b};
  EXPECT_FALSE(b.Tick(at_a));
  EXPECT_TRUE(b.Tick(at_b));
  EXPECT_TRUE(b.Tick(at_a));
  EXPECT_TRUE(b.Tick(at_b));
  EXPECT_EQ(b.sequence(), (std::vector<int>{1, 0, 1}));
  EXPECT_EQ(b.round_trips(), 1);
}

TEST(CoordinatedPair, FitnessByHand) {
  // two harvests, half the third, approach 0.8 with weight 0.5: 2 + 0.5 + 0.4
  EXPECT_DOUBLE_EQ(PairFitness(2, 0.5, 0.8, 0.5), 2.9);
  EXPECT_DOUBLE_EQ(PairFitness(0, 0.0, 0.3, 0.0), 0.0);  // no shaping: nothing without a zone
  EXPECT_DOUBLE_EQ(PairFitness(0, 0.0, 1.7, 1.0), 1.0);  // approach clamped to [0, 1]
  EXPECT_DOUBLE_EQ(PairFitness(1, -0.2, -1.0, 2.0), 1.0);
  // approach: a zone at the origin of 0.3 m, steps of at most 0.01 m
  const robot3d::TargetZone zone = Zone("A", 0, 0, 0.3);
  EXPECT_DOUBLE_EQ(TickApproach(zone, {1.0, 0}, {0.99, 0}, 0.01), 1.0);     // full speed towards
  EXPECT_NEAR(TickApproach(zone, {1.0, 0}, {0.995, 0}, 0.01), 0.5, 1e-12);  // half speed
  // sideways: 1 m out, 0.01 m across: sqrt(1.0001) - 1 = 0.00005 m further, 0.005 of a step
  EXPECT_NEAR(TickApproach(zone, {0, 1.0}, {0.01, 1.0}, 0.01), -0.005, 1e-6);
  EXPECT_DOUBLE_EQ(TickApproach(zone, {0.5, 0}, {0.52, 0}, 0.01), -1.0);  // away, clamped
  EXPECT_DOUBLE_EQ(TickApproach(zone, {0.1, 0}, {0.1, 0}, 0.01), 1.0);    // standing inside
  EXPECT_DOUBLE_EQ(TickApproach(zone, {0.31, 0}, {0.30, 0}, 0.01), 1.0);  // onto the rim
}

TEST(CoordinatedPair, ShapeIsFourIrAndEightVirtualSensors) {
  Experiment e = Build("");
  EXPECT_EQ(Env(e).shape().inputs, 12);
  EXPECT_EQ(Env(e).shape().outputs, 2);
  EXPECT_EQ(Env(e).agents(), 2);
  EXPECT_NEAR(Env(e).shape().tick_s, 0.02, 1e-12);
  // models/arenas/pair.arena: walls of 0.05 m at +-1 m, so its extent is +-1.025 m
  EXPECT_NEAR(Env(e).diagonal(), std::hypot(2.05, 2.05), 1e-9);
  EXPECT_EQ(Env(e).zones()[0].name, "A");
  EXPECT_EQ(Env(e).zones()[1].name, "B");
}

TEST(CoordinatedPair, VirtualSensorsAreScaledByHand) {
  Experiment e = Build("");
  CoordinatedPairEnvironment& env = Env(e);
  wheeled::WheeledWorld& world = env.world();
  // robot 0 at the origin facing +x, robot 1 0.15 m ahead of it facing back (-x)
  const robot3d::GroundPose poses[] = {{Eigen::Vector2d(0, 0), 0.0},
                                       {Eigen::Vector2d(0.15, 0), std::numbers::pi}};
  world.Place(poses);
  world.Sense();
  const double diag = env.diagonal(), pi = std::numbers::pi;
  const ZoneHarvest zones(env.zones(), 10);  // A (-0.55, -0.55) active
  std::vector<double> in(12);
  PairInputs(world, 0, zones, diag, in);
  EXPECT_GT(std::max(in[0], in[1]), 0.3);   // the front sensors see robot 1
  EXPECT_LT(std::max(in[2], in[3]), 0.05);  // the rear ones nothing (the walls are 1 m away)
  EXPECT_NEAR(in[4], 0.15 / diag, 1e-4);    // the other robot: straight ahead
  EXPECT_NEAR(in[5], 0.0, 1e-4);
  EXPECT_NEAR(in[6], 0.55 * std::sqrt(2.0) / diag, 1e-4);  // active zone A: behind, right
  EXPECT_NEAR(in[7], -0.75, 1e-4);                         // -135 degrees / 180
  EXPECT_NEAR(in[8], in[6], 1e-12);                        // zone A again
  EXPECT_NEAR(in[9], in[7], 1e-12);
  EXPECT_NEAR(in[10], 0.55 * std::sqrt(2.0) / diag, 1e-4);  // zone B: ahead, left, 45 degrees
  EXPECT_NEAR(in[11], 0.25, 1e-4);
  PairInputs(world, 1, zones, diag, in);
  EXPECT_NEAR(in[4], 0.15 / diag, 1e-4);  // robot 0 straight ahead of robot 1
  EXPECT_NEAR(std::abs(in[5]), 0.0, 1e-4);
  // zone B seen from (0.15, 0) facing -x: world angle atan2(0.55, 0.40), minus pi
  EXPECT_NEAR(in[10], std::hypot(0.40, 0.55) / diag, 1e-4);
  EXPECT_NEAR(in[11], (std::atan2(0.55, 0.40) - pi) / pi, 1e-4);
}

TEST(CoordinatedPair, StandingTogetherInZoneAHarvestsItOnce) {
  Experiment e = Build("dwell_s = 0.5");
  CoordinatedPairEnvironment& env = Env(e);
  // both robots parked in zone A, 0.1 m either side of its centre
  const robot3d::GroundPose poses[] = {{Eigen::Vector2d(-0.65, -0.55), 0.0},
                                       {Eigen::Vector2d(-0.45, -0.55), 0.0}};
  env.world().Place(poses);
  FunctionController stop = Wheels(env.shape(), 0.0, 0.0);
  Evolvable* pair[] = {&stop, &stop};
  const PairReport r = env.Drive(pair, 1.0);
  EXPECT_EQ(r.harvests, 1);  // 25 ticks together: A harvested, then B is active
  EXPECT_EQ(r.sequence, std::vector<int>{0});
  EXPECT_NEAR(r.together_s, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(r.progress_fraction, 0.0);
  // approach: 1 in each of the 25 ticks inside the active zone A, about 0 standing outside B
  EXPECT_NEAR(r.robots[0].approach, 0.5, 0.01);
  EXPECT_NEAR(r.robots[1].approach, 0.5, 0.01);
  EXPECT_NEAR(r.robots[0].fitness, 1.0 + 0.5 * r.robots[0].approach, 1e-12);
  EXPECT_EQ(r.robots[0].collisions, 0);
  EXPECT_LT(r.robots[0].distance_m, 0.01);
  // one inside, one just outside: no harvest, no time together
  const robot3d::GroundPose apart[] = {{Eigen::Vector2d(-0.55, -0.55), 0.0},
                                       {Eigen::Vector2d(-0.15, -0.55), 0.0}};
  env.world().Place(apart);
  const PairReport s = env.Drive(pair, 1.0);
  EXPECT_EQ(s.harvests, 0);
  EXPECT_EQ(s.together_s, 0.0);
  EXPECT_NEAR(s.robots[0].approach, 1.0, 1e-12);  // always inside A
  EXPECT_NEAR(s.robots[1].approach, 0.0, 0.01);   // standing outside
  EXPECT_NEAR(s.robots[0].fitness, 0.5, 1e-12);
  // robot 0 drives straight at zone A from 0.85 m (it gets there after 0.55 m), robot 1 away
  const robot3d::GroundPose towards[] = {{Eigen::Vector2d(0.3, -0.55), std::numbers::pi},
                                         {Eigen::Vector2d(0.5, 0.3), 0.0}};
  env.world().Place(towards);
  FunctionController go = Wheels(env.shape(), 1.0, 1.0);
  Evolvable* driving[] = {&go, &go};
  const PairReport d = env.Drive(driving, 1.0);
  // straight towards it: its approach is at most the path it drove over what top speed drives
  // in 1 s (less than 1: it starts from standing; the path also counts its body's rocking)
  EXPECT_LE(d.robots[0].approach, d.robots[0].distance_m / env.world().top_speed(0) + 0.01);
  EXPECT_GT(d.robots[0].approach, 0.6);
  EXPECT_LT(d.robots[1].approach, -0.5);         // away from A
  EXPECT_NEAR(d.robots[1].fitness, 0.0, 1e-12);  // clamped at 0
}

TEST(CoordinatedPair, RobotsMeetingHeadOnCollideOnceEach) {
  Experiment e = Build("");
  CoordinatedPairEnvironment& env = Env(e);
  // 0.3 m apart facing each other in the middle of the pen: they meet after about 0.1 m each
  // and keep pushing: one collision event each (docs/robot3d.md, "Collisions")
  const robot3d::GroundPose poses[] = {{Eigen::Vector2d(-0.15, 0), 0.0},
                                       {Eigen::Vector2d(0.15, 0), std::numbers::pi}};
  env.world().Place(poses);
  FunctionController go = Wheels(env.shape(), 1.0, 1.0);
  Evolvable* pair[] = {&go, &go};
  const PairReport r = env.Drive(pair, 2.0);
  EXPECT_EQ(r.robots[0].collisions, 1);
  EXPECT_EQ(r.robots[1].collisions, 1);
  // apart and driving away from each other: none
  const robot3d::GroundPose apart[] = {{Eigen::Vector2d(-0.15, 0), std::numbers::pi},
                                       {Eigen::Vector2d(0.15, 0), 0.0}};
  env.world().Place(apart);
  const PairReport s = env.Drive(pair, 2.0);
  EXPECT_EQ(s.robots[0].collisions, 0);
  EXPECT_EQ(s.robots[1].collisions, 0);
}

TEST(CoordinatedPair, EpisodeGivesOneRecordPerRobot) {
  Experiment e = Build("episode_s = 1.0");
  CoordinatedPairEnvironment& env = Env(e);
  FunctionController go = Wheels(env.shape(), 1.0, 1.0);
  Evolvable* pair[] = {&go, &go};
  const EpisodeRecords records = env.RunEpisode(pair, 7);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].metric("harvests"), records[1].metric("harvests"));  // shared
  EXPECT_GT(records[0].metric("distance_m"), 0.1);
  EXPECT_EQ(records[0].max_steps, 50);
  // the same seed: the same start poses and records
  const EpisodeRecords again = env.RunEpisode(pair, 7);
  EXPECT_EQ(again[0].reported, records[0].reported);
  EXPECT_EQ(again[1].metric("distance_m"), records[1].metric("distance_m"));
  // a missing partner stands still and takes no part
  Evolvable* alone[] = {&go, nullptr};
  const EpisodeRecords one = env.RunEpisode(alone, 7);
  EXPECT_TRUE(one[0].took_part);
  EXPECT_FALSE(one[1].took_part);
  EXPECT_LT(one[1].metric("distance_m"), 0.05);
}

TEST(CoordinatedPair, ReplayIsRepeatable) {
  Experiment e = Build("");
  CoordinatedPairEnvironment& env = Env(e);
  FunctionController turn = Wheels(env.shape(), 1.0, 0.6);
  Evolvable* pair[] = {&turn, &turn};
  wheeled::ReplayRequest request = env.DefaultReplay();
  request.seconds = 2.0;
  request.starts = 2;
  wheeled::Trace trace;
  request.first_trace = &trace;
  const nlohmann::json a = env.Replay(pair, request);
  request.first_trace = nullptr;
  EXPECT_EQ(a, env.Replay(pair, request));
  EXPECT_EQ(a["runs"].size(), 2u);
  EXPECT_TRUE(a.contains("harvests"));
  ASSERT_EQ(trace.size(), 101u);   // t = 0 and 100 ticks
  EXPECT_EQ(trace[0].size(), 5u);  // t, r0 x, y, r1 x, y
  EXPECT_EQ(wheeled::TrajectoryCsv(trace, 2).substr(0, 38),
            "t,r0.com.x,r0.com.y,r1.com.x,r1.com.y\n");
}

// the keys table of docs/applications.md is made from the one declaration, and every key
// the environment reads is in it
TEST(CoordinatedPair, KeysTableIsTheDeclaration) {
  Experiment e = Build("");
  testing::ExpectKeysTableIsTheDeclaration(CoordinatedPairSettings{}, "coordinated_pair", e);
}

TEST(CoordinatedPair, BadInputNamesTheKey) {
  EXPECT_NE(ErrorOf<Error>([] {
              Build("robot0 = 'morphologies/caterpillar.urdf'");
            }).find("pair.toml: environment.robot0"),
            std::string::npos);
  // the Scout of models/scout.urdf has two IR sensors, the Backbone cube four
  EXPECT_NE(
      ErrorOf<Error>([] { Build("robot1 = 'models/scout.urdf'"); }).find("environment.robot1"),
      std::string::npos);
  EXPECT_NE(ErrorOf<Error>([] {
              Build("arena = 'models/arenas/walls.arena'");
            }).find("environment.arena"),
            std::string::npos);
  EXPECT_NE(ErrorOf<Error>([] { Build("dwell_s = 0"); }).find("environment.dwell_s"),
            std::string::npos);
}

}  // namespace
}  // namespace evorof::coordinated_pair
