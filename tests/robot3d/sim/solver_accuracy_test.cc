// What the default solver setting (QuickStep, 10 iterations, chosen for speed:
// docs/performance.md) costs in accuracy, measured against a converged solve
// (100 iterations). The bounds here are the ones docs/robot3d.md states.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

struct Gait {
  double dx = 0;        ///< centre-of-mass displacement along x after 20 s (m)
  double tracking = 0;  ///< RMS joint tracking error (rad)
};

Gait RunGait(const Model& model, int iterations) {
  SimOptions options;
  options.physics.ode.iterations = iterations;
  State state(model, options);
  const double x0 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  double squared = 0;
  long count = 0;
  for (int k = 0; k < 4000; ++k) {
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      state.actuators().SetJointTarget(
          robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
          TravellingSine(static_cast<int>(j), state.time(), 0.6, 0.5, std::numbers::pi / 2));
    }
    state.Step(0.005);
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      const double e =
          state.kinematics().JointPosition(robot3d::RobotId{0},
                                           robot3d::JointId{static_cast<int>(j)}) -
          state.actuators().target(robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)});
      squared += e * e;
      ++count;
    }
  }
  EXPECT_FALSE(state.diverged());
  return {state.kinematics().CenterOfMass(robot3d::RobotId{0}).x() - x0,
          std::sqrt(squared / count)};
}

TEST(SolverAccuracyTest, TenIterationsAgainstAConvergedSolveOnTheGaits) {
  const struct {
    const char* file;
    double displacement_tolerance;  // relative
  } cases[] = {{"morphologies/caterpillar.urdf", 0.15}, {"tests/robot3d/data/chain7.urdf", 0.40}};
  for (const auto& c : cases) {
    const Model model = LoadModel(c.file);
    const Gait fast = RunGait(model, 10), converged = RunGait(model, 100), mid = RunGait(model, 20);
    // same direction, shorter by at most the stated fraction; 20 iterations closer still
    EXPECT_GT(fast.dx * converged.dx, 0) << c.file;
    EXPECT_NEAR(fast.dx, converged.dx, c.displacement_tolerance * std::abs(converged.dx)) << c.file;
    EXPECT_LT(std::abs(mid.dx - converged.dx), std::abs(fast.dx - converged.dx)) << c.file;
    EXPECT_NEAR(fast.tracking, converged.tracking, 0.10 * converged.tracking) << c.file;
  }
}

// a box on a 25 degree slope with mu = 0.5 (friction angle 26.6 degrees) should stick
double SlopeCreep(int iterations) {
  const std::string urdf =
      "<robot name='box'><link name='box'><inertial><mass value='1'/>"
      "<inertia ixx='0.00167' iyy='0.00167' izz='0.00167'/></inertial>"
      "<collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision></link></robot>";
  const Model model = Compile(LoadUrdfString(urdf, "box.urdf"));
  SimOptions options;
  const double a = 25 * std::numbers::pi / 180;
  options.gravity = Eigen::Vector3d(9.81 * std::sin(a), 0, -9.81 * std::cos(a));
  options.arena.ground_friction = 0.5;
  options.physics.ode.iterations = iterations;
  State state(model, options);
  for (int k = 0; k < 100; ++k) state.Step(0.005);
  const double x0 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  for (int k = 0; k < 200; ++k) state.Step(0.005);  // 1 s
  return state.kinematics().CenterOfMass(robot3d::RobotId{0}).x() - x0;
}

TEST(SolverAccuracyTest, StickingOnASlopeCreepsAtTenIterationsOnly) {
  const double at10 = SlopeCreep(10), at20 = SlopeCreep(20), at100 = SlopeCreep(100);
  EXPECT_LT(std::abs(at10), 5e-3);  // millimetres per second
  EXPECT_LT(std::abs(at20), 1e-4);
  EXPECT_LT(std::abs(at100), 1e-4);
}

}  // namespace
}  // namespace robot3d
