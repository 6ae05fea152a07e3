// State: determinism (same seed, same trajectory bit for bit, also after
// Reset), the divergence guard, spawn placement.

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/control_loop.h"
#include "robot3d/sim/scene.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

// FNV-1a over the bytes of every joint angle and the COM after each step
std::uint64_t TrajectoryHash(const Model& model, State& state, int steps) {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](double value) {
    unsigned char bytes[sizeof(double)];
    std::memcpy(bytes, &value, sizeof(double));
    for (unsigned char b : bytes) hash = (hash ^ b) * 1099511628211ull;
  };
  for (int k = 0; k < steps; ++k) {
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      state.actuators().SetJointTarget(
          robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
          TravellingSine(static_cast<int>(j), state.time(), 0.6, 0.5, 1.57));
    }
    state.Step(0.005);
    for (std::size_t j = 0; j < model.joints.size(); ++j)
      mix(state.kinematics().JointPosition(robot3d::RobotId{0},
                                           robot3d::JointId{static_cast<int>(j)}));
    const Eigen::Vector3d com = state.kinematics().CenterOfMass(robot3d::RobotId{0});
    mix(com.x());
    mix(com.y());
    mix(com.z());
  }
  return hash;
}

TEST(StateTest, SameSeedGivesBitIdenticalTrajectories) {
  const Model model = LoadModel("morphologies/hexapod.urdf");
  SimOptions options;
  options.seed = 42;
  State a(model, options);
  const std::uint64_t first = TrajectoryHash(model, a, 600);
  State b(model, options);
  EXPECT_EQ(TrajectoryHash(model, b, 600), first);
  // Reset starts the same run again
  a.Reset();
  EXPECT_EQ(TrajectoryHash(model, a, 600), first);
}

TEST(StateTest, SpawnsLowestPointOneMillimetreAboveGround) {
  const Model model = LoadModel("morphologies/hexapod.urdf");
  State state(model);
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < model.collisions.size(); ++g) {
    const Eigen::Isometry3d pose = state.kinematics().CollisionGeomPose(
        robot3d::RobotId{0}, robot3d::GeomId{static_cast<int>(g)});
    const Eigen::Vector3d half = 0.5 * model.collisions[g].shape.size;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d c((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                              (corner & 4 ? 1 : -1) * half.z());
      lowest = std::min(lowest, (pose * c).z());
    }
  }
  EXPECT_NEAR(lowest, 0.001, 1e-12);
}

TEST(StateTest, SpawnOptionPlacesTheRootLink) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SimOptions options;
  options.spawn = Eigen::Vector3d(1, 2, 0.3);
  State state(model, options);
  const Eigen::Vector3d root =
      state.kinematics()
          .LinkPose(robot3d::RobotId{0}, robot3d::LinkId{model.FindLink("m0_front")})
          .translation();
  EXPECT_NEAR((root - Eigen::Vector3d(1, 2, 0.3)).norm(), 0.0, 1e-12);
}

TEST(StateTest, NonFiniteTargetIsDivergenceNotACrash) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  State state(model);
  for (int k = 0; k < 10; ++k) state.Step(0.005);
  state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{2},
                                   std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(state.diverged());
  EXPECT_NE(state.divergence().find("m2_hinge"), std::string::npos) << state.divergence();
  // stepping after divergence does nothing
  const double t = state.time();
  state.Step(0.005);
  EXPECT_EQ(state.time(), t);
  EXPECT_TRUE(state.kinematics().CenterOfMass(robot3d::RobotId{0}).allFinite());
}

