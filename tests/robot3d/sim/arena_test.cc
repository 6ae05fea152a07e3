// Arena files: every keyword, errors with file:line, and obstacles that stop
// the organism.

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include <gmock/gmock.h>

#include <gtest/gtest.h>

#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"
#include "robot3d/world/arena.h"

namespace robot3d {
namespace {

using ::testing::HasSubstr;

TEST(ArenaTest, ParsesEveryKeyword) {
  const Arena arena = ParseArena(
      "# an arena\n"
      "ground friction 0.8\n"
      "obstacle_friction 0.4\n"
      "wall 0 0 2 0 0.3 0.02\n"
      "box 1 1 0.2 0.4 0.1 90\n"
      "target goal 3 -1 0.25\n"
      "maze 0 5 0.5 0.2\n"
      "row X.X\n"
      "row ...\n"
      "row XXX\n",
      "a.arena");
  EXPECT_DOUBLE_EQ(arena.ground_friction, 0.8);
  EXPECT_DOUBLE_EQ(arena.obstacle_friction, 0.4);
  ASSERT_EQ(arena.boxes.size(), 2u + 5u);
  const ArenaBox& wall = arena.boxes[0];
  EXPECT_NEAR(wall.center.x(), 1.0, 1e-12);
  EXPECT_NEAR(wall.center.z(), 0.15, 1e-12);
  EXPECT_NEAR(wall.size.x(), 2.02, 1e-12);
  EXPECT_NEAR(arena.boxes[1].yaw, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(arena.boxes[1].center.z(), 0.05, 1e-12);  // rests on the ground
  // maze cells: row 0 at y = 5 - 0.25, row 2 at y = 5 - 1.25
  EXPECT_NEAR(arena.boxes[2].center.x(), 0.25, 1e-12);
  EXPECT_NEAR(arena.boxes[2].center.y(), 4.75, 1e-12);
  EXPECT_NEAR(arena.boxes[6].center.y(), 3.75, 1e-12);
  ASSERT_EQ(arena.targets.size(), 1u);
  EXPECT_TRUE(arena.targets[0].Contains({3.1, -1.1, 0.0}));
  EXPECT_FALSE(arena.targets[0].Contains({3.3, -1.0, 0.0}));
}

TEST(ArenaTest, BadLinesNameFileAndLine) {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"box 1 1 1 1\n", "a.arena:1: box: usage"},
      {"\n\nwall 0 0 0 0 1 1\n", "a.arena:3: wall: the wall's two ends coincide"},
      {"box 0 0 1 -1 1\n", "a.arena:1: box: '-1' must be > 0"},
      {"box 0 0 1 inf 1\n", "not finite"},
      {"target t 0 0 1\ntarget t 1 1 1\n", "a.arena:2: target: duplicate"},
      {"row X\n", "'row' must follow a 'maze'"},
      {"maze 0 0 1 1\nrow XoX\n", "a.arena:2: row"},
      {"lava 1 2\n", "a.arena:1: lava: unknown arena keyword"},
      {"ground friction -1\n", "friction must be >= 0"},
  };
  for (const auto& c : cases) {
    try {
      ParseArena(c.text, "a.arena");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.expected)) << c.text;
    }
  }
  EXPECT_THROW(LoadArenaFile("no/such.arena"), Error);
}

