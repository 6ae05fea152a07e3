// Terrain on every engine of the build (docs/robot3d.md, "Arena files"): rays cast down read the
// analytic distance to a slope and to rough ground, IR sensors the distance to a slope ahead (the
// engines split a cell's triangles as Terrain::HeightAt does), a box spawned on a 10 degree slope
// settles on it at the analytic height, stays with friction 1 and slides at g (sin - mu cos) with
// friction 0.1, a ball rests on a heightfield's plateau, the spawn height follows the terrain under
// the robot, its contacts are with the ground, and its MJCF (an hfield and its elevation file)
// loads in MuJoCo.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robot3d/model/model.h"
#include "robot3d/physics/mjcf_writer.h"
#ifdef ROBOT3D_HAS_MUJOCO
#include "robot3d/physics/mujoco/mujoco_engine.h"
#endif
#include "robot3d/physics/physics_engine.h"
#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/state.h"
#include "robot3d/world/arena.h"
#include "tests/common/test_robots.h"

namespace robot3d {
namespace {

constexpr double kG = 9.81;
const double kTan10 = std::tan(10 * std::numbers::pi / 180);

class Terrains : public ::testing::TestWithParam<std::string> {
 protected:
  SimOptions Options(const std::string& arena) const {
    SimOptions options;
    options.physics.engine = GetParam();
    options.physics.ode.iterations = 20;
    options.arena = ParseArena(arena, "terrain.arena");
    return options;
  }
};

// the distance a ray cast straight down from height 1 travels over (x, y)
double DownRay(PhysicsEngine& engine, double x, double y) {
  return engine.CastRay(0, -1, Eigen::Vector3d(x, y, 1.0), Eigen::Vector3d(0, 0, -1), 2.0);
}

TEST_P(Terrains, RaysCastDownReadTheAnalyticDistance) {
  const Model box = Compile(LoadUrdfString(test::BoxUrdf(0.5, 0.1), "box.urdf"));
  // the box out of the way, far beside the terrain
  const std::vector<RobotPlacement> robots = {RobotPlacement::OnGround(box, 20, 20)};
  {
    // a slope of 4 m x 4 m centred at the origin: its foot at x = -2; the ground beside it
    const SimOptions options = Options("terrain slope deg 10 size_m 4 4\n");
    const auto engine = MakePhysicsEngine(robots, options);
    // float vertices (ODE's mesh, MuJoCo's hfield): within 1e-5 m
    for (double x : {-1.9, -0.7, 0.0, 0.4, 1.8})
      for (double y : {-1.5, 0.3})
        EXPECT_NEAR(DownRay(*engine, x, y), 1.0 - kTan10 * (x + 2), 1e-5) << GetParam() << " " << x;
    EXPECT_NEAR(DownRay(*engine, -2.5, 0), 1.0, 1e-9) << GetParam();
  }
  {
    // rough ground: at samples and between them, Terrain::HeightAt's surface
    const SimOptions options =
        Options("terrain rough amplitude_m 0.05 cell_m 0.1 size_m 2 seed 7\n");
    const Terrain& t = options.arena.terrain;
    const auto engine = MakePhysicsEngine(robots, options);
    for (double x : {-0.5, -0.23, 0.0, 0.17, 0.61})
      for (double y : {-0.4, 0.04, 0.33, 0.5}) {
        EXPECT_NEAR(DownRay(*engine, x, y), 1.0 - t.HeightAt({x, y}), 1e-5)
            << GetParam() << " " << x << "," << y;
      }
  }
}

TEST_P(Terrains, IrSensorsSeeTheSlopeAhead) {
  // the Active Wheel's IR rays (noise off) on flat ground before a 30 degree slope whose foot
  // is 5 cm ahead of its front: every ray pointing forward reads the distance along it to the
  // slope's plane z = tan 30 (x - foot), unless the ground comes first
  Model model = LoadModel("models/activewheel.urdf");
  for (ModelIrSensor& ir : model.ir_sensors) ir.noise = 0.0;
  State probe(model, Options(""));
  double front = -1e9;
  for (const ModelIrSensor& ir : model.ir_sensors)
    front = std::max(
        front,
        (probe.kinematics().BodyPose(RobotId{0}, BodyId{ir.body}) * ir.offset).translation().x());
  const double foot = front + 0.05, tan30 = std::tan(std::numbers::pi / 6);
  State state(model, Options("terrain slope deg 30 size_m 4 4 center_m " +
                             std::to_string(foot + 2) + " 0\n"));
  state.BeginControlTick();
  int seen = 0;
  for (std::size_t s = 0; s < model.ir_sensors.size(); ++s) {
    const ModelIrSensor& ir = model.ir_sensors[s];
    const Eigen::Isometry3d pose =
        state.kinematics().BodyPose(RobotId{0}, BodyId{ir.body}) * ir.offset;
    const Eigen::Vector3d p = pose.translation(), d = pose.linear().col(0);
    if (d.x() < 0.5) continue;  // not facing the slope
    const double along = (tan30 * (p.x() - foot) - p.z()) / (d.z() - tan30 * d.x());
    const bool ground_first = d.z() < 0 && p.x() - p.z() / d.z() * d.x() < foot;
    if (along > ir.range || ground_first) continue;
    EXPECT_NEAR(state.sensors().IrDistance(RobotId{0}, SensorId{static_cast<int>(s)}), along, 1e-5)
        << GetParam() << " " << ir.name;
    ++seen;
  }
  EXPECT_GE(seen, 3) << GetParam();
}

// where a box resting flat on the slope (foot at x = -2) has its centre, for its centre's x:
// s / 2 along the surface's normal from the surface
double RestingHeight(double x, double edge) {
  return kTan10 * (x + 2) + 0.5 * edge / std::cos(10 * std::numbers::pi / 180);
}

TEST_P(Terrains, BoxSpawnsOnTheSlopeAndSettlesAtItsHeight) {
  const double edge = 0.1;
  const Model box = Compile(LoadUrdfString(test::BoxUrdf(0.5, edge), "box.urdf"));
  SimOptions options = Options("ground friction 1\nterrain slope deg 10 size_m 4 4\n");
  State state(box, options);
  // spawned over the terrain's highest point under its footprint, not at z = 0
  const RobotId id{0};
  const Eigen::Vector3d spawn = state.kinematics().CenterOfMass(id);
  EXPECT_NEAR(spawn.z(),
              kTan10 * (2 + box.footprint_radius) + options.spawn_clearance - box.lowest_point,
              1e-9);
  for (int k = 0; k < 800; ++k) state.Step(0.005);
  ASSERT_FALSE(state.diverged()) << state.divergence();
  const Eigen::Vector3d rest = state.kinematics().CenterOfMass(id);
  // sunk by at most the contacts' softness (as BoxAtRestStaysAtRest on flat ground: 2 mm, and
  // up to half as much again where MuJoCo finds fewer points under it); it landed on its lowest
  // edge and tipped flat onto the slope, which shifts it by a few cm at most
  EXPECT_NEAR(rest.z(), RestingHeight(rest.x(), edge), 3e-3) << GetParam();
  EXPECT_LT((rest.head<2>() - spawn.head<2>()).norm(), 0.05) << GetParam();
}

// A cube of 0.5 kg and 0.1 m whose collision box is turned by `pitch` about y (a cube's inertia
// is the same about every axis: the body may stay unturned).
std::string TurnedCubeUrdf(double pitch) {
  return "<robot name='cube'><link name='cube'><inertial><mass value='0.5'/><inertia "
         "ixx='8.333e-4' iyy='8.333e-4' izz='8.333e-4'/></inertial><collision><origin rpy='0 " +
         std::to_string(pitch) +
         " 0'/><geometry><box size='0.1 0.1 0.1'/></geometry></collision></link></robot>";
}

// The positions along the slope (m, centre of mass) of a cube put flat on the 10 degree slope
// with friction `mu`, at the start and then every `period` s, `count` of them.
std::vector<double> SlidePositions(const std::string& engine, double mu, double period, int count) {
  SimOptions options;
  options.physics.engine = engine;
  options.physics.ode.iterations = 20;
  options.arena = ParseArena(
      "ground friction " + std::to_string(mu) + "\nterrain slope deg 10 size_m 6 2\n", "s.arena");
  const double theta = 10 * std::numbers::pi / 180;
  const Model box = Compile(LoadUrdfString(TurnedCubeUrdf(-theta), "cube.urdf"));
  // flat on the slope 4.5 m up from its foot at x = -3, 0.1 mm above it
  const RobotPlacement flat{
      &box, Eigen::Vector3d(1.5, 0, std::tan(theta) * 4.5 + 0.05 / std::cos(theta) + 1e-4), 0.0};
  State state({flat}, options);
  const Eigen::Vector3d down(-std::cos(10 * std::numbers::pi / 180), 0,
                             -std::sin(10 * std::numbers::pi / 180));
  std::vector<double> positions;
  const auto run = [&](double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds / 0.005)); ++k) state.Step(0.005);
  };
  for (int k = 0; k < count; ++k) {
    if (k > 0) run(period);
    positions.push_back(state.kinematics().CenterOfMass(RobotId{0}).dot(down));
  }
  EXPECT_FALSE(state.diverged()) << state.divergence();
  return positions;
}

