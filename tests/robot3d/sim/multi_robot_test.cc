// A world of several robots: placements (position and heading), contacts
// between robots, IR rays that see the other robot, independent joints and
// message buses, geoms listed per robot, determinism.

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/ode/ode_engine.h"
#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/scene.h"
#include "robot3d/sim/state.h"
#include "tests/common/test_robots.h"

namespace robot3d {
namespace {

constexpr double kPi = std::numbers::pi;

// a free box (sx x sy x sz m, 1 kg), optionally with an IR sensor on its +x face
Model Box(double sx, double sy, double sz, bool ir = false) {
  const auto n = [](double v) { return std::to_string(v); };
  std::string urdf =
      "<robot name='box' xmlns:robot3d='urn:robot3d:extensions:1'><link name='box'>"
      "<inertial><mass value='1'/><inertia ixx='0.002' iyy='0.002' izz='0.002'/></inertial>"
      "<collision><geometry><box size='" +
      n(sx) + " " + n(sy) + " " + n(sz) + "'/></geometry></collision></link>";
  if (ir) {
    urdf += "<robot3d:ir name='ir' link='box' xyz='" + n(0.5 * sx) +
            " 0 0' rpy='0 0 0' range='1.5' noise='0'/>";
  }
  urdf += "</robot>";
  return Compile(LoadUrdfString(urdf, "box.urdf"));
}

// a 0.1 m cube on a slider along x, fixed to the world: driven by its joint's velocity motor
Model SliderCube() {
  const std::string urdf =
      "<robot name='slider'><link name='world'/><link name='cube'><inertial><mass value='1'/>"
      "<inertia ixx='0.002' iyy='0.002' izz='0.002'/></inertial><collision><geometry>"
      "<box size='0.1 0.1 0.1'/></geometry></collision></link>"
      "<joint name='rail' type='prismatic'><parent link='world'/><child link='cube'/>"
      "<axis xyz='1 0 0'/><limit lower='-2' upper='2' effort='5' velocity='1'/></joint></robot>";
  return Compile(LoadUrdfString(urdf, "slider.urdf"));
}

// a horizontal arm on a vertical hinge fixed to the world: only its servo moves it
Model Arm() { return Compile(LoadUrdfString(test::ArmUrdf(), "arm.urdf")); }

SimOptions Weightless() {
  SimOptions options;
  options.gravity = Eigen::Vector3d::Zero();
  options.arena.ground = false;
  return options;
}

double Yaw(const Eigen::Isometry3d& pose) {
  return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
}

TEST(MultiRobotTest, RobotsSpawnAtTheirPositionsAndHeadings) {
  const Model box = Box(0.2, 0.1, 0.05);
  const Model caterpillar = LoadModel("morphologies/caterpillar.urdf");
  const std::vector<RobotPlacement> placements = {
      {&caterpillar, Eigen::Vector3d(0.1, -0.2, 0.3), 0.0},
      {&box, Eigen::Vector3d(1.0, 2.0, 0.5), 0.7},
      {&caterpillar, Eigen::Vector3d(-1.5, 0.5, 0.2), -2.5}};
  State state(placements, Weightless());
  ASSERT_EQ(state.robots(), 3);
  EXPECT_EQ(&state.model(robot3d::RobotId{1}), &box);
  EXPECT_EQ(&state.model(robot3d::RobotId{0}), &caterpillar);
  const int root[3] = {caterpillar.FindLink("m0_front"), box.FindLink("box"),
                       caterpillar.FindLink("m0_front")};
  for (int r = 0; r < 3; ++r) {
    const RobotPlacement& p = placements[static_cast<std::size_t>(r)];
    EXPECT_EQ(state.placement(robot3d::RobotId{r}).position, p.position);
    const Eigen::Isometry3d pose =
        state.kinematics().LinkPose(robot3d::RobotId{r}, robot3d::LinkId{root[r]});
    EXPECT_NEAR((pose.translation() - p.position).norm(), 0.0, 1e-9) << "robot " << r;
    EXPECT_NEAR(Yaw(pose), p.heading_rad, 1e-9) << "robot " << r;
    EXPECT_NEAR(pose.linear()(2, 2), 1.0, 1e-12) << "robot " << r;  // upright
    // every module where the model puts it, turned and moved by the placement
    const Model& m = *p.model;
    const Eigen::Isometry3d place = Eigen::Translation3d(p.position) *
                                    Eigen::AngleAxisd(p.heading_rad, Eigen::Vector3d::UnitZ());
    for (std::size_t k = 0; k < m.modules.size(); ++k) {
      const int link = m.modules[k].main_link;
      const ModelLink& l = m.links[static_cast<std::size_t>(link)];
      const Eigen::Vector3d expected =
          place * (m.bodies[static_cast<std::size_t>(l.body)].spawn * l.offset).translation();
      EXPECT_NEAR((state.kinematics().ModulePosition(robot3d::RobotId{r},
                                                     robot3d::ModuleId{static_cast<int>(k)}) -
                   expected)
                      .norm(),
                  0.0, 1e-9);
    }
  }
  // the second caterpillar is the first one turned and moved: same shape, same mass
  const Eigen::Vector3d c0 =
      state.kinematics().CenterOfMass(robot3d::RobotId{0}) - placements[0].position;
  const Eigen::Vector3d c2 =
      state.kinematics().CenterOfMass(robot3d::RobotId{2}) - placements[2].position;
  EXPECT_NEAR((Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitZ()) * c0 - c2).norm(), 0.0, 1e-9);
  EXPECT_NEAR(
      (state.kinematics().CenterOfMass(robot3d::RobotId{1}) - placements[1].position).norm(), 0.0,
      1e-9);
  // robot 0 is what the single-robot accessors address
  EXPECT_EQ(state.kinematics().CenterOfMass(robot3d::RobotId{0}),
            state.kinematics().CenterOfMass(robot3d::RobotId{0}));
  EXPECT_EQ(state.placement(robot3d::RobotId{0}).position, placements[0].position);
}

TEST(MultiRobotTest, OnGroundRestsTheLowestPointAboveTheGround) {
  const Model model = LoadModel("morphologies/hexapod.urdf");
  const RobotPlacement p = RobotPlacement::OnGround(model, 0.5, -0.5, 1.0);
  State state({p}, SimOptions{});
  double lowest = 1e9;
  for (const SceneGeom& g : ListGeoms(state, GeomSet::kCollision)) {
    const Eigen::Vector3d half = 0.5 * g.size;
    lowest =
        std::min(lowest, g.pose.translation().z() - (g.pose.linear().row(2).cwiseAbs() * half)(0));
  }
  EXPECT_NEAR(lowest, 0.001, 1e-12);
}

TEST(MultiRobotTest, OnePlacementIsTheSingleRobotWorldBitForBit) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SimOptions single;
  single.seed = 5;
  single.spawn = Eigen::Vector3d(0.2, 0.1, 0.06);
  SimOptions placed = single;
  placed.spawn.reset();
  // one world after the other: ODE's generator is process-global (docs/development.md)
  auto run = [&](State& s) {
    for (int k = 0; k < 300; ++k) {
      for (std::size_t j = 0; j < model.joints.size(); ++j) {
        s.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
                                     TravellingSine(static_cast<int>(j), s.time(), 0.6, 0.5, 1.57));
      }
      s.Step(0.005);
    }
  };
  State a(model, single);
  run(a);
  State b({RobotPlacement{&model, *single.spawn, 0.0}}, placed);
  run(b);
  for (std::size_t j = 0; j < model.joints.size(); ++j)
    EXPECT_EQ(
        a.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)}),
        b.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)}));
  EXPECT_EQ(a.kinematics().CenterOfMass(robot3d::RobotId{0}),
            b.kinematics().CenterOfMass(robot3d::RobotId{0}));
}