TEST(ArenaTest, ExtentAndClearanceOfObstacles) {
  const Arena empty = ParseArena("", "empty.arena");
  EXPECT_EQ(ArenaExtent(empty, 2.0), Eigen::Vector4d(-2, -2, 2, 2));
  EXPECT_EQ(ObstacleClearance(empty, Eigen::Vector2d(0, 0)),
            std::numeric_limits<double>::infinity());
  // a 1 x 0.5 m box at (2, 0) turned by 90 degrees: it covers x in [1.75, 2.25], y in [-0.5, 0.5]
  const Arena a = ParseArena("box 2 0 1 0.5 0.3 90\ntarget t -1 0 0.25\n", "a.arena");
  const Eigen::Vector4d e = ArenaExtent(a, 0.4);
  EXPECT_NEAR(e[0], -1.25, 1e-12);
  EXPECT_NEAR(e[1], -0.5, 1e-12);
  EXPECT_NEAR(e[2], 2.25, 1e-12);
  EXPECT_NEAR(e[3], 0.5, 1e-12);
  EXPECT_EQ(ArenaExtent(a, 3.0), Eigen::Vector4d(-3, -3, 3, 3));  // at least the square
  EXPECT_NEAR(ObstacleClearance(a, Eigen::Vector2d(1.0, 0.0)), 0.75, 1e-12);
  EXPECT_NEAR(ObstacleClearance(a, Eigen::Vector2d(2.0, 1.5)), 1.0, 1e-12);
  EXPECT_NEAR(ObstacleClearance(a, Eigen::Vector2d(3.25, 1.5)), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(ObstacleClearance(a, Eigen::Vector2d(2.1, 0.4)), 0.0);  // inside
}

TEST(ArenaTest, WallStopsASlidingBox) {
  // gravity tilted by 40 degrees slides a box towards +x into a wall at x = 0.5
  const std::string urdf =
      "<robot name='box'><link name='box'><inertial><mass value='1'/>"
      "<inertia ixx='0.00167' iyy='0.00167' izz='0.00167'/></inertial>"
      "<collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision></link></robot>";
  const Model model = Compile(LoadUrdfString(urdf, "box.urdf"));
  SimOptions options;
  const double a = 40 * std::numbers::pi / 180;
  options.gravity = Eigen::Vector3d(9.81 * std::sin(a), 0, -9.81 * std::cos(a));
  options.arena = ParseArena("ground friction 0.3\nwall 0.51 -1 0.51 1 0.3 0.02\n", "w.arena");
  State state(model, options);
  for (int k = 0; k < 600; ++k) state.Step(0.005);
  ASSERT_FALSE(state.diverged());
  // resting against the wall face at x = 0.5: centre at 0.45
  EXPECT_NEAR(state.kinematics().CenterOfMass(robot3d::RobotId{0}).x(), 0.45, 2e-3);
}

TEST(ArenaTest, ShippedArenasLoadAndHoldTheCaterpillar) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator("models/arenas")) {
    if (entry.path().extension() != ".arena") continue;
    ++files;
    SimOptions options;
    options.arena = LoadArenaFile(entry.path().string());
    State state(model, options);
    // no obstacle covers a module (0.05 m half size) at the spawn pose
    for (int m = 0; m < 5; ++m) {
      const Eigen::Vector3d p =
          state.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{m});
      for (const ArenaBox& box : options.arena.boxes) {
        const Eigen::Vector2d local =
            Eigen::Rotation2Dd(-box.yaw) * Eigen::Vector2d((p - box.center).head<2>());
        const bool inside = std::abs(local.x()) < 0.5 * box.size.x() + 0.05 &&
                            std::abs(local.y()) < 0.5 * box.size.y() + 0.05;
        EXPECT_FALSE(inside) << entry.path() << ": module " << m << " in a box of line "
                             << box.line;
      }
    }
    for (int k = 0; k < 400; ++k) state.Step(0.005);
    EXPECT_FALSE(state.diverged()) << entry.path();
    // it spawned on the terrain and rests on it: every module's centre within its half height
    // (0.05 m) and a little more of the surface under it, not sunk through nor left above
    for (int m = 0; m < 5; ++m) {
      const Eigen::Vector3d p =
          state.kinematics().ModulePosition(robot3d::RobotId{0}, robot3d::ModuleId{m});
      const double above = p.z() - options.arena.terrain.HeightAt(p.head<2>());
      EXPECT_GT(above, 0.0) << entry.path() << ": module " << m;
      EXPECT_LT(above, 0.1) << entry.path() << ": module " << m;
    }
  }
  // boxes, flat, maze, pair, targets, walls; terrain: rough, slope, steps
  EXPECT_EQ(files, 9);
}

}  // namespace
}  // namespace robot3d
