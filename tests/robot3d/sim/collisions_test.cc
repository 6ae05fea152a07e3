// Collision events (State::collisions): a contact with an obstacle or another
// robot starts one, a continuing contact is one, the ground and a robot's own
// parts never count; hand-made cases with a known number of hits.

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/actuation/wheels.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/model/urdf_loader.h"
#include "robot3d/physics/ode/ode_engine.h"
#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/state.h"
#include "robot3d/world/arena.h"

namespace robot3d {
namespace {

constexpr double kDt = 0.005;

// a wall across the x axis at x = 0.4 (its near face at 0.375)
SimOptions WallAhead() {
  SimOptions options;
  options.physics.ode.iterations = 20;
  options.arena = ParseArena("wall 0.4 -1 0.4 1 0.2 0.05\n", "wall.arena");
  return options;
}

void Drive(State& state, int robot, const WheelSet& wheels, double speed, double seconds) {
  for (long k = 0; k < std::lround(seconds / kDt); ++k) {
    DriveWheels(state.actuators(), robot3d::RobotId{robot}, wheels, speed, speed);
    state.Step(kDt);
  }
}

TEST(Collisions, PushingAgainstAWallIsOneEvent) {
  const Model scout = LoadModel("models/scout.urdf");
  const WheelSet wheels = FindWheels(scout);
  State state({RobotPlacement::OnGround(scout, 0, 0)}, WallAhead());
  Drive(state, 0, wheels, 8.0, 0.5);  // 0.14 m at 0.28 m/s: not there yet
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 0);
  EXPECT_FALSE(state.colliding(robot3d::RobotId{0}));
  Drive(state, 0, wheels, 8.0, 4.0);  // hits the wall and keeps pushing for seconds
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 1);
  EXPECT_TRUE(state.colliding(robot3d::RobotId{0}));
}

TEST(Collisions, BackingOffAndHittingAgainIsASecondEvent) {
  const Model scout = LoadModel("models/scout.urdf");
  const WheelSet wheels = FindWheels(scout);
  State state({RobotPlacement::OnGround(scout, 0, 0)}, WallAhead());
  Drive(state, 0, wheels, 8.0, 2.0);
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 1);
  Drive(state, 0, wheels, -8.0, 1.0);
  EXPECT_FALSE(state.colliding(robot3d::RobotId{0}));
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 1);
  Drive(state, 0, wheels, 8.0, 2.0);
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 2);
}

TEST(Collisions, TwoRobotsMeetingHeadOnCountOneEach) {
  const Model scout = LoadModel("models/scout.urdf");
  const WheelSet wheels = FindWheels(scout);
  SimOptions options;
  options.physics.ode.iterations = 20;
  State state({RobotPlacement::OnGround(scout, 0, 0, 0.0),
               RobotPlacement::OnGround(scout, 0.5, 0, std::numbers::pi)},
              options);
  for (long k = 0; k < std::lround(3.0 / kDt); ++k) {
    DriveWheels(state.actuators(), robot3d::RobotId{0}, wheels, 8.0, 8.0);
    DriveWheels(state.actuators(), robot3d::RobotId{1}, wheels, 8.0, 8.0);
    state.Step(kDt);
  }
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 1);
  EXPECT_EQ(state.collisions(robot3d::RobotId{1}), 1);
}

TEST(Collisions, TheGroundAndTheRobotsOwnPartsNeverCount) {
  const Model caterpillar = LoadModel("morphologies/caterpillar.urdf");
  State state(caterpillar);
  for (long k = 0; k < std::lround(5.0 / kDt); ++k) {
    for (std::size_t j = 0; j < caterpillar.joints.size(); ++j)
      state.actuators().SetJointTarget(
          robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
          TravellingSine(static_cast<int>(j), state.time(), 1.2, 1.0, 1.5));
    state.Step(kDt);
  }
  EXPECT_GT(state.contact_count(), 0);
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 0);
}

