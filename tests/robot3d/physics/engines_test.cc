// The physics references on every engine of the build (docs/robot3d.md, "Engines"): a
// pendulum's period against the analytic value, a box at rest stays at rest, a wheeled robot's
// straight-line speed against r x omega, a block sliding to rest against mu g, a caterpillar's
// travelling sine moving it against the wave; and the world model above the engine (touch,
// collision events, IR rays, the divergence guard) answering alike on each.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "robot3d/actuation/servo.h"
#include "robot3d/actuation/wheels.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/mjcf_writer.h"
#ifdef ROBOT3D_HAS_MUJOCO
#include "robot3d/physics/mujoco/mujoco_engine.h"
#endif
#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/state.h"
#include "tests/common/test_robots.h"

namespace robot3d {
namespace {

constexpr double kG = 9.81;

using test::BoxUrdf;
using test::PendulumUrdf;

class Engines : public ::testing::TestWithParam<std::string> {
 protected:
  SimOptions Options() const {
    SimOptions options;
    options.physics.engine = GetParam();
    options.physics.ode.iterations = 20;
    return options;
  }
};

TEST_P(Engines, PendulumPeriodMatchesAnalytic) {
  // a 1 kg bob (I = 1e-3 about its centre) 0.5 m below a hinge, displaced by 0.1 rad
  const double length = 0.5, theta0 = 0.1;
  const Model model = Compile(LoadUrdfString(PendulumUrdf(length, theta0), "pendulum.urdf"));
  SimOptions options = Options();
  options.arena.ground = false;
  State state(model, options);
  const std::vector<double> crossings = test::UpwardCrossings(state, theta0, 0.005, 2000);
  ASSERT_GE(crossings.size(), 5u) << state.divergence();
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double analytic = test::PendulumPeriod(length, theta0, kG);
  EXPECT_NEAR(period, analytic, 1e-3 * analytic) << GetParam();
}

TEST_P(Engines, BoxAtRestStaysAtRest) {
  const Model model = Compile(LoadUrdfString(BoxUrdf(0.5, 0.1), "box.urdf"));
  State state(model, Options());
  const Eigen::Vector3d start = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  for (int k = 0; k < 2000; ++k) state.Step(0.005);
  ASSERT_FALSE(state.diverged()) << state.divergence();
  const Eigen::Vector3d end = state.kinematics().CenterOfMass(robot3d::RobotId{0});
  EXPECT_LT((end.head<2>() - start.head<2>()).norm(), 1e-3);
  EXPECT_NEAR(end.z(), 0.05, 2e-3);  // on the ground, sunk by at most the contacts' softness
}

// The contact model in physical terms (ContactOptions): each contact point a spring-damper of
// time constant tau and damping ratio zeta per unit of the pair's effective mass, so a ball
// resting on one point sinks by g (tau zeta)^2 and a box on four points by a quarter of it
TEST_P(Engines, ContactSoftnessSinksARestingBodyByGTimesTauZetaSquaredPerPoint) {
  const std::string ball =
      "<robot name='ball'><link name='ball'><inertial><mass value='MASS'/><inertia ixx='4e-5' "
      "iyy='4e-5' izz='4e-5'/></inertial><collision><geometry><sphere radius='0.05'/>"
      "</geometry></collision></link></robot>";
  for (const double tau : {0.01, 0.02}) {
    for (const double mass : {0.2, 2.0}) {  // the same sink for any mass
      for (const bool box : {false, true}) {
        std::string urdf = ball;
        urdf.replace(urdf.find("MASS"), 4, std::to_string(mass));
        const Model model = Compile(
            LoadUrdfString(box ? BoxUrdf(mass, 0.1) : urdf, box ? "box.urdf" : "ball.urdf"));
        SimOptions options = Options();
        options.physics.contact.time_constant_s = tau;
        options.physics.contact.damping_ratio = 1.0;
        State state(model, options);
        for (int k = 0; k < 3000; ++k) state.Step(0.001);
        ASSERT_FALSE(state.diverged()) << state.divergence();
        const double sink = 0.05 - state.kinematics().CenterOfMass(RobotId{0}).z();
        const double analytic = kG * tau * tau / (box ? 4 : 1);
        EXPECT_NEAR(sink, analytic, 0.05 * analytic)
            << GetParam() << " tau " << tau << " m " << mass << (box ? " box" : " ball");
      }
    }
  }
}

// A ball dropped from h rebounds to e^2 h for a coefficient of restitution e
TEST_P(Engines, RestitutionReboundsToESquaredTimesTheDropHeight) {
  const std::string ball =
      "<robot name='ball'><link name='ball'><inertial><mass value='0.1'/><inertia ixx='4e-5' "
      "iyy='4e-5' izz='4e-5'/></inertial><collision><geometry><sphere radius='0.03'/>"
      "</geometry></collision></link></robot>";
  const Model model = Compile(LoadUrdfString(ball, "ball.urdf"));
  for (const double e : {0.5, 0.8}) {
    SimOptions options = Options();
    options.physics.contact.bounce = e;
    const double h = 0.2;
    options.spawn = Eigen::Vector3d(0, 0, 0.03 + h);
    State state(model, options);
    double apex = 0, previous = h;
    bool bounced = false;
    for (int k = 0; k < 8000; ++k) {
      state.Step(0.00025);
      const double z = state.kinematics().CenterOfMass(RobotId{0}).z() - 0.03;
      if (!bounced && z > previous && z < 0.02) bounced = true;  // on the way up again
      if (bounced) {
        if (z < previous) break;  // past the first apex
        apex = z;
      }
      previous = z;
    }
    ASSERT_FALSE(state.diverged()) << state.divergence();
    EXPECT_NEAR(apex, e * e * h, 0.1 * e * e * h) << GetParam() << " e " << e;
  }
}

// a slope of angle alpha is gravity tilted by alpha: the box slides with
// a = g (sin(alpha) - mu cos(alpha)), and sticks when tan(alpha) < mu
double SlideAcceleration(const std::string& engine, double alpha_deg, double mu) {
  const Model model = Compile(LoadUrdfString(BoxUrdf(1.0, 0.1), "box.urdf"));
  SimOptions options;
  options.physics.engine = engine;
  options.physics.ode.iterations = 20;
  const double alpha = alpha_deg * std::numbers::pi / 180.0;
  options.gravity = Eigen::Vector3d(kG * std::sin(alpha), 0, -kG * std::cos(alpha));
  options.arena.ground_friction = mu;
  State state(model, options);
  const double dt = 0.005;
  const auto run = [&](double until) {
    while (state.time() < until - 1e-9 && !state.diverged()) state.Step(dt);
  };
  run(0.5);
  const double x0 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  run(1.5);
  const double x1 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  run(2.5);
  const double x2 = state.kinematics().CenterOfMass(robot3d::RobotId{0}).x();
  EXPECT_FALSE(state.diverged()) << state.divergence();
  return x2 - 2 * x1 + x0;  // a (1 s)^2
}

TEST_P(Engines, BlockSlidesAtGTimesSinMinusMuCos) {
  const double mu = 0.5;
  for (double alpha : {30.0, 40.0}) {
    const double a = alpha * std::numbers::pi / 180.0;
    const double analytic = kG * (std::sin(a) - mu * std::cos(a));
    EXPECT_NEAR(SlideAcceleration(GetParam(), alpha, mu), analytic, 0.03 * analytic)
        << GetParam() << ", " << alpha << " degrees";
  }
  // below the friction angle (26.6 degrees) it sticks
  EXPECT_NEAR(SlideAcceleration(GetParam(), 20.0, mu), 0.0, 0.01) << GetParam();
}

TEST_P(Engines, WheeledRobotDrivesAtRadiusTimesOmega) {
  for (const auto& [file, radius] :
       {std::pair<const char*, double>{"models/scout.urdf", 0.0},
        std::pair<const char*, double>{"models/activewheel.urdf", 0.0}}) {
    const Model model = LoadModel(file);
    const WheelSet wheels = FindWheels(model);
    ASSERT_TRUE(wheels.steerable()) << file;
    // the wheel radius from the model: the wheel's cylinder
    double r = radius;
    for (const ModelGeom& g : model.collisions) {
      if (g.shape.type == ShapeType::kCylinder &&
          model.bodies[static_cast<std::size_t>(g.body)].links.front() ==
              model.joints[static_cast<std::size_t>(wheels.wheels[0].joint)].child_link)
        r = g.shape.size.x();
    }
    ASSERT_GT(r, 0) << file;
    State state({RobotPlacement::OnGround(model, 0, 0, 0.0)}, Options());
    const double omega = 5.0, dt = 0.005;
    const auto drive = [&](double seconds) {
      for (long k = 0; k < std::lround(seconds / dt); ++k) {
        DriveWheels(state.actuators(), robot3d::RobotId{0}, wheels, omega, omega);
        state.Step(dt);
      }
      return state.sensors().Locate(robot3d::RobotId{0}, robot3d::ModuleId{wheels.module});
    };
    const GroundPose settled = drive(0.5);
    const GroundPose end = drive(2.0);
    ASSERT_FALSE(state.diverged()) << state.divergence();
    const double speed = (end.position - settled.position).norm() / 2.0;
    EXPECT_NEAR(speed, r * omega, 0.05 * r * omega) << GetParam() << ", " << file;
    EXPECT_LT(std::abs(std::remainder(end.heading - settled.heading, 2 * std::numbers::pi)), 0.05)
        << GetParam() << ", " << file;
  }
}

TEST_P(Engines, CaterpillarMovesAgainstItsTravellingWave) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  for (const double lag_deg : {90.0, -90.0}) {
    State state(model, Options());
    const Eigen::Vector3d start = state.kinematics().CenterOfMass(robot3d::RobotId{0});
    const double lag = lag_deg * std::numbers::pi / 180.0, dt = 0.005;
    for (int k = 0; k < 2000; ++k) {
      for (std::size_t j = 0; j < model.joints.size(); ++j) {
        state.actuators().SetJointTarget(
            robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
            TravellingSine(static_cast<int>(j), state.time(), 0.6, 0.5, lag));
      }
      state.Step(dt);
    }
    ASSERT_FALSE(state.diverged()) << state.divergence();
    const Eigen::Vector3d moved = state.kinematics().CenterOfMass(robot3d::RobotId{0}) - start;
    // the wave runs from m0 to m4 at +90 degrees: the organism goes the other way, along its axis
    EXPECT_GT(-std::copysign(1.0, lag_deg) * moved.x(), 0.1) << GetParam() << " " << lag_deg;
    EXPECT_LT(std::abs(moved.y()), 0.2 * std::abs(moved.x())) << GetParam() << " " << lag_deg;
  }
}

TEST_P(Engines, ServoTracksItsTargetWithinTheVelocityLimit) {
  const Model model = Compile(LoadUrdfString(test::ArmUrdf(), "arm.urdf"));
  SimOptions options = Options();
  options.arena.ground = false;
  State state(model, options);
  double fastest = 0;
  for (int k = 0; k < 400; ++k) {
    state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, 1.0);
    state.Step(0.005);
    fastest = std::max(fastest, std::abs(state.kinematics().JointVelocity(robot3d::RobotId{0},
                                                                          robot3d::JointId{0})));
  }
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 1.0, 0.01)
      << GetParam();
  EXPECT_LT(fastest, 2.0 * 1.02) << GetParam();  // the URDF velocity limit
  EXPECT_GT(fastest, 2.0 * 0.9) << GetParam();   // reached while far from the target
}