TEST(MultiRobotTest, BadPlacementsAreBadInput) {
  const Model box = Box(0.1, 0.1, 0.1);
  EXPECT_THROW(State(std::vector<RobotPlacement>{}, SimOptions{}), Error);
  EXPECT_THROW(State({RobotPlacement{nullptr, Eigen::Vector3d::Zero(), 0.0}}, SimOptions{}), Error);
  EXPECT_THROW(State({RobotPlacement{&box, Eigen::Vector3d(0, NAN, 0), 0.0}}, SimOptions{}), Error);
  SimOptions spawn;
  spawn.spawn = Eigen::Vector3d(0, 0, 1);
  EXPECT_THROW(State({RobotPlacement{&box, Eigen::Vector3d::Zero(), 0.0}}, spawn), Error);
}

TEST(MultiRobotTest, BoxesDrivenAtEachOtherCollideAndStop) {
  // two cubes on rails 0.6 m apart, facing each other (robot 1 turned by pi: its rail's +x is
  // the world's -x), both driven forward at 0.4 m/s for 2 s: alone each would travel 0.8 m
  const Model cube = SliderCube();
  const std::vector<RobotPlacement> placements = {{&cube, Eigen::Vector3d(-0.3, 0, 0.5), 0.0},
                                                  {&cube, Eigen::Vector3d(0.3, 0, 0.5), kPi}};
  SimOptions options = Weightless();
  State state(placements, options);
  int touching_steps = 0;
  for (int k = 0; k < 400; ++k) {
    state.actuators().SetJointVelocity(robot3d::RobotId{0}, robot3d::JointId{0}, 0.4);
    state.actuators().SetJointVelocity(robot3d::RobotId{1}, robot3d::JointId{0}, 0.4);
    state.Step(0.005);
    if (state.sensors().Touching(robot3d::RobotId{0}, robot3d::ModuleId{0}) &&
        state.sensors().Touching(robot3d::RobotId{1}, robot3d::ModuleId{0}))
      ++touching_steps;
  }
  ASSERT_FALSE(state.diverged()) << state.divergence();
  const double x0 =
                   state.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{0}).x(),
               x1 =
                   state.kinematics().ModulePosition(robot3d::RobotId{1}, robot3d::ModuleId{0}).x();
  // they met in the middle and stayed there: faces together (within the contact's softness)
  EXPECT_GT(x1 - x0, 0.1 - 2e-3);
  EXPECT_LT(x1 - x0, 0.1 + 1e-3);
  EXPECT_NEAR(x0 + x1, 0.0, 1e-3);
  EXPECT_NEAR(state.kinematics().JointVelocity(robot3d::RobotId{0}, robot3d::JointId{0}), 0.0,
              1e-2);
  EXPECT_NEAR(state.kinematics().JointVelocity(robot3d::RobotId{1}, robot3d::JointId{0}), 0.0,
              1e-2);
  EXPECT_GT(touching_steps, 100);
  EXPECT_GT(state.contact_count(), 0);
  // alone, the same drive carries the cube far past where the other one stood
  State alone({placements[0]}, options);
  for (int k = 0; k < 400; ++k) {
    alone.actuators().SetJointVelocity(robot3d::RobotId{0}, robot3d::JointId{0}, 0.4);
    alone.Step(0.005);
  }
  EXPECT_GT(alone.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{0}).x(), 0.45);
}