// a chain of `links` boxes 0.13 m long, 0.05 m apart along x: each overlaps the next two at
// spawn, so a working pair filter (joined bodies, overlaps at spawn) leaves ground contacts only
std::string OverlappingChain(int links) {
  const std::string inertial =
      "<inertial><mass value='0.1'/><inertia ixx='1e-4' iyy='1e-4' izz='1e-4'/></inertial>"
      "<collision><geometry><box size='0.13 0.05 0.05'/></geometry></collision></link>";
  std::string xml = "<robot name='chain'>";
  for (int i = 0; i < links; ++i) xml += "<link name='l" + std::to_string(i) + "'>" + inertial;
  for (int i = 1; i < links; ++i) {
    xml += "<joint name='j" + std::to_string(i) + "' type='revolute'><parent link='l" +
           std::to_string(i - 1) + "'/><child link='l" + std::to_string(i) +
           "'/><origin xyz='0.05 0 0'/><axis xyz='0 0 1'/>"
           "<limit lower='-0.5' upper='0.5' effort='1' velocity='2'/></joint>";
  }
  return xml + "</robot>";
}

// the collision space and the pair filter scale: a 10,000-link chain (a hash space, pairs
// excluded in a sorted list) builds and steps on the ground without divergence or self-contacts
TEST(Collisions, ATenThousandLinkChainSimulates) {
  constexpr int kLinks = 10000;
  static_assert(kLinks > kHashSpaceGeoms);
  const Model chain = Compile(LoadUrdfString(OverlappingChain(kLinks), "chain.urdf"));
  ASSERT_EQ(chain.bodies.size(), static_cast<std::size_t>(kLinks));
  State state({RobotPlacement::OnGround(chain, 0, 0)});
  for (int k = 0; k < 8; ++k) {
    for (std::size_t j = 0; j < chain.joints.size(); j += 2)
      state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
                                       0.3);
    state.Step(kDt);
  }
  EXPECT_FALSE(state.diverged()) << state.divergence();
  // the boxes rest on the ground (at most 4 contacts each) and touch nothing else
  EXPECT_GT(state.contact_count(), 3 * kLinks);
  EXPECT_LE(state.contact_count(), 4 * kLinks);
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 0);
  EXPECT_LT(state.kinematics().CenterOfMass(robot3d::RobotId{0}).z(), 0.026);
}

TEST(Collisions, PlaceMovesTheRobotAndStartsCountingAgain) {
  const Model scout = LoadModel("models/scout.urdf");
  const WheelSet wheels = FindWheels(scout);
  State state({RobotPlacement::OnGround(scout, 0, 0)}, WallAhead());
  Drive(state, 0, wheels, 8.0, 3.0);
  ASSERT_EQ(state.collisions(robot3d::RobotId{0}), 1);
  const RobotPlacement p = RobotPlacement::OnGround(scout, -1.0, 0.5, std::numbers::pi / 2);
  state.Place(robot3d::RobotId{0}, p.position, p.heading_rad);
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 0);
  EXPECT_EQ(state.time(), 0.0);
  const GroundPose pose =
      state.sensors().Locate(robot3d::RobotId{0}, robot3d::ModuleId{wheels.module});
  EXPECT_NEAR(pose.position.x(), -1.0, 1e-9);
  EXPECT_NEAR(pose.position.y(), 0.5, 1e-9);
  EXPECT_NEAR(pose.heading, std::numbers::pi / 2, 1e-9);
  // facing +y, away from the wall: no more collisions
  Drive(state, 0, wheels, 8.0, 2.0);
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 0);
  EXPECT_THROW(state.Place(robot3d::RobotId{0}, Eigen::Vector3d(NAN, 0, 0), 0.0), Error);
}

}  // namespace
}  // namespace robot3d

namespace robot3d {
namespace {

TEST(Collisions, TheActiveWheelsIrSensorsSeeAMazeWallAhead) {
  const Model wheel = LoadModel("models/activewheel.urdf");
  SimOptions options = WallAhead();  // near face at x = 0.375
  State state({RobotPlacement::OnGround(wheel, 0.15, 0)}, options);
  state.UpdateIrSensors();
  // the front face is 0.0605 m ahead of the robot's origin: 0.16 m from the wall
  for (int s = 0; s < 6; ++s) {
    std::printf("ir %d: %.3f m\n", s,
                state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{s}));
    EXPECT_LT(state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{s}), 0.3);
  }
  for (int s = 6; s < 12; ++s)
    EXPECT_GT(state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{s}),
              0.29);  // nothing behind
}

}  // namespace
}  // namespace robot3d
