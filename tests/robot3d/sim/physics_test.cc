// Physics against analytic references: pendulum period, free fall, a box
// resting on the ground, sliding vs sticking against the friction coefficient.

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"
#include "tests/common/test_robots.h"

namespace robot3d {
namespace {

constexpr double kG = 9.81;

// steps until `until` seconds; a diverged state stops time, so count steps
void RunUntil(State& state, double until, double dt) {
  const auto steps = static_cast<long>(std::llround((until - state.time()) / dt));
  for (long k = 0; k < steps; ++k) state.Step(dt);
  ASSERT_FALSE(state.diverged()) << state.divergence();
}

using test::BoxUrdf;
using test::PendulumUrdf;

TEST(PhysicsTest, PendulumPeriodMatchesAnalytic) {
  const double length = 0.5, theta0 = 0.1;
  const Model model = Compile(LoadUrdfString(PendulumUrdf(length, theta0), "pendulum.urdf"));
  SimOptions options;
  options.arena.ground = false;
  State state(model, options);
  // the bob starts at -theta0 about +y, so the joint angle swings about +theta0:
  // time the upward crossings of +theta0
  const std::vector<double> crossings = test::UpwardCrossings(state, theta0, 0.005, 2000);
  ASSERT_GE(crossings.size(), 5u);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double analytic = test::PendulumPeriod(length, theta0, kG);
  EXPECT_NEAR(period, analytic, 1e-4 * analytic);
}

TEST(PhysicsTest, FreeFallMatchesAnalytic) {
  const Model model = Compile(LoadUrdfString(BoxUrdf(1.0, 0.1), "box.urdf"));
  SimOptions options;
  options.spawn = Eigen::Vector3d(0, 0, 10);
  State state(model, options);
  const double dt = 0.005;
  for (int n = 1; n <= 200; ++n) {
    state.Step(dt);
    const double t = state.time();
    const double z = state.kinematics().CenterOfMass(robot3d::RobotId{0}).z();
    // semi-implicit Euler: v_n = -g n dt, z_n = z0 - g dt^2 n (n + 1) / 2
    EXPECT_NEAR(z, 10.0 - kG * dt * dt * n * (n + 1) / 2.0, 1e-9);
    // and within the first-order bound of the continuous solution
    EXPECT_NEAR(z, 10.0 - 0.5 * kG * t * t, 0.5 * kG * dt * t + 1e-9);
  }
}

TEST(PhysicsTest, BoxRestsWithoutSinkingOrDrifting) {
  const Model model = Compile(LoadUrdfString(BoxUrdf(0.5, 0.1), "box.urdf"));
  State state(model);
  const Eigen::Vector3d start = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  EXPECT_NEAR(start.z(), 0.051, 1e-12);  // lowest point 1 mm above the ground
  double lowest = start.z(), highest = start.z();
  for (int k = 0; k < 2000; ++k) {
    state.Step(0.005);
    lowest = std::min(lowest, state.kinematics().CenterOfMass(robot3d::RobotId{0}).z());
    highest = std::max(highest, state.kinematics().CenterOfMass(robot3d::RobotId{0}).z());
  }
  const Eigen::Vector3d end = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  EXPECT_FALSE(state.diverged());
  EXPECT_LT((end.head<2>() - start.head<2>()).norm(), 1e-3);
  EXPECT_GT(end.z(), 0.05 - 1e-3);  // sinks less than 1 mm
  EXPECT_LT(end.z(), 0.05 + 1e-3);
  EXPECT_GT(lowest, 0.05 - 1e-3);
  EXPECT_LT(highest, 0.051 + 1e-6);  // never bounces up
}

// a slope of angle alpha is gravity tilted by alpha: the box sticks when
// tan(alpha) < mu and otherwise slides with a = g (sin(alpha) - mu cos(alpha))
double SlideAcceleration(double alpha_deg, double mu) {
  const Model model = Compile(LoadUrdfString(BoxUrdf(1.0, 0.1), "box.urdf"));
  SimOptions options;
  const double alpha = alpha_deg * std::numbers::pi / 180.0;
  options.gravity = Eigen::Vector3d(kG * std::sin(alpha), 0, -kG * std::cos(alpha));
  options.arena.ground_friction = mu;
  State state(model, options);
  const double dt = 0.005;
  RunUntil(state, 0.5, dt);  // settle onto the slope
  const double x0 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x(), t0 = state.time();
  RunUntil(state, 1.5, dt);
  const double x1 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  RunUntil(state, 2.5, dt);
  const double x2 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  EXPECT_NEAR(state.time() - t0, 2.0, 1e-9);
  // second difference over two 1 s intervals: x2 - 2 x1 + x0 = a (1 s)^2
  return x2 - 2 * x1 + x0;
}

TEST(PhysicsTest, BoxSticksBelowTheFrictionAngle) {
  const double mu = 0.5;  // friction angle 26.6 degrees
  for (double alpha : {10.0, 20.0, 25.0}) {
    const Model model = Compile(LoadUrdfString(BoxUrdf(1.0, 0.1), "box.urdf"));
    SimOptions options;
    const double a = alpha * std::numbers::pi / 180.0;
    options.gravity = Eigen::Vector3d(kG * std::sin(a), 0, -kG * std::cos(a));
    options.arena.ground_friction = mu;
    options.physics.ode.iterations = 20;  // at 10 the box creeps by millimetres (accuracy test)
    State state(model, options);
    RunUntil(state, 0.5, 0.005);
    const double x0 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
    RunUntil(state, 5.0, 0.005);
    EXPECT_LT(std::abs(state.kinematics().CenterOfMass(robot3d::RobotId{0}).x() - x0), 1e-3)
        << alpha << " degrees";
  }
}

TEST(PhysicsTest, BoxSlidesAboveTheFrictionAngleWithAnalyticAcceleration) {
  const double mu = 0.5;
  for (double alpha : {30.0, 40.0}) {
    const double a = alpha * std::numbers::pi / 180.0;
    const double analytic = kG * (std::sin(a) - mu * std::cos(a));
    EXPECT_NEAR(SlideAcceleration(alpha, mu), analytic, 0.03 * analytic) << alpha << " degrees";
  }
}

TEST(PhysicsTest, HingeAngleFollowsTheUrdfSign) {
  // an arm along +x on a hinge with axis -y: as it falls, the child turns by a
  // negative angle about -y (a positive one about +y lowers +x), the URDF sign
  const std::string urdf =
      "<robot name='arm'><link name='world'/><link name='arm'><inertial><origin xyz='0.5 0 0'/>"
      "<mass value='1'/><inertia ixx='1e-3' iyy='0.0833' izz='0.0833'/></inertial></link>"
      "<joint name='pivot' type='continuous'><parent link='world'/><child link='arm'/>"
      "<origin xyz='0 0 2'/><axis xyz='0 -1 0'/></joint></robot>";
  const Model model = Compile(LoadUrdfString(urdf, "arm.urdf"));
  SimOptions options;
  options.arena.ground = false;
  State state(model, options);
  for (int i = 0; i < 40; ++i) state.Step(0.005);
  EXPECT_LT(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), -0.05);
  EXPECT_LT(state.kinematics().JointVelocity(robot3d::RobotId{0}, robot3d::JointId{0}), 0.0);
  const Eigen::Vector3d tip =
      state.kinematics().LinkPose(robot3d::RobotId{0}, robot3d::LinkId{model.FindLink("arm")}) *
      Eigen::Vector3d(0.5, 0, 0);
  // the hinge constraint holds to a fraction of a millimetre (ERP 0.2)
  EXPECT_NEAR(tip.z(),
              2.0 + 0.5 * std::sin(state.kinematics().JointPosition(robot3d::RobotId{0},
                                                                    robot3d::JointId{0})),
              2e-4);
}

TEST(PhysicsTest, PrismaticPositionFollowsTheUrdfSign) {
  const std::string urdf =
      "<robot name='slider'><link name='world'/><link name='block'><inertial><mass value='1'/>"
      "<inertia ixx='1e-3' iyy='1e-3' izz='1e-3'/></inertial></link>"
      "<joint name='rail' type='prismatic'><parent link='world'/><child link='block'/>"
      "<origin xyz='0 0 2'/><axis xyz='0 0 -1'/><limit lower='-1' upper='1' effort='100' "
      "velocity='1'/>"
      "</joint></robot>";
  const Model model = Compile(LoadUrdfString(urdf, "slider.urdf"));
  SimOptions options;
  options.arena.ground = false;
  State state(model, options);
  for (int i = 0; i < 60; ++i) state.Step(0.005);
  // gravity pulls along the axis (0 0 -1): the position grows as g t^2 / 2
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}),
              0.5 * kG * 0.3 * 0.3, 0.01);
  EXPECT_NEAR(state.kinematics().CenterOfMass(robot3d::RobotId{0}).z(),
              2.0 - state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}),
              1e-6);
}