TEST(MultiRobotTest, FreeBoxesDoNotPassThroughEachOther) {
  // box 1, turned, falls onto box 0 resting on the ground and comes to rest on top of it
  const Model box = Box(0.1, 0.1, 0.1);
  State drop({RobotPlacement::OnGround(box, 0, 0, 0.0),
              RobotPlacement{&box, Eigen::Vector3d(0, 0, 0.4), 0.3}},
             SimOptions{});
  for (int k = 0; k < 600; ++k) drop.Step(0.005);
  ASSERT_FALSE(drop.diverged()) << drop.divergence();
  EXPECT_NEAR(drop.kinematics().ModulePosition(robot3d::RobotId{1}, robot3d::ModuleId{0}).z() -
                  drop.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{0}).z(),
              0.1, 2e-3);
  EXPECT_NEAR(drop.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{0}).z(), 0.05,
              2e-3);
  EXPECT_TRUE(drop.sensors().Touching(robot3d::RobotId{1}, robot3d::ModuleId{0}));
  EXPECT_TRUE(drop.sensors().Touching(robot3d::RobotId{0}, robot3d::ModuleId{0}));
}

TEST(MultiRobotTest, InfraredRayOfOneRobotSeesTheOtherRobot) {
  // robot 0 looks along +x from its face at x = 0.05; robot 1 is a 0.1 x 0.3 x 0.1 box 0.8 m
  // ahead, turned by 90 degrees: its near face is 0.15 m before its centre
  const Model eye = Box(0.1, 0.1, 0.1, /*ir=*/true);
  const Model wall = Box(0.1, 0.3, 0.1);
  ASSERT_EQ(eye.ir_sensors.size(), 1u);
  ASSERT_EQ(eye.ir_sensors[0].noise, 0.0);
  const double heading = 0.4;  // robot 0 turned: its ray points along (cos, sin)
  const Eigen::Vector3d origin(0.2, -0.1, 0.5);
  const Eigen::Vector3d ahead(std::cos(heading), std::sin(heading), 0);
  const Eigen::Vector3d target = origin + 0.8 * ahead;
  State state(
      {RobotPlacement{&eye, origin, heading}, RobotPlacement{&wall, target, heading + kPi / 2}},
      Weightless());
  state.UpdateIrSensors();
  EXPECT_NEAR(state.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{0}),
              0.8 - 0.05 - 0.15, 1e-9);
  // moved aside by 0.5 m, the second robot is out of the ray: range
  State aside({RobotPlacement{&eye, origin, heading},
               RobotPlacement{&wall, target + 0.5 * Eigen::Vector3d(-ahead.y(), ahead.x(), 0),
                              heading + kPi / 2}},
              Weightless());
  aside.UpdateIrSensors();
  EXPECT_EQ(aside.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{0}),
            eye.ir_sensors[0].range);
  // and robot 1 turned so that its 0.1 m side faces robot 0
  State end_on({RobotPlacement{&eye, origin, heading}, RobotPlacement{&wall, target, heading}},
               Weightless());
  end_on.BeginControlTick();  // casts the rays too
  EXPECT_NEAR(end_on.sensors().IrDistance(robot3d::RobotId{0}, robot3d::SensorId{0}),
              0.8 - 0.05 - 0.05, 1e-9);
}

