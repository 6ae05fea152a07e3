// Velocity-driven wheels (robot3d/actuation/wheels.h): found by geometry in the
// Scout, the Active Wheel and a plain wheeled URDF; straight-line speed against
// wheel radius x omega on flat ground, turning on the spot, the URDF limit.

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "robot3d/actuation/wheels.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/physics_engine.h"
#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

// a plain URDF (no robot3d extensions): a 0.2 x 0.12 m chassis on two 0.05 m wheels whose
// joint axes point along -y (so forward is a negative joint velocity) and a sphere caster;
// the chassis frame is turned by 90 degrees to show the robot frame is its own
std::string PlainCart() {
  const std::string inertia = "<inertia ixx='1e-4' iyy='1e-4' izz='1e-4'/>";
  std::string wheels;
  for (const char* side : {"left", "right"}) {
    const double y = std::string(side) == "left" ? 0.08 : -0.08;
    wheels += std::string("<link name='") + side + "'><inertial><mass value='0.1'/>" + inertia +
              "</inertial><collision><origin rpy='1.5707963 0 0'/><geometry><cylinder "
              "radius='0.05' length='0.02'/></geometry></collision></link><joint name='" +
              side + "_axle' type='continuous'><parent link='chassis'/><child link='" + side +
              "'/><origin xyz='0.05 " + std::to_string(y) +
              " 0'/><axis xyz='0 -1 0'/><limit effort='2' velocity='8'/></joint>";
  }
  return "<robot name='cart'><link name='chassis'><inertial><mass value='0.5'/>" + inertia +
         "</inertial><collision><geometry><box size='0.2 0.12 0.04'/></geometry></collision>"
         "<collision><origin xyz='-0.08 0 -0.03'/><geometry><sphere radius='0.02'/></geometry>"
         "</collision></link>" +
         wheels + "</robot>";
}

SimOptions Accurate() {
  SimOptions options;
  options.physics.ode.iterations = 20;
  return options;
}

// drives both sides for `seconds` and returns the ground pose at the end
GroundPose Drive(State& state, const WheelSet& wheels, double left, double right, double seconds) {
  const double dt = 0.005;
  for (long k = 0; k < std::lround(seconds / dt); ++k) {
    DriveWheels(state.actuators(), robot3d::RobotId{0}, wheels, left, right);
    state.Step(dt);
  }
  return state.sensors().Locate(robot3d::RobotId{0}, robot3d::ModuleId{wheels.module});
}

struct Case {
  const char* file;
  double radius;  // m, of the drive wheels
  int left, right;
};

class WheeledRobots : public ::testing::TestWithParam<Case> {};

TEST_P(WheeledRobots, StraightAtRadiusTimesOmegaAndTurnOnTheSpot) {
  const Case c = GetParam();
  const Model model = LoadModel(c.file);
  const WheelSet wheels = FindWheels(model);
  ASSERT_TRUE(wheels.steerable()) << wheels.Problem(c.file);
  int left = 0, right = 0;
  for (const Wheel& w : wheels.wheels) (w.side > 0 ? left : right) += 1;
  EXPECT_EQ(left, c.left);
  EXPECT_EQ(right, c.right);
  {
    State state({RobotPlacement::OnGround(model, 0, 0, 0.4)}, Accurate());
    const double omega = 5.0;
    const GroundPose settled = Drive(state, wheels, omega, omega, 0.5);
    const GroundPose end = Drive(state, wheels, omega, omega, 2.0);
    const Eigen::Vector2d moved = end.position - settled.position;
    const double speed = moved.norm() / 2.0, expected = c.radius * omega;
    std::printf("%s: %.4f m/s, r x omega %.4f m/s, heading %.4f rad\n", c.file, speed, expected,
                end.heading);
    EXPECT_NEAR(speed, expected, 0.05 * expected);
    // along the heading it was placed with, which it keeps within a few degrees
    EXPECT_NEAR(std::atan2(moved.y(), moved.x()), 0.4, 0.1);
    EXPECT_NEAR(end.heading, 0.4, 0.1);
  }
  {
    State state({RobotPlacement::OnGround(model, 0, 0, 0.0)}, Accurate());
    const GroundPose start =
        state.sensors().Locate(robot3d::RobotId{0}, robot3d::ModuleId{wheels.module});
    // left forward, right backward: clockwise seen from above (the heading decreases)
    const GroundPose quarter = Drive(state, wheels, 4.0, -4.0, 0.3);
    EXPECT_LT(quarter.heading, -0.2);
    const GroundPose end = Drive(state, wheels, 4.0, -4.0, 2.0);
    EXPECT_LT((end.position - start.position).norm(), 0.03) << "turning on the spot";
  }
}