TEST_P(Engines, TouchAndCollisionsAboveTheEngine) {
  // a box on the ground touches it (touch, no collision event); pushed into a wall by tilted
  // gravity it collides once and rests against it
  const Model model = Compile(LoadUrdfString(BoxUrdf(1.0, 0.1), "box.urdf"));
  SimOptions options = Options();
  options.arena.boxes.push_back(
      ArenaBox{"wall", Eigen::Vector3d(0.5, 0, 0.25), Eigen::Vector3d(0.1, 2, 0.5), 0.0, 1});
  options.gravity = Eigen::Vector3d(3.0, 0, -kG);
  options.arena.ground_friction = 0.1;
  State state(model, options);
  for (int k = 0; k < 600; ++k) state.Step(0.005);
  ASSERT_FALSE(state.diverged()) << state.divergence();
  EXPECT_TRUE(state.sensors().Touching(robot3d::RobotId{0}, robot3d::ModuleId{0})) << GetParam();
  EXPECT_EQ(state.collisions(robot3d::RobotId{0}), 1) << GetParam();
  EXPECT_NEAR(state.kinematics().CenterOfMass(robot3d::RobotId{0}).x(), 0.5 - 0.05 - 0.05, 5e-3)
      << GetParam();
}

TEST_P(Engines, IrRaysMeasureTheDistanceToAWall) {
  // the Active Wheel's IR rays (noise off) against a wall 0.15 m ahead of its front: every ray
  // pointing at the wall reads the distance along it to the wall's face
  Model model = LoadModel("models/activewheel.urdf");
  for (ModelIrSensor& ir : model.ir_sensors) ir.noise = 0.0;
  SimOptions options = Options();
  State probe(model, options);
  double front = -1e9;
  for (const ModelIrSensor& ir : model.ir_sensors)
    front = std::max(
        front,
        (probe.kinematics().BodyPose(robot3d::RobotId{0}, robot3d::BodyId{ir.body}) * ir.offset)
            .translation()
            .x());
  const double face = front + 0.15;
  options.arena.boxes.push_back(ArenaBox{"wall", Eigen::Vector3d(face + 0.05, 0, 0.25),
                                         Eigen::Vector3d(0.1, 4, 0.5), 0.0, 1});
  State state(model, options);
  state.BeginControlTick();
  int seen = 0;
  for (std::size_t s = 0; s < model.ir_sensors.size(); ++s) {
    const ModelIrSensor& ir = model.ir_sensors[s];
    const Eigen::Isometry3d pose =
        state.kinematics().BodyPose(robot3d::RobotId{0}, robot3d::BodyId{ir.body}) * ir.offset;
    const Eigen::Vector3d p = pose.translation(), d = pose.linear().col(0);
    if (d.x() < 0.5) continue;  // not facing the wall
    const double expected = (face - p.x()) / d.x();
    if (expected > ir.range) continue;
    EXPECT_NEAR(
        state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{static_cast<int>(s)}),
        expected, 1e-6)
        << GetParam() << " " << ir.name;
    ++seen;
  }
  EXPECT_GE(seen, 3) << GetParam();
}