TEST(MultiRobotTest, JointsOfOneRobotAreIndependentOfTheOther) {
  const Model arm = Arm();
  const std::vector<RobotPlacement> placements = {{&arm, Eigen::Vector3d(0, 0, 0), 0.0},
                                                  {&arm, Eigen::Vector3d(1, 0, 0), 0.0}};
  State state(placements, SimOptions{});
  state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, 1.0);
  state.actuators().SetJointTarget(robot3d::RobotId{1}, robot3d::JointId{0}, -0.5);
  EXPECT_EQ(state.actuators().target(robot3d::RobotId{0}, robot3d::JointId{0}), 1.0);
  EXPECT_EQ(state.actuators().target(robot3d::RobotId{1}, robot3d::JointId{0}), -0.5);
  for (int k = 0; k < 300; ++k) state.Step(0.005);
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 1.0,
              1e-3);
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{1}, robot3d::JointId{0}), -0.5,
              1e-3);
  EXPECT_NEAR(state.kinematics().JointVelocity(robot3d::RobotId{1}, robot3d::JointId{0}), 0.0,
              1e-3);
  // robot 1 passive, robot 0 driven on; then robot 0's module failed: only robot 0 goes limp
  state.actuators().SetJointPassive(robot3d::RobotId{1}, robot3d::JointId{0});
  EXPECT_EQ(state.actuators().mode(robot3d::RobotId{1}, robot3d::JointId{0}), JointMode::kPassive);
  EXPECT_EQ(state.actuators().mode(robot3d::RobotId{0}, robot3d::JointId{0}), JointMode::kPosition);
  const int module = arm.joints[0].module;
  state.bus(robot3d::RobotId{0}).SetAlive(ModuleId{module}, false);
  EXPECT_FALSE(state.bus(robot3d::RobotId{0}).alive(ModuleId{module}));
  EXPECT_TRUE(state.bus(robot3d::RobotId{1}).alive(ModuleId{module}));
  state.actuators().SetJointTarget(robot3d::RobotId{1}, robot3d::JointId{0}, 0.8);
  state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, -1.0);
  for (int k = 0; k < 300; ++k) state.Step(0.005);
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{1}, robot3d::JointId{0}), 0.8,
              1e-3);
  EXPECT_GT(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}),
            0.9);  // limp: near where it was, not at -1
  // a non-finite target names the robot
  state.actuators().SetJointTarget(robot3d::RobotId{1}, robot3d::JointId{0}, NAN);
  EXPECT_TRUE(state.diverged());
  EXPECT_NE(state.divergence().find("robot 1: "), std::string::npos) << state.divergence();
}