TEST(StateTest, AControlTickIsItsPhysicsStepsAndStopsAtDivergence) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  const ControlTiming timing{0.004, 5};
  EXPECT_DOUBLE_EQ(timing.tick_s(), 0.02);
  EXPECT_EQ(timing.TicksIn(1.0), 50);
  EXPECT_EQ(timing.TicksIn(0.029), 1);  // rounded to whole ticks
  EXPECT_EQ(timing.TicksIn(0.0), 1);    // at least one
  State ticked(model), stepped(model);
  int observed = 0;
  for (int t = 0; t < 20; ++t) {
    ticked.actuators().SetJointTarget(RobotId{0}, JointId{0}, 0.5);
    StepTick(ticked, timing, [&](const State& s) { observed += &s == &ticked; });
    stepped.actuators().SetJointTarget(RobotId{0}, JointId{0}, 0.5);
    for (int k = 0; k < 5; ++k) stepped.Step(0.004);
  }
  EXPECT_EQ(observed, 100);
  EXPECT_EQ(ticked.steps(), 100);
  // the same steps as stepping by hand, bit for bit
  EXPECT_EQ(ticked.kinematics().CenterOfMass(RobotId{0}),
            stepped.kinematics().CenterOfMass(RobotId{0}));
  // once diverged a tick steps no more and observes nothing
  ticked.actuators().SetJointTarget(RobotId{0}, JointId{1}, std::nan(""));
  StepTick(ticked, timing, [&](const State&) { ++observed; });
  EXPECT_TRUE(ticked.diverged());
  EXPECT_EQ(observed, 100);
  EXPECT_EQ(ticked.steps(), 100);
}

TEST(StateTest, NonFiniteOptionsAreBadInput) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SimOptions options;
  options.gravity = Eigen::Vector3d(0, 0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(State(model, options), Error);
}

TEST(StateTest, BodyFlyingOffIsDivergence) {
  const Model model = LoadModel("models/backbone.urdf");
  SimOptions options;
  options.arena.ground = false;
  options.max_distance = 5.0;  // falls past 5 m after about 1 s
  State state(model, options);
  int steps = 0;
  while (!state.diverged() && steps < 1000) {
    state.Step(0.005);
    ++steps;
  }
  EXPECT_TRUE(state.diverged());
  EXPECT_NEAR(state.time(), std::sqrt(2 * 5.0 / 9.81), 0.02);
  EXPECT_NE(state.divergence().find("left the limits"), std::string::npos) << state.divergence();
}

TEST(StateTest, ModulePositionsAndCentreOfMass) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  State state(model);
  // modules 0.1 m apart along -x, all at the same height
  for (int m = 1; m < 5; ++m) {
    const Eigen::Vector3d d =
        state.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{m}) -
        state.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{m - 1});
    EXPECT_NEAR(d.x(), -0.1, 1e-12);
    EXPECT_NEAR(d.y(), 0.0, 1e-12);
    EXPECT_NEAR(d.z(), 0.0, 1e-12);
  }
  EXPECT_NEAR(state.kinematics().CenterOfMass(robot3d::RobotId{0}).x(),
              state.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{2}).x() -
                  0.026 + 0.026,
              0.03);
  EXPECT_NEAR(state.kinematics().CenterOfMass(robot3d::RobotId{0}).z(), 0.051, 1e-12);
}

TEST(StateTest, SceneListsEveryGeomWithItsWorldPoseAndModule) {
  const Model model = LoadModel("morphologies/hexapod.urdf");
  SimOptions options;
  options.arena = LoadArenaFile("models/arenas/boxes.arena");
  State state(model, options);
  for (int k = 0; k < 200; ++k) state.Step(0.005);
  std::vector<SceneGeom> geoms;
  ListGeoms(state, GeomSet::kCollision, geoms);
  ASSERT_EQ(geoms.size(), model.collisions.size());
  for (std::size_t g = 0; g < geoms.size(); ++g) {
    const SceneGeom& s = geoms[g];
    EXPECT_TRUE(s.pose.isApprox(state.kinematics().CollisionGeomPose(
        robot3d::RobotId{0}, robot3d::GeomId{static_cast<int>(g)})));
    ASSERT_GE(s.module, 0);
    EXPECT_EQ(*s.module_type, "backbone");
    EXPECT_EQ(model.links[s.link].module, s.module);
    // boxes rest on the ground, none sinks into it by more than a millimetre
    ASSERT_EQ(s.type, ShapeType::kBox);
    const Eigen::Vector3d half = 0.5 * s.size;
    const double lowest = s.pose.translation().z() - (s.pose.linear().row(2).cwiseAbs() * half)(0);
    EXPECT_GT(lowest, -1e-3) << "geom " << g;
  }
  // visuals: one per link in the Backbone models
  EXPECT_EQ(ListGeoms(state).size(), model.visuals.size());
  EXPECT_EQ(SceneArena(state).boxes.size(), 8u);
}

}  // namespace
}  // namespace robot3d