TEST_P(Terrains, BoxOnTheSlopeStaysWithMuAboveTanThetaAndSlidesBelow) {
  // mu = 1 > tan 10 deg = 0.18: it stays, but for the creep of a soft contact under a
  // tangential load (MuJoCo's, on its tilted plane too: about 1 mm/s)
  const std::vector<double> stays = SlidePositions(GetParam(), 1.0, 1.0, 2);
  EXPECT_LT(std::abs(stays[1] - stays[0]), 3e-3) << GetParam();
  // mu = 0.1 < tan 10 deg: it slides down, accelerating at g (sin - mu cos) along the slope:
  // the second difference of three positions 0.5 s apart
  const double a =
      kG * (std::sin(10 * std::numbers::pi / 180) - 0.1 * std::cos(10 * std::numbers::pi / 180));
  const std::vector<double> slides = SlidePositions(GetParam(), 0.1, 0.5, 3);
  EXPECT_GT(slides[2] - slides[0], 0.3) << GetParam();
  const double measured = (slides[2] - 2 * slides[1] + slides[0]) / (0.5 * 0.5);
  // within 5 %, as the tilted-gravity block of engines_test (3 %)
  EXPECT_NEAR(measured, a, 0.05 * a) << GetParam();
}

TEST_P(Terrains, BallRestsOnAHeightfieldPlateau) {
  // a 5 x 5 grid of 0.25 m cells whose middle 3 x 3 samples stand 0.1 m high: the square
  // |x|, |y| <= 0.25 is flat at 0.1 m
  SimOptions options = Options("terrain rough amplitude_m 0.05 size_m 1\n");
  Terrain& t = options.arena.terrain;
  t = Terrain();
  t.kind = "heightfield";
  t.origin = Eigen::Vector2d(-0.5, -0.5);
  t.spacing = Eigen::Vector2d(0.25, 0.25);
  t.columns = t.rows = 5;
  t.heights.assign(25, 0.0);
  for (int r = 1; r < 4; ++r)
    for (int c = 1; c < 4; ++c) t.heights[static_cast<std::size_t>(r * 5 + c)] = 0.1;
  const std::string ball =
      "<robot name='ball'><link name='ball'><inertial><mass value='0.2'/><inertia ixx='2e-4' "
      "iyy='2e-4' izz='2e-4'/></inertial><collision><geometry><sphere radius='0.05'/>"
      "</geometry></collision></link></robot>";
  const Model model = Compile(LoadUrdfString(ball, "ball.urdf"));
  State state(model, options);
  for (int k = 0; k < 600; ++k) state.Step(0.005);
  ASSERT_FALSE(state.diverged()) << state.divergence();
  const Eigen::Vector3d rest = state.kinematics().CenterOfMass(RobotId{0});
  // on one point: sunk by at most the contact's softness, 2 mm
  EXPECT_NEAR(rest.z(), 0.1 + 0.05, 2e-3) << GetParam();
  // still on the plateau: ODE's ball stays put; MuJoCo 2.2.2's contacts with the hfield's
  // triangle prisms at its landing have normals a few degrees off vertical, which set it
  // rolling at about 3 cm/s (nothing stops a rolling ball: no rolling friction)
  EXPECT_LT(rest.head<2>().norm(), GetParam() == "ode" ? 1e-3 : 0.15) << GetParam();
}

