// Sensors: IR distance against the geometry and its seeded noise, IMU,
// touch, hinge angle and velocity.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot3d/model/model.h"
#include "robot3d/sensors/sensors.h"
#include "robot3d/world/arena.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

// a Backbone alone with a box whose near face is 0.15 m ahead of the module
// centre: the front IR sensor (at x = 0.0505) sees it 0.0995 m away
SimOptions BoxAhead(std::uint64_t seed) {
  SimOptions options;
  options.seed = seed;
  options.arena = ParseArena("box 0.2 0 0.1 0.4 0.3\n", "ahead.arena");
  return options;
}

TEST(SensorsTest, InfraredMeasuresTheDistanceWithSeededNoise) {
  const Model model = LoadModel("models/backbone.urdf");
  State state(model, BoxAhead(7));
  const int front = 0, back = 1;
  ASSERT_EQ(model.ir_sensors[front].name, "ir_front");
  ASSERT_EQ(model.ir_sensors[back].name, "ir_back");
  const double sigma = model.ir_sensors[front].noise;
  double sum = 0, sum2 = 0;
  const int n = 2000;
  std::vector<double> first;
  for (int k = 0; k < n; ++k) {
    state.UpdateIrSensors();
    const double d = state.ir_distance(front);
    sum += d;
    sum2 += d * d;
    if (k < 10) first.push_back(d);
    EXPECT_EQ(state.ir_distance(back), model.ir_sensors[back].range);  // nothing behind
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.15 - 0.0505, 4 * sigma / std::sqrt(n));
  EXPECT_NEAR(sd, sigma, 0.1 * sigma);
  // the same seed draws the same noise, another seed other noise
  State again(model, BoxAhead(7));
  State other(model, BoxAhead(8));
  for (int k = 0; k < 10; ++k) {
    again.UpdateIrSensors();
    other.UpdateIrSensors();
    EXPECT_EQ(again.ir_distance(front), first[k]);
    EXPECT_NE(other.ir_distance(front), first[k]);
  }
}

TEST(SensorsTest, InfraredIgnoresItsOwnBodyButSeesOtherModules) {
  // in the caterpillar, m1's front sensor looks into m0 (fused to it: ignored)
  // and m0's left sensor sees nothing; a wall beside m0 is seen by the left one
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SimOptions options;
  options.arena = ParseArena("wall -1 0.15 1 0.15 0.3 0.02\n", "wall.arena");
  State state(model, options);
  state.UpdateIrSensors();
  int left = -1;
  for (std::size_t s = 0; s < model.ir_sensors.size(); ++s) {
    if (model.ir_sensors[s].name == "m0_ir_left") left = static_cast<int>(s);
  }
  ASSERT_GE(left, 0);
  // the wall's near face is at y = 0.14; the sensor at y = 0.0505
  EXPECT_NEAR(state.ir_distance(left), 0.14 - 0.0505, 5 * model.ir_sensors[left].noise);
}

TEST(SensorsTest, TouchIsSetByGroundContact) {
  const Model model = LoadModel("models/backbone.urdf");
  State resting(model);
  for (int k = 0; k < 20; ++k) Step(model, resting, 0.005);
  EXPECT_TRUE(resting.Touching(0));
  EXPECT_GT(resting.contact_count(), 0);
  SimOptions high;
  high.spawn = Eigen::Vector3d(0, 0, 1);
  State falling(model, high);
  for (int k = 0; k < 20; ++k) Step(model, falling, 0.005);
  EXPECT_FALSE(falling.Touching(0));
}

