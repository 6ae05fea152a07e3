// The module models hold the figures docs/models.md gives, and behave: the
// Scout drives on its wheels at wheel speed times radius, the Backbone's
// hinge stops at +-90 degrees.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

TEST(ModulesTest, FiguresMatchTheDocumentation) {
  const struct {
    const char* file;
    const char* type;
    double mass;
    std::size_t joints, ports, ir;
  } modules[] = {{"models/backbone.urdf", "backbone", 0.6, 1, 4, 4},
                 {"models/scout.urdf", "scout", 0.61, 3, 2, 2},
                 {"models/activewheel.urdf", "activewheel", 0.82, 5, 2, 12}};
  for (const auto& m : modules) {
    const Model model = LoadModel(m.file);
    ASSERT_EQ(model.modules.size(), 1u) << m.file;
    EXPECT_EQ(model.modules[0].type, m.type);
    EXPECT_NEAR(model.total_mass, m.mass, 1e-9) << m.file;
    EXPECT_EQ(model.joints.size(), m.joints) << m.file;
    EXPECT_EQ(model.modules[0].ports.size(), m.ports) << m.file;
    EXPECT_EQ(model.ir_sensors.size(), m.ir) << m.file;
  }
}

TEST(ModulesTest, ScoutDrivesAtWheelSpeedTimesRadius) {
  const Model model = LoadModel("models/scout.urdf");
  State state(model);
  const int left = model.FindJoint("wheel_left_joint"),
            right = model.FindJoint("wheel_right_joint");
  ASSERT_GE(left, 0);
  for (int k = 0; k < 100; ++k) state.Step(0.005);  // settle on wheels and caster
  const Eigen::Vector3d start = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  state.actuators().SetJointVelocity(robot3d::RobotId{0}, robot3d::JointId{left}, 4.0);
  state.actuators().SetJointVelocity(robot3d::RobotId{0}, robot3d::JointId{right}, 4.0);
  for (int k = 0; k < 100; ++k) state.Step(0.005);  // accelerate
  const Eigen::Vector3d mid = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  for (int k = 0; k < 400; ++k) state.Step(0.005);  // 2 s at speed
  const Eigen::Vector3d end = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  ASSERT_FALSE(state.diverged()) << state.divergence();
  // 4 rad/s on 0.035 m wheels: 0.14 m/s along the body axis
  const double speed = (end - mid).head<2>().norm() / 2.0;
  EXPECT_NEAR(speed, 4.0 * 0.035, 0.1 * 4.0 * 0.035);
  EXPECT_LT(std::abs(end.y() - start.y()), 0.3 * std::abs(end.x() - start.x()));  // mostly straight
  // opposite wheel speeds turn it on the spot
  State turning(model);
  for (int k = 0; k < 100; ++k) turning.Step(0.005);
  const Eigen::Vector3d before = turning.kinematics().CenterOfMass(robot3d::RobotId{0});
  turning.actuators().SetJointVelocity(robot3d::RobotId{0}, robot3d::JointId{left}, 4.0);
  turning.actuators().SetJointVelocity(robot3d::RobotId{0}, robot3d::JointId{right}, -4.0);
  for (int k = 0; k < 200; ++k) turning.Step(0.005);
  const Eigen::Quaterniond q =
      turning.sensors().Imu(robot3d::RobotId{0}, robot3d::ModuleId{0}).orientation;
  const double yaw =
      std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()));
  EXPECT_GT(std::abs(yaw), 0.3);
  EXPECT_LT((turning.kinematics().CenterOfMass(robot3d::RobotId{0}) - before).head<2>().norm(),
            0.05);
}

TEST(ModulesTest, BackboneHingeStopsAtNinetyDegrees) {
  const Model model = LoadModel("models/backbone.urdf");
  SimOptions options;
  options.spawn = Eigen::Vector3d(0, 0, 1);
  options.gravity = Eigen::Vector3d::Zero();  // floating: only the servo acts
  State state(model, options);
  state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, 2.5);
  for (int k = 0; k < 400; ++k) state.Step(0.005);
  // the servo aims at the limit, not past it
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 1.5708,
              0.01);
}

}  // namespace
}  // namespace robot3d