TEST(PhysicsTest, ServoTracksItsTargetWithinTheVelocityLimit) {
  const std::string urdf =
      "<robot name='arm'><link name='world'/><link name='arm'><inertial><origin xyz='0.1 0 0'/>"
      "<mass value='0.2'/><inertia ixx='1e-4' iyy='7e-4' izz='7e-4'/></inertial></link>"
      "<joint name='pivot' type='revolute'><parent link='world'/><child link='arm'/>"
      "<origin xyz='0 0 1'/><axis xyz='0 0 1'/><limit lower='-1.5' upper='1.5' effort='5' "
      "velocity='2'/>"
      "</joint></robot>";
  const Model model = Compile(LoadUrdfString(urdf, "arm.urdf"));
  State state(model);
  state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, 1.0);
  double fastest = 0;
  for (int i = 0; i < 400; ++i) {
    state.Step(0.005);
    fastest = std::max(fastest, std::abs(state.kinematics().JointVelocity(robot3d::RobotId{0},
                                                                          robot3d::JointId{0})));
  }
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 1.0,
              1e-3);
  EXPECT_LT(fastest, 2.0 * 1.01);  // the motor constraint is met to QuickStep accuracy
  EXPECT_GT(fastest, 1.9);         // saturated at the URDF velocity limit on the way
  // past the upper limit the stop holds the hinge
  state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, 3.0);
  for (int i = 0; i < 400; ++i) state.Step(0.005);
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 1.5,
              0.02);
}

