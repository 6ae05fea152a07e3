// A travelling sine wave moves the caterpillar along its axis; the sign of the
// phase lag picks the direction (Gonzalez-Gomez & Boemo 2005: a negative phase
// difference reverses the motion; none at 0 degrees).

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

// centre-of-mass displacement after `seconds` of the sine gait
Eigen::Vector3d Displacement(const Model& model, double phase_lag_deg, double seconds) {
  State state(model);
  const Eigen::Vector3d start = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  const double lag = phase_lag_deg * std::numbers::pi / 180.0;
  const double dt = 0.005;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      state.actuators().SetJointTarget(
          robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
          TravellingSine(static_cast<int>(j), state.time(), 0.6, 0.5, lag));
    }
    state.Step(dt);
  }
  EXPECT_FALSE(state.diverged()) << state.divergence();
  return state.kinematics().CenterOfMass(robot3d::RobotId{0}) - start;
}

TEST(LocomotionTest, CaterpillarDirectionFollowsThePhaseLagSign) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  ASSERT_EQ(model.joints.size(), 5u);
  const Eigen::Vector3d plus = Displacement(model, 90, 10);
  const Eigen::Vector3d minus = Displacement(model, -90, 10);
  // the wave travels from m0 to m4 (+90) or back (-90): the organism goes the other way
  EXPECT_LT(plus.x(), -0.1) << plus.transpose();
  EXPECT_GT(minus.x(), 0.1) << minus.transpose();
  // along its axis, not sideways
  EXPECT_LT(std::abs(plus.y()), 0.2 * std::abs(plus.x()));
  EXPECT_LT(std::abs(minus.y()), 0.2 * std::abs(minus.x()));
}

TEST(LocomotionTest, CaterpillarHardlyMovesWithoutPhaseLag) {
  // every hinge in phase: the body flaps on the spot
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  const Eigen::Vector3d still = Displacement(model, 0, 10);
  const Eigen::Vector3d moving = Displacement(model, 90, 10);
  EXPECT_LT(still.head<2>().norm(), 0.3 * moving.head<2>().norm());
}

}  // namespace
}  // namespace robot3d