// the trajectory of a caterpillar's sine gait: every body's pose after every step, as bits
using Trajectory = std::vector<double>;

void Record(const State& state, Trajectory& out) {
  for (std::size_t b = 0; b < state.model(robot3d::RobotId{0}).bodies.size(); ++b) {
    const Eigen::Isometry3d pose =
        state.kinematics().BodyPose(robot3d::RobotId{0}, robot3d::BodyId{static_cast<int>(b)});
    for (int i = 0; i < 3; ++i) out.push_back(pose.translation()[i]);
    for (int i = 0; i < 9; ++i) out.push_back(pose.linear().data()[i]);
  }
}

void Drive(State& state, double lag) {
  const Model& model = state.model(robot3d::RobotId{0});
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    state.actuators().SetJointTarget(
        robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
        TravellingSine(static_cast<int>(j), state.time(), 0.6, 0.5, lag));
  }
  state.Step(0.005);
}

Trajectory Alone(const Model& model, const SimOptions& options, double lag, int steps) {
  State state(model, options);
  Trajectory t;
  for (int k = 0; k < steps; ++k) {
    Drive(state, lag);
    Record(state, t);
  }
  return t;
}

class Worlds : public Engines {};

TEST_P(Worlds, SteppedInterleavedEachGivesItsSoloBytes) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SimOptions a = Options(), b = Options();
  a.seed = 3;
  b.seed = 11;
  const int steps = 400;
  const Trajectory solo_a = Alone(model, a, 1.5, steps), solo_b = Alone(model, b, -1.0, steps);
  State world_a(model, a), world_b(model, b);
  Trajectory ta, tb;
  for (int k = 0; k < steps; ++k) {
    // a different order in every step
    if (k % 3 == 0) {
      Drive(world_b, -1.0);
      Drive(world_a, 1.5);
    } else {
      Drive(world_a, 1.5);
      Drive(world_b, -1.0);
    }
    Record(world_a, ta);
    Record(world_b, tb);
  }
  EXPECT_TRUE(ta == solo_a) << GetParam();
  EXPECT_TRUE(tb == solo_b) << GetParam();
  EXPECT_FALSE(ta == tb);
  // and a Reset in the middle of another world's run repeats the first run
  world_a.Reset();
  Trajectory again;
  for (int k = 0; k < steps; ++k) {
    Drive(world_a, 1.5);
    Drive(world_b, -1.0);
    Record(world_a, again);
  }
  EXPECT_TRUE(again == solo_a) << GetParam();
}