TEST(PhysicsTest, PassiveJointFrictionHoldsBelowItsTorque) {
  // an arm whose gravity torque (0.2 kg * g * 0.1 m = 0.196 N m) is below the
  // URDF friction of 0.3 N m stays put; with friction 0.1 N m it falls
  for (double friction : {0.3, 0.1}) {
    const std::string urdf =
        "<robot name='arm'><link name='world'/><link name='arm'><inertial><origin xyz='0.1 0 0'/>"
        "<mass value='0.2'/><inertia ixx='1e-4' iyy='7e-4' izz='7e-4'/></inertial></link>"
        "<joint name='pivot' type='continuous'><parent link='world'/><child link='arm'/>"
        "<origin xyz='0 0 1'/><axis xyz='0 1 0'/><dynamics friction='" +
        std::to_string(friction) + "'/></joint></robot>";
    const Model model = Compile(LoadUrdfString(urdf, "arm.urdf"));
    SimOptions options;
    options.physics.ode.iterations =
        100;  // joint friction converges slowly in QuickStep (see accuracy test)
    State state(model, options);
    for (int i = 0; i < 200; ++i) state.Step(0.005);
    if (friction > 0.2) {
      EXPECT_LT(
          std::abs(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0})),
          1e-3);
    } else {
      EXPECT_GT(
          std::abs(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0})),
          0.3);
    }
  }
}

}  // namespace
}  // namespace robot3d
