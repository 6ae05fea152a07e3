// Meshes (STL, COLLADA) and robot descriptions shaped like published ones:
// an industrial arm with package:// meshes, a 50-link humanoid tree.

#include <cstdlib>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/common/error.h"
#include "robot3d/model/mesh_loader.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/scene.h"
#include "robot3d/sim/state.h"
#include "tests/common/scratch_dir.h"

namespace robot3d {
namespace {

using ::testing::HasSubstr;

constexpr const char* kArmPackage = "tests/robot3d/data/arm_description";
constexpr const char* kArm = "tests/robot3d/data/arm_description/urdf/arm.urdf";

Eigen::AlignedBox3d Bounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i + 2 < mesh.vertices.size(); i += 3) {
    box.extend(Eigen::Vector3d(mesh.vertices[i], mesh.vertices[i + 1], mesh.vertices[i + 2]));
  }
  return box;
}

TEST(MeshTest, ReadsBinaryStl) {
  // upper_arm_link.stl: a 0.1 x 0.1 x 0.45 m box from z = 0 to 0.45
  const auto mesh = LoadMesh(std::string(kArmPackage) + "/meshes/upper_arm_link.stl",
                             Eigen::Vector3d::Ones(), {});
  EXPECT_EQ(mesh->triangle_count(), 12u);
  const Eigen::AlignedBox3d box = Bounds(*mesh);
  EXPECT_NEAR(box.min().z(), 0.0, 1e-6);
  EXPECT_NEAR(box.max().z(), 0.45, 1e-6);
  EXPECT_NEAR(box.sizes().x(), 0.1, 1e-6);
}

TEST(MeshTest, ColladaUnitsAndScaleAreApplied) {
  // shoulder_link.dae is written in millimetres with <unit meter="0.001">, z up
  const auto dae =
      LoadMesh(std::string(kArmPackage) + "/meshes/shoulder_link.dae", Eigen::Vector3d::Ones(), {});
  const Eigen::AlignedBox3d box = Bounds(*dae);
  EXPECT_NEAR(box.sizes().x(), 0.14, 1e-5);
  EXPECT_NEAR(box.sizes().z(), 0.16, 1e-5);
  const auto scaled = LoadMesh(std::string(kArmPackage) + "/meshes/shoulder_link.stl",
                               Eigen::Vector3d(2, 1, 0.5), {});
  EXPECT_NEAR(Bounds(*scaled).sizes().x(), 0.28, 1e-5);
  EXPECT_NEAR(Bounds(*scaled).sizes().z(), 0.08, 1e-5);
}

TEST(MeshTest, UnreadableMeshIsBadInput) {
  const test_support::ScratchDir scratch("robot3d_mesh_test");
  const std::string path = scratch / "robot3d_not_a_mesh.stl";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("this is not a mesh", f);
    std::fclose(f);
  }
  EXPECT_THROW(LoadMesh(path, Eigen::Vector3d::Ones(), {"x.urdf", 3, "mesh"}), Error);
}

// sine on every joint for `seconds`; returns whether it stayed finite and bounded
bool SimulatesWithoutDiverging(const Model& model, bool sine, double seconds) {
  State state(model);
  for (int k = 0; k < static_cast<int>(seconds / 0.005); ++k) {
    if (sine) {
      for (std::size_t j = 0; j < model.joints.size(); ++j) {
        state.actuators().SetJointTarget(
            robot3d::RobotId{0}, robot3d::JointId{static_cast<int>(j)},
            TravellingSine(static_cast<int>(j), state.time(), 0.6, 0.5, 1.57));
      }
    }
    state.Step(0.005);
  }
  if (state.diverged()) ADD_FAILURE() << state.divergence();
  return !state.diverged();
}

TEST(MeshTest, IndustrialArmWithPackageMeshesLoadsAndSimulates) {
  LoadOptions options;
  options.packages["arm_description"] = kArmPackage;
  const Model model = LoadModel(kArm, options);
  EXPECT_TRUE(model.fixed_to_world);
  EXPECT_EQ(model.joints.size(), 6u);
  EXPECT_EQ(model.bodies.size(), 6u);  // base_link is static on the world
  ASSERT_EQ(model.collisions.size(), 7u);
  EXPECT_EQ(model.collisions[0].shape.type, ShapeType::kMesh);
  EXPECT_NEAR(model.total_mass, 21.05 - 4.0, 1e-9);  // the 4 kg base does not move
  EXPECT_TRUE(SimulatesWithoutDiverging(model, true, 5));
  EXPECT_TRUE(SimulatesWithoutDiverging(model, false, 5));
  // the renderer's view: visual meshes with their triangles
  State state(model);
  const std::vector<SceneGeom> geoms = ListGeoms(state, GeomSet::kVisual);
  ASSERT_EQ(geoms.size(), 7u);
  ASSERT_NE(geoms[2].mesh, nullptr);
  EXPECT_EQ(geoms[2].mesh->triangle_count(), 12u);
  EXPECT_EQ(*geoms[2].module_type, "link");
}

TEST(MeshTest, PackagesResolveThroughRosPackagePath) {
  const std::string parent = std::filesystem::absolute("tests/robot3d/data").string();
  setenv("ROS_PACKAGE_PATH", parent.c_str(), 1);
  EXPECT_EQ(LoadModel(kArm).joints.size(), 6u);
  unsetenv("ROS_PACKAGE_PATH");
  try {
    LoadModel(kArm);
    FAIL() << "loaded without the package";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("arm.urdf:"));
    EXPECT_THAT(e.what(), HasSubstr("link 'base_link'/collision/geometry/mesh"));
    EXPECT_THAT(e.what(), HasSubstr("package://arm_description/meshes/base_link.stl"));
  }
}

TEST(MeshTest, FiftyLinkHumanoidLoadsAndSimulates) {
  const Model model = LoadModel("tests/robot3d/data/humanoid50.urdf");
  EXPECT_EQ(model.links.size(), 50u);
  EXPECT_EQ(model.bodies.size(), 48u);  // the toes fuse into the feet
  EXPECT_EQ(model.joints.size(), 47u);
  EXPECT_FALSE(model.fixed_to_world);
  EXPECT_TRUE(SimulatesWithoutDiverging(model, true, 5));
  EXPECT_TRUE(SimulatesWithoutDiverging(model, false, 5));
}

}  // namespace
}  // namespace robot3d