TEST(SensorsTest, ImuReadsOrientationAndAngularVelocityInTheLinkFrame) {
  // a module turned by a wheel-like joint about the world z axis at 2 rad/s
  const std::string urdf =
      "<robot name='turntable'><link name='world'/><link name='plate'><inertial><mass value='1'/>"
      "<inertia ixx='0.01' iyy='0.01' izz='0.02'/></inertial></link>"
      "<joint name='spin' type='continuous'><parent link='world'/><child link='plate'/>"
      "<origin xyz='0 0 1' rpy='1.5707963267949 0 0'/><axis xyz='0 0 1'/>"
      "<limit effort='10' velocity='5'/></joint></robot>";
  const Model model = Compile(LoadUrdfString(urdf, "turntable.urdf"));
  State state(model);
  state.SetJointVelocity(0, 2.0);
  for (int k = 0; k < 100; ++k) Step(model, state, 0.005);
  const ImuReading imu = state.Imu(0);
  // the link's z axis is the joint axis: angular velocity (0, 0, 2) in the link frame
  EXPECT_NEAR(imu.angular_velocity.x(), 0.0, 1e-3);
  EXPECT_NEAR(imu.angular_velocity.y(), 0.0, 1e-3);
  EXPECT_NEAR(imu.angular_velocity.z(), 2.0, 1e-2);
  EXPECT_NEAR(state.JointVelocity(0), 2.0, 1e-2);
  // orientation: roll of 90 degrees, then the accumulated spin about the link z
  const Eigen::Quaterniond expected =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(state.JointPosition(0), Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(std::abs(imu.orientation.dot(expected)), 1.0, 1e-6);
}

TEST(SensorsTest, ModuleSensorsGatherWhatTheModuleSees) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SimOptions options;
  options.arena = ParseArena("wall -1 0.15 1 0.15 0.3 0.02\n", "wall.arena");
  State state(model, options);
  const int m = 1;
  state.SetJointTarget(model.modules[m].joints[0], 0.4);
  for (int k = 0; k < 100; ++k) Step(model, state, 0.005);
  state.BeginControlTick();
  ModuleSensors sensors;
  ReadModuleSensors(state, m, sensors);
  ASSERT_EQ(sensors.ir.size(), 4u);
  ASSERT_EQ(sensors.joint_positions.size(), 1u);
  EXPECT_EQ(sensors.joint_positions[0], state.JointPosition(model.modules[m].joints[0]));
  EXPECT_GT(sensors.joint_positions[0], 0.3);
  EXPECT_EQ(sensors.joint_velocities[0], state.JointVelocity(model.modules[m].joints[0]));
  for (std::size_t s = 0; s < sensors.ir.size(); ++s) {
    EXPECT_EQ(sensors.ir[s], state.ir_distance(model.modules[m].ir_sensors[s]));
  }
  EXPECT_LT(sensors.ir[2],
            model.ir_sensors[model.modules[m].ir_sensors[2]].range);  // the wall, left
  EXPECT_EQ(sensors.position, state.ModulePosition(m));
  EXPECT_TRUE(sensors.touching);
  EXPECT_NEAR(sensors.imu.orientation.norm(), 1.0, 1e-12);
}

TEST(SensorsTest, SightGivesDistanceAndBearingOnTheGround) {
  constexpr double kPi = std::numbers::pi;
  const GroundPose origin{Eigen::Vector2d(0, 0), 0.0};
  RangeBearing r = Sight(origin, Eigen::Vector2d(1, 1));
  EXPECT_NEAR(r.distance, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.bearing, kPi / 4, 1e-12);  // ahead and to the left
  const GroundPose north{Eigen::Vector2d(1, 0), kPi / 2};
  r = Sight(north, Eigen::Vector2d(2, 1));
  EXPECT_NEAR(r.distance, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.bearing, -kPi / 4, 1e-12);  // to the right of a robot facing +y
  // straight behind: +pi, never -pi
  r = Sight(origin, Eigen::Vector2d(-3, 0));
  EXPECT_EQ(r.bearing, kPi);
  EXPECT_NEAR(Sight({Eigen::Vector2d(0, 0), 3.0}, Eigen::Vector2d(-1, 0)).bearing, kPi - 3.0, 1e-12);
  EXPECT_NEAR(Sight({Eigen::Vector2d(0, 0), -3.0}, Eigen::Vector2d(-1, 0)).bearing, -kPi + 3.0,
              1e-12);
  // the zone's rim is inside
  const TargetZone zone{"a", Eigen::Vector2d(1, 0), 0.5};
  EXPECT_TRUE(InZone({Eigen::Vector2d(1.5, 0), 0}, zone));
  EXPECT_FALSE(InZone({Eigen::Vector2d(1.5001, 0), 0}, zone));
}

TEST(SensorsTest, GroundPoseFollowsThePlacement) {
  const Model scout = LoadModel("models/scout.urdf");
  State state({RobotPlacement::OnGround(scout, 0.3, -0.2, 2.0)}, SimOptions{});
  const GroundPose pose = ReadGroundPose(state, 0, 0);
  EXPECT_NEAR(pose.position.x(), 0.3, 1e-9);
  EXPECT_NEAR(pose.position.y(), -0.2, 1e-9);
  EXPECT_NEAR(pose.heading, 2.0, 1e-9);
}

}  // namespace
}  // namespace robot3d