TEST_P(Terrains, ContactsWithTheTerrainAreWithTheGround) {
  // no ground plane: whatever holds the box up is the terrain
  const SimOptions options =
      Options("ground none\nterrain rough amplitude_m 0.02 cell_m 0.1 size_m 2 seed 3\n");
  const Model box = Compile(LoadUrdfString(test::BoxUrdf(0.5, 0.1), "box.urdf"));
  const auto engine = MakePhysicsEngine(
      {RobotPlacement::OnGround(box, 0.13, -0.21, 0.0, 0.001, options.arena.terrain)}, options);
  const WorldMotors motors(1);
  int touching = 0;
  for (int k = 0; k < 200; ++k) {
    engine->Step(0.005, motors);
    for (const ContactPair& pair : engine->contacts()) {
      const bool robot_ground =
          (pair.a.kind == ContactSide::Kind::kRobot && pair.b.kind == ContactSide::Kind::kGround) ||
          (pair.b.kind == ContactSide::Kind::kRobot && pair.a.kind == ContactSide::Kind::kGround);
      touching += robot_ground;
    }
  }
  EXPECT_GT(touching, 150) << GetParam();
  // resting on it, not fallen through
  EXPECT_GT(engine->Body(0, 0).position.z(), 0.04) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(EveryEngine, Terrains, ::testing::ValuesIn(PhysicsEngineNames()));

#ifdef ROBOT3D_HAS_MUJOCO
TEST(TerrainMjcf, AnHfieldWithItsElevationFileOrASlopeBoxLoadsInMujoco) {
  const Model box = Compile(LoadUrdfString(test::BoxUrdf(0.5, 0.1), "box.urdf"));
  MjcfWorld world;
  world.robots = {RobotPlacement::OnGround(box, 0, 0)};
  world.options.arena =
      ParseArena("terrain rough amplitude_m 0.03 cell_m 0.1 size_m 2 seed 7\n", "r.arena");
  const std::string text = WriteMjcf(world);
  EXPECT_NE(text.find("<hfield name=\"terrain\" file=\"terrain.hfield\""), std::string::npos);
  EXPECT_NE(text.find("<geom name=\"terrain\" type=\"hfield\""), std::string::npos);
  const std::vector<MjcfFile> files = MjcfFiles(world);
  ASSERT_EQ(files.size(), 1u);
  // int32 rows, int32 columns, float32 samples
  EXPECT_EQ(files[0].bytes.size(), 8u + 4u * 21 * 21);
  EXPECT_EQ(LoadMjcfReport(text, files).error, "");
  // without its elevation file MuJoCo refuses it
  EXPECT_NE(LoadMjcfReport(text).error, "");
  // a slope: a box, no file
  world.options.arena = ParseArena("terrain slope deg 10\n", "s.arena");
  const std::string slope = WriteMjcf(world);
  EXPECT_NE(slope.find("<geom name=\"terrain\" type=\"box\""), std::string::npos);
  EXPECT_TRUE(MjcfFiles(world).empty());
  EXPECT_EQ(LoadMjcfReport(slope).error, "");
}
#endif

}  // namespace
}  // namespace robot3d