TEST(MultiRobotTest, MessagesNeverCrossRobots) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  State state({RobotPlacement::OnGround(model, 0, 0), RobotPlacement::OnGround(model, 0, 1)},
              SimOptions{});
  EXPECT_NE(&state.bus(robot3d::RobotId{0}), &state.bus(robot3d::RobotId{1}));
  state.bus(robot3d::RobotId{0}).Broadcast(ModuleId{1}, {1.f, 2.f, 3.f, 4.f});
  state.BeginControlTick();
  EXPECT_EQ(state.bus(robot3d::RobotId{0}).Inbox(ModuleId{0}).size(), 1u);
  EXPECT_EQ(state.bus(robot3d::RobotId{0}).Inbox(ModuleId{2}).size(), 1u);
  for (int m = 0; m < static_cast<int>(model.modules.size()); ++m)
    EXPECT_TRUE(state.bus(robot3d::RobotId{1}).Inbox(ModuleId{m}).empty()) << "module " << m;
  EXPECT_EQ(state.bus(robot3d::RobotId{1}).sent(), 0);
  EXPECT_EQ(state.bus(robot3d::RobotId{1}).tick(),
            state.bus(robot3d::RobotId{0}).tick());  // one control tick for the world
}

TEST(MultiRobotTest, SceneListsTheGeomsOfEveryRobotWithItsIndex) {
  const Model hexapod = LoadModel("morphologies/hexapod.urdf");
  const Model box = Box(0.1, 0.1, 0.1);
  State state({RobotPlacement::OnGround(hexapod, 0, 0), RobotPlacement::OnGround(box, 1, 0, 0.5)},
              SimOptions{});
  for (int k = 0; k < 50; ++k) state.Step(0.005);
  const std::vector<SceneGeom> geoms = ListGeoms(state, GeomSet::kCollision);
  ASSERT_EQ(geoms.size(), hexapod.collisions.size() + box.collisions.size());
  std::size_t g = 0;
  for (int r = 0; r < 2; ++r) {
    for (std::size_t k = 0; k < state.model(robot3d::RobotId{r}).collisions.size(); ++k, ++g) {
      EXPECT_EQ(geoms[g].robot, r);
      EXPECT_TRUE(geoms[g].pose.isApprox(state.kinematics().CollisionGeomPose(
          robot3d::RobotId{r}, robot3d::GeomId{static_cast<int>(k)})));
    }
  }
  // visuals: the hexapod's, then the box's collision geom (it has no visual)
  const std::vector<SceneGeom> visuals = ListGeoms(state);
  ASSERT_EQ(visuals.size(), hexapod.visuals.size() + 1);
  EXPECT_EQ(visuals.back().robot, 1);
  EXPECT_EQ(visuals.front().robot, 0);
}