TEST_P(Worlds, SteppedFromThreadsEachGivesItsSoloBytes) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  const int steps = 300, worlds = 4;
  std::vector<SimOptions> options(worlds, Options());
  std::vector<Trajectory> solo, threaded(worlds);
  for (int w = 0; w < worlds; ++w) {
    options[static_cast<std::size_t>(w)].seed = 100 + static_cast<std::uint64_t>(w);
    solo.push_back(Alone(model, options[static_cast<std::size_t>(w)], 0.5 + w, steps));
  }
  std::vector<std::thread> threads;
  for (int w = 0; w < worlds; ++w) {
    threads.emplace_back([&, w] {
      threaded[static_cast<std::size_t>(w)] =
          Alone(model, options[static_cast<std::size_t>(w)], 0.5 + w, steps);
    });
  }
  for (std::thread& t : threads) t.join();
  for (int w = 0; w < worlds; ++w)
    EXPECT_TRUE(threaded[static_cast<std::size_t>(w)] == solo[static_cast<std::size_t>(w)])
        << GetParam() << " world " << w;
}

INSTANTIATE_TEST_SUITE_P(EveryEngine, Engines, ::testing::ValuesIn(PhysicsEngineNames()));
INSTANTIATE_TEST_SUITE_P(EveryEngine, Worlds, ::testing::ValuesIn(PhysicsEngineNames()));