INSTANTIATE_TEST_SUITE_P(Models, WheeledRobots,
                         ::testing::Values(Case{"models/scout.urdf", 0.035, 1, 1},
                                           Case{"models/activewheel.urdf", 0.03, 2, 2}));

TEST(Wheels, ARollersGripLineIsTheWheelsNotTheContactsOrder) {
  // a wheel of axle +y whose centre is 0.03 m above the contact at the origin
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 0.03);
  const Eigen::Vector3d point = Eigen::Vector3d::Zero(), up = Eigen::Vector3d::UnitZ();
  // the same line (either sign) for a grip direction
  auto along = [](const Eigen::Vector3d& grip, const Eigen::Vector3d& line) {
    return std::abs(std::abs(grip.dot(line.normalized())) - 1.0) < 1e-12 &&
           std::abs(grip.norm() - 1.0) < 1e-12;
  };
  ModelRollers omni{Eigen::Vector3d::UnitY(), 0.0, 0.05};
  EXPECT_TRUE(along(RollerGrip(omni, pose, point, up), Eigen::Vector3d::UnitX()));
  ModelRollers mecanum{Eigen::Vector3d::UnitY(), std::numbers::pi / 4, 0.05};
  const Eigen::Vector3d diagonal(1, 1, 0);
  EXPECT_TRUE(along(RollerGrip(mecanum, pose, point, up), diagonal));
  EXPECT_TRUE(along(RollerGrip(mecanum, pose, point, -up), diagonal));  // the normal's sign
  ModelRollers flipped{-Eigen::Vector3d::UnitY(), std::numbers::pi / 4, 0.05};
  EXPECT_TRUE(along(RollerGrip(flipped, pose, point, up), diagonal));  // the axle's sign
  ModelRollers opposite{Eigen::Vector3d::UnitY(), -std::numbers::pi / 4, 0.05};
  EXPECT_TRUE(along(RollerGrip(opposite, pose, point, up), Eigen::Vector3d(1, -1, 0)));
  // the wheel turned by 90 degrees about z turns its grip line with it
  Eigen::Isometry3d turned = pose;
  turned.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_TRUE(along(RollerGrip(mecanum, turned, point, up), Eigen::Vector3d(-1, 1, 0)));
  // an axle along the normal has no rolling direction
  ModelRollers upright{Eigen::Vector3d::UnitZ(), 0.3, 0.05};
  EXPECT_EQ(RollerGrip(upright, pose, point, up), Eigen::Vector3d::Zero());
}

// The Active Wheel's mecanum wheels (robot3d:rollers at +-45 degrees in an X) on every engine:
// wheel speeds w_i = (u + v tan a_i) / r move it at (u, v) in its frame without turning
class Mecanum : public ::testing::TestWithParam<std::string> {};