// FNV-1a over every robot's joint angles and centre of mass after each step
std::uint64_t WorldHash(State& state, int steps) {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](double value) {
    unsigned char bytes[sizeof(double)];
    std::memcpy(bytes, &value, sizeof(double));
    for (unsigned char b : bytes) hash = (hash ^ b) * 1099511628211ull;
  };
  for (int k = 0; k < steps; ++k) {
    for (int r = 0; r < state.robots(); ++r) {
      for (std::size_t j = 0; j < state.model(robot3d::RobotId{r}).joints.size(); ++j) {
        state.actuators().SetJointTarget(
            robot3d::RobotId{r}, robot3d::JointId{static_cast<int>(j)},
            TravellingSine(static_cast<int>(j), state.time(), 0.6, 0.5, 1.57));
      }
    }
    state.BeginControlTick();
    state.Step(0.005);
    for (int r = 0; r < state.robots(); ++r) {
      for (std::size_t j = 0; j < state.model(robot3d::RobotId{r}).joints.size(); ++j)
        mix(state.kinematics().JointPosition(robot3d::RobotId{r},
                                             robot3d::JointId{static_cast<int>(j)}));
      for (std::size_t s = 0; s < state.model(robot3d::RobotId{r}).ir_sensors.size(); ++s)
        mix(state.sensors().IrDistance(robot3d::RobotId{r},
                                       robot3d::SensorId{static_cast<int>(s)}));
      const Eigen::Vector3d com = state.kinematics().CenterOfMass(robot3d::RobotId{r});
      mix(com.x());
      mix(com.y());
      mix(com.z());
    }
  }
  return hash;
}

TEST(MultiRobotTest, SameSeedGivesTheSameTwoRobotTrajectory) {
  // two caterpillars head to head 0.1 m apart: they see each other and push
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  const std::vector<RobotPlacement> placements = {RobotPlacement::OnGround(model, -0.1, 0, 0.0),
                                                  RobotPlacement::OnGround(model, 0.1, 0.02, kPi)};
  SimOptions options;
  options.seed = 11;
  State a(placements, options);
  const std::uint64_t first = WorldHash(a, 800);
  State b(placements, options);
  EXPECT_EQ(WorldHash(b, 800), first);
  a.Reset();
  EXPECT_EQ(WorldHash(a, 800), first);
  options.seed = 12;
  State c(placements, options);
  EXPECT_NE(WorldHash(c, 800), first);
}

// more robots than kHashSpaceRobots: their spaces sit in one hash space, and the
// contacts between robots and the rays across them are still all found
TEST(MultiRobotTest, ASwarmFindsItsContactsAndRaysThroughOneSpace) {
  const Model box = Box(0.1, 0.1, 0.1);
  const Model eye = Box(0.1, 0.1, 0.1, /*ir=*/true);
  constexpr int kPairs = 20;
  static_assert(2 * kPairs + 2 > static_cast<int>(kHashSpaceRobots));
  std::vector<RobotPlacement> swarm;
  for (int k = 0; k < kPairs; ++k) {  // a box on the ground, another dropped onto it, 1 m apart
    const double x = k % 5, y = k / 5;
    swarm.push_back(RobotPlacement::OnGround(box, x, y, 0.0));
    swarm.push_back(RobotPlacement{&box, Eigen::Vector3d(x, y, 0.4), 0.3 * k});
  }
  // an eye at (0, -1) looking along +y at the first pair, 1 m ahead
  swarm.push_back(RobotPlacement::OnGround(eye, 0, -1, kPi / 2));
  State state(swarm, SimOptions{});
  for (int k = 0; k < 600; ++k) state.Step(0.005);
  ASSERT_FALSE(state.diverged()) << state.divergence();
  for (int k = 0; k < kPairs; ++k) {
    SCOPED_TRACE("pair " + std::to_string(k));
    EXPECT_NEAR(
        state.kinematics().ModulePosition(robot3d::RobotId{2 * k + 1}, robot3d::ModuleId{0}).z() -
            state.kinematics().ModulePosition(robot3d::RobotId{2 * k}, robot3d::ModuleId{0}).z(),
        0.1, 2e-3);
    EXPECT_TRUE(state.sensors().Touching(robot3d::RobotId{2 * k + 1}, robot3d::ModuleId{0}));
  }
  state.UpdateIrSensors();
  const int e = 2 * kPairs;
  const double expected =
      state.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{0}).y() - 0.05 -
      (state.kinematics().ModulePosition(robot3d::RobotId{e}, robot3d::ModuleId{0}).y() + 0.05);
  EXPECT_NEAR(state.sensors().IrDistance(robot3d::RobotId{e}, robot3d::SensorId{0}), expected,
              1e-3);
  EXPECT_LT(state.sensors().IrDistance(robot3d::RobotId{e}, robot3d::SensorId{0}), 0.95);
}

}  // namespace
}  // namespace robot3d