TEST(EngineChoice, AnUnknownEngineNamesTheEnginesOfTheBuild) {
  const Model model = Compile(LoadUrdfString(BoxUrdf(1.0, 0.1), "box.urdf"));
  SimOptions options;
  options.physics.engine = "bullet";
  try {
    State state(model, options);
    FAIL() << "an unknown engine was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown physics engine 'bullet'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(PhysicsEngineList()), std::string::npos) << e.what();
  }
}

}  // namespace
#ifdef ROBOT3D_HAS_MUJOCO
// the MJCF of a morphology, loaded by MuJoCo's own compiler: the same bodies (masses, principal
// inertias, frames), joints (anchors and axes) and one motor per joint as the compiled Model
TEST(MjcfExport, MujocoLoadsTheModelsBodiesAndJoints) {
  for (const char* file :
       {"morphologies/caterpillar.urdf", "morphologies/hexapod.urdf", "models/scout.urdf",
        "models/activewheel.urdf", "tests/robot3d/data/chain7.urdf"}) {
    const Model model = LoadModel(file);
    MjcfWorld world;
    const RobotPlacement placement = RobotPlacement::OnGround(model, 0.3, -0.2, 0.7);
    world.robots.push_back(placement);
    const MjcfReport report = LoadMjcfReport(WriteMjcf(world));
    ASSERT_EQ(report.error, "") << file;
    ASSERT_EQ(report.bodies.size(), model.bodies.size() + 1) << file;  // + the world
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const std::string name = MjcfBodyName(0, static_cast<int>(b));
      const auto at = std::find(report.bodies.begin(), report.bodies.end(), name);
      ASSERT_NE(at, report.bodies.end()) << file << " " << name;
      const std::size_t k = static_cast<std::size_t>(at - report.bodies.begin());
      const ModelBody& mb = model.bodies[b];
      EXPECT_NEAR(report.masses[k], mb.mass, 1e-12 * mb.mass) << file << " " << name;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(mb.inertia);
      EXPECT_TRUE(report.inertias[k].isApprox(eigen.eigenvalues(), 1e-9))
          << file << " " << name << ": " << report.inertias[k].transpose() << " vs "
          << eigen.eigenvalues().transpose();
      EXPECT_TRUE(report.positions[k].isApprox(placement.Point(mb.spawn.translation()), 1e-12))
          << file << " " << name;
    }
    ASSERT_EQ(report.joints.size(), model.joints.size() + 1) << file;  // + the free root
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      const std::string name = MjcfJointName(0, static_cast<int>(j));
      const auto at = std::find(report.joints.begin(), report.joints.end(), name);
      ASSERT_NE(at, report.joints.end()) << file << " " << name;
      const std::size_t k = static_cast<std::size_t>(at - report.joints.begin());
      const ModelJoint& mj = model.joints[j];
      EXPECT_TRUE(report.joint_axes[k].isApprox(placement.Direction(mj.axis), 1e-9)) << name;
      EXPECT_LT((report.joint_anchors[k] - placement.Point(mj.anchor)).norm(), 1e-9) << name;
    }
    EXPECT_EQ(report.actuators, static_cast<int>(model.joints.size())) << file;
  }
}

TEST(MjcfExport, WhatMujocoRefusesIsReportedNotFatal) {
  const MjcfReport report = LoadMjcfReport("<mujoco><worldbody><geom type='box'/></worldbody>");
  EXPECT_NE(report.error, "");
}
#endif

}  // namespace robot3d