TEST_P(Mecanum, TheActiveWheelDrivesSidewaysAndDiagonallyKeepingItsHeading) {
  const Model model = LoadModel("models/activewheel.urdf");
  const double r = 0.03, w = 6.0;
  struct Motion {
    const char* name;
    double u, v;  // m/s in the module frame
  };
  for (const Motion& motion : {Motion{"forwards", r * w, 0.0}, Motion{"sideways", 0.0, r * w},
                               Motion{"diagonally", 0.5 * r * w, -0.5 * r * w}}) {
    SimOptions options = Accurate();
    options.physics.engine = GetParam();
    State state({RobotPlacement::OnGround(model, 0, 0, 0.3)}, options);
    auto drive = [&](double seconds) {
      for (long k = 0; k < std::lround(seconds / 0.005); ++k) {
        for (std::size_t j = 0; j < model.joints.size(); ++j) {
          const ModelJoint& joint = model.joints[j];
          if (joint.control == JointControl::kPosition) {
            state.actuators().SetJointTarget(RobotId{0}, JointId{static_cast<int>(j)}, 0.0);
            continue;
          }
          double tan_a = 0;
          for (const ModelGeom& g : model.collisions)
            if (g.rollers && g.link == joint.child_link) tan_a = std::tan(g.rollers->angle);
          state.actuators().SetJointVelocity(RobotId{0}, JointId{static_cast<int>(j)},
                                             (motion.u + motion.v * tan_a) / r);
        }
        state.Step(0.005);
      }
      return state.sensors().Locate(RobotId{0}, ModuleId{0});
    };
    const GroundPose a = drive(0.5), b = drive(2.0);
    // the velocity in the module frame it was placed with (heading 0.3)
    const Eigen::Vector2d moved =
        Eigen::Rotation2Dd(-0.3) * (b.position - a.position) / 2.0;
    const Eigen::Vector2d expected(motion.u, motion.v);
    std::printf("%s %s: (%.4f, %.4f) m/s, expected (%.4f, %.4f), heading %.4f rad\n",
                GetParam().c_str(), motion.name, moved.x(), moved.y(), expected.x(), expected.y(),
                b.heading);
    EXPECT_LT((moved - expected).norm(), 0.1 * expected.norm()) << motion.name;
    EXPECT_NEAR(b.heading, 0.3, 0.05) << motion.name;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryEngine, Mecanum, ::testing::ValuesIn(PhysicsEngineNames()));

TEST(Wheels, PlainUrdfWithAxesAlongMinusYDrivesForward) {
  const Model model = Compile(LoadUrdfString(PlainCart(), "cart.urdf"));
  const WheelSet wheels = FindWheels(model);
  ASSERT_EQ(wheels.wheels.size(), 2u);
  EXPECT_EQ(wheels.wheels[0].side, 1);
  EXPECT_EQ(wheels.wheels[1].side, -1);
  EXPECT_EQ(wheels.wheels[0].forward, -1.0);  // the axis is -y
  EXPECT_EQ(wheels.wheels[0].max_speed, 8.0);
  EXPECT_EQ(wheels.SpeedLimit(), 8.0);
  EXPECT_EQ(wheels.UnlimitedWheel(), -1);
  State state({RobotPlacement::OnGround(model, 0, 0, 0)}, Accurate());
  const GroundPose settled = Drive(state, wheels, 4.0, 4.0, 0.5);
  const GroundPose end = Drive(state, wheels, 4.0, 4.0, 2.0);
  EXPECT_NEAR((end.position.x() - settled.position.x()) / 2.0, 0.05 * 4.0, 0.05 * 0.2);
}

TEST(Wheels, TheUrdfVelocityLimitCapsTheSpeed) {
  const Model model = LoadModel("models/scout.urdf");  // wheel limit 10 rad/s
  const WheelSet wheels = FindWheels(model);
  State state({RobotPlacement::OnGround(model, 0, 0, 0)}, Accurate());
  const GroundPose settled = Drive(state, wheels, 50.0, 50.0, 0.5);
  const GroundPose end = Drive(state, wheels, 50.0, 50.0, 1.0);
  EXPECT_NEAR(end.position.x() - settled.position.x(), 0.035 * 10.0, 0.05 * 0.35);
}

TEST(Wheels, RobotsWithoutWheelsSayWhy) {
  const WheelSet none = FindWheels(LoadModel("morphologies/caterpillar.urdf"));
  EXPECT_FALSE(none.steerable());
  EXPECT_NE(none.Problem("c.urdf").find("no continuous joints"), std::string::npos);
  // one wheel only: it cannot steer
  std::string cart = PlainCart();
  const std::size_t right = cart.find("<link name='right'>");
  cart = cart.substr(0, right) + "</robot>";
  const WheelSet one = FindWheels(Compile(LoadUrdfString(cart, "one.urdf")));
  EXPECT_EQ(one.wheels.size(), 1u);
  EXPECT_NE(one.Problem("one.urdf").find("one side only (left)"), std::string::npos);
  // a wheel without a velocity limit: named, and left out of the speed limit
  WheelSet mixed = FindWheels(Compile(LoadUrdfString(PlainCart(), "cart.urdf")));
  mixed.wheels[1].max_speed = 0.0;
  EXPECT_EQ(mixed.UnlimitedWheel(), mixed.wheels[1].joint);
  EXPECT_EQ(mixed.SpeedLimit(), 8.0);
}

}  // namespace
}  // namespace robot3d
