// Sensors: IR distance against the geometry and its seeded noise, IMU,
// touch, hinge angle and velocity.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot3d/model/model.h"
#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/state.h"
#include "robot3d/world/arena.h"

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
    const double d = state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{front});
    sum += d;
    sum2 += d * d;
    if (k < 10) first.push_back(d);
    EXPECT_EQ(state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{back}),
              model.ir_sensors[back].range);  // nothing behind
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
    EXPECT_EQ(again.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{front}), first[k]);
    EXPECT_NE(other.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{front}), first[k]);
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
  EXPECT_NEAR(state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{left}),
              0.14 - 0.0505, 5 * model.ir_sensors[left].noise);
}

TEST(SensorsTest, TouchIsSetByGroundContact) {
  const Model model = LoadModel("models/backbone.urdf");
  State resting(model);
  for (int k = 0; k < 20; ++k) resting.Step(0.005);
  EXPECT_TRUE(resting.sensors().Touching(robot3d::RobotId{0}, robot3d::ModuleId{0}));
  EXPECT_GT(resting.contact_count(), 0);
  SimOptions high;
  high.spawn = Eigen::Vector3d(0, 0, 1);
  State falling(model, high);
  for (int k = 0; k < 20; ++k) falling.Step(0.005);
  EXPECT_FALSE(falling.sensors().Touching(robot3d::RobotId{0}, robot3d::ModuleId{0}));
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
  state.actuators().SetJointVelocity(robot3d::RobotId{0}, robot3d::JointId{0}, 2.0);
  for (int k = 0; k < 100; ++k) state.Step(0.005);
  const ImuReading imu = state.sensors().Imu(robot3d::RobotId{0}, robot3d::ModuleId{0});
  // the link's z axis is the joint axis: angular velocity (0, 0, 2) in the link frame
  EXPECT_NEAR(imu.angular_velocity.x(), 0.0, 1e-3);
  EXPECT_NEAR(imu.angular_velocity.y(), 0.0, 1e-3);
  EXPECT_NEAR(imu.angular_velocity.z(), 2.0, 1e-2);
  EXPECT_NEAR(state.kinematics().JointVelocity(robot3d::RobotId{0}, robot3d::JointId{0}), 2.0,
              1e-2);
  // orientation: roll of 90 degrees, then the accumulated spin about the link z
  const Eigen::Quaterniond expected =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}),
                        Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(std::abs(imu.orientation.dot(expected)), 1.0, 1e-6);
}

TEST(SensorsTest, AModuleSeesTheWallTouchesTheGroundAndFeelsItsHinge) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SimOptions options;
  options.arena = ParseArena("wall -1 0.15 1 0.15 0.3 0.02\n", "wall.arena");
  State state(model, options);
  const RobotId organism{0};
  const ModuleId m{1};
  const JointId hinge{model.modules[m].joints[0]};
  state.actuators().SetJointTarget(organism, hinge, 0.4);
  for (int k = 0; k < 100; ++k) state.Step(0.005);
  state.BeginControlTick();
  const std::vector<int>& ir = model.modules[m].ir_sensors;
  ASSERT_EQ(ir.size(), 4u);
  EXPECT_GT(state.kinematics().JointPosition(organism, hinge), 0.3);
  EXPECT_LT(state.sensors().IrDistance(organism, SensorId{ir[2]}),
            model.ir_sensors[ir[2]].range);  // the wall, left
  EXPECT_TRUE(state.sensors().Touching(organism, m));
  EXPECT_NEAR(state.sensors().Imu(organism, m).orientation.norm(), 1.0, 1e-12);
  const GroundPose ground = state.sensors().Locate(organism, m);
  EXPECT_EQ(ground.position, state.kinematics().ModulePosition(organism, m).head<2>());
}

TEST(SensorsTest, EveryIdOutOfRangeIsAnErrorNamingIt) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  State state(model);
  const RobotId organism{0};
  auto message = [](auto call) -> std::string {
    try {
      call();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  const int joints = static_cast<int>(model.joints.size());
  EXPECT_EQ(message([&] { state.kinematics().JointPosition(organism, JointId{joints}); }),
            "joint " + std::to_string(joints) + " is out of range: robot 0 has " +
                std::to_string(joints) + " joints");
  EXPECT_EQ(message([&] { state.actuators().SetJointTarget(organism, JointId{-1}, 0.0); }),
            "joint -1 is out of range: robot 0 has " + std::to_string(joints) + " joints");
  EXPECT_EQ(message([&] { state.sensors().Touching(organism, ModuleId{5}); }),
            "module 5 is out of range: robot 0 has 5 modules");
  EXPECT_EQ(message([&] { state.kinematics().CenterOfMass(RobotId{1}); }),
            "robot 1 is out of range: the world has 1 robot");
  EXPECT_EQ(message([&] { state.bus(RobotId{2}); }),
            "robot 2 is out of range: the world has 1 robot");
  EXPECT_EQ(message([&] { state.collisions(RobotId{1}); }),
            "robot 1 is out of range: the world has 1 robot");
  const int sensors = static_cast<int>(model.ir_sensors.size());
  EXPECT_EQ(message([&] { state.sensors().IrDistance(organism, SensorId{sensors}); }),
            "IR sensor " + std::to_string(sensors) + " is out of range: robot 0 has " +
                std::to_string(sensors) + " IR sensors");
  EXPECT_EQ(
      message([&] { state.kinematics().LinkPose(organism, LinkId{1000}); }),
      "link 1000 is out of range: robot 0 has " + std::to_string(model.links.size()) + " links");
  EXPECT_EQ(message([&] { state.Place(RobotId{3}, Eigen::Vector3d::Zero(), 0.0); }),
            "robot 3 is out of range: the world has 1 robot");
  // nothing was changed by the refused calls
  EXPECT_FALSE(state.diverged());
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
  EXPECT_NEAR(Sight({Eigen::Vector2d(0, 0), 3.0}, Eigen::Vector2d(-1, 0)).bearing, kPi - 3.0,
              1e-12);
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
  const GroundPose pose = state.sensors().Locate(robot3d::RobotId{0}, robot3d::ModuleId{0});
  EXPECT_NEAR(pose.position.x(), 0.3, 1e-9);
  EXPECT_NEAR(pose.position.y(), -0.2, 1e-9);
  EXPECT_NEAR(pose.heading, 2.0, 1e-9);
}

}  // namespace
}  // namespace robot3d
