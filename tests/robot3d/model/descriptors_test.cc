// Morphology descriptors (robot3d/model/descriptors.h) against values worked
// out by hand for the shipped morphologies and for small plain URDFs. Module
// positions are the centres of the modules' collision boxes; a Backbone is a
// 0.1 m cube (two 0.048 m halves, a 4 mm gap) of 0.6 kg with four ports, and
// its left and right ports sit 0.026 m in front of its centre.

#include <cmath>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "robot3d/common/error.h"
#include "robot3d/model/descriptors.h"
#include "robot3d/model/model.h"
#include "robot3d/model/urdf_loader.h"

namespace robot3d {
namespace {

// every descriptor to 1e-6, in the documented order: the counts (modules, moving_joints,
// joints_pitch, joints_yaw, joints_roll, joints_prismatic, mass_kg), the box (bbox_x_m,
// bbox_y_m, bbox_z_m) and the measures (branching, limbs, length_of_limbs, coverage,
// proportion, symmetry, size)
void ExpectDescriptors(const Model& model, const std::vector<double>& counts,
                       const std::vector<double>& box, const std::vector<double>& measures) {
  static const char* const kNames[] = {
      "modules",          "moving_joints", "joints_pitch",    "joints_yaw", "joints_roll",
      "joints_prismatic", "mass_kg",       "bbox_x_m",        "bbox_y_m",   "bbox_z_m",
      "branching",        "limbs",         "length_of_limbs", "coverage",   "proportion",
      "symmetry",         "size"};
  std::vector<double> expected = counts;
  expected.insert(expected.end(), box.begin(), box.end());
  expected.insert(expected.end(), measures.begin(), measures.end());
  const MorphologyDescriptors d = Describe(model);
  ASSERT_EQ(d.values.size(), std::size(kNames));
  ASSERT_EQ(expected.size(), std::size(kNames));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(d.values[i].first, kNames[i]);
    EXPECT_NEAR(d.values[i].second, expected[i], 1e-6) << kNames[i];
  }
}

// a plain-URDF link of 0.5 kg with a 0.1 m cube (or `geometry`) at its origin
std::string Link(const std::string& name,
                 const std::string& geometry = "<box size=\"0.1 0.1 0.1\"/>") {
  std::string link = "<link name=\"" + name +
                     "\"><inertial><mass value=\"0.5\"/>"
                     "<inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" "
                     "iyz=\"0\"/></inertial>";
  if (!geometry.empty()) link += "<collision><geometry>" + geometry + "</geometry></collision>";
  return link + "</link>";
}

std::string Joint(const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& xyz, const std::string& axis) {
  return "<joint name=\"" + parent + "_" + child + "\" type=\"" + type + "\"><parent link=\"" +
         parent + "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\"/><axis xyz=\"" +
         axis + "\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
}

Model Plain(const std::string& body) {
  return Compile(LoadUrdfString("<robot name=\"plain\">" + body + "</robot>", "plain.urdf"));
}

TEST(DescriptorsTest, CaterpillarIsAChainOfFiveBackbones) {
  // m0..m4 along -x at x = 0, -0.1, ..., -0.4; every hinge about world y.
  // branching: no module has 3 neighbours -> 0.
  // limbs: m0, m4 of at most 5 - ceil((5 - 2) / (4 - 1)) = 4 -> 0.5.
  // length_of_limbs: m1, m2, m3 of 5 - 2 = 3 -> 1.
  // box 0.5 x 0.1 x 0.1 holds five 0.1 m cubes: coverage 1; proportion 0.1 / 0.5.
  // symmetry: the plane x = -0.2 holds m2 and mirrors m0 <-> m4, m1 <-> m3: 4 / 4.
  ExpectDescriptors(LoadModel("morphologies/caterpillar.urdf"), {5, 5, 5, 0, 0, 0, 3.0},
                    {0.5, 0.1, 0.1}, {0, 0.5, 1, 1, 0.2, 1, 0.05});
}

TEST(DescriptorsTest, SnakeAlternatesPitchAndYaw) {
  // eight Backbones along -x, each turned 90 deg about x against the previous one:
  // m0, m2, m4, m6 hinge about y, m1, m3, m5, m7 about z.
  // limbs: 2 of 8 - ceil(6 / 3) = 6; length_of_limbs: 6 of 6; proportion 0.1 / 0.8.
  // symmetry: the plane x = -0.35 mirrors m_k <-> m_(7-k): 8 / 8.
  ExpectDescriptors(LoadModel("morphologies/snake.urdf"), {8, 8, 4, 4, 0, 0, 4.8}, {0.8, 0.1, 0.1},
                    {0, 1.0 / 3.0, 1, 1, 0.125, 1, 0.08});
}

TEST(DescriptorsTest, CrossHasFourLimbs) {
  // c at 0; front (0.1, 0), back (-0.1, 0), left (0.026, 0.1), right (0.026, -0.1).
  // The left and right limbs face along y, so their hinges turn about world x: 2 roll.
  // branching: c (4 neighbours) of floor((5 - 2) / 2) = 1 -> 1; limbs: 4 of 4 -> 1;
  // length_of_limbs: 0 of 3.
  // box x: -0.15..0.15, y: -0.15..0.15, z 0.1: coverage 5 cubes / 9 cubes.
  // symmetry: the plane y = 0 holds c, front, back and mirrors left <-> right: 2 / 2.
  ExpectDescriptors(LoadModel("morphologies/cross.urdf"), {5, 5, 3, 0, 2, 0, 3.0}, {0.3, 0.3, 0.1},
                    {1, 1, 0, 5.0 / 9.0, 1, 1, 0.05});
}

TEST(DescriptorsTest, TShapeBranchesOffCentre) {
  // bar a0 (0, 0), a1 (-0.1, 0), a2 (-0.2, 0); stem b0 (-0.074, 0.1), b1 (-0.074, 0.2) on
  // a1's left port; the stem's hinges turn about world x.
  // branching: a1 of 1; limbs: a0, a2, b1 of 4; length_of_limbs: b0 of 3.
  // box x: -0.25..0.05, y: -0.05..0.25: coverage 5 / 9.
  // symmetry: the plane x = -0.1 holds a1 and mirrors a0 <-> a2, but the stem lies 0.026 m
  // off it: 2 / 4. The plane y = 0.1 holds b0 and mirrors nothing: 0 / 4.
  ExpectDescriptors(LoadModel("morphologies/t_shape.urdf"), {5, 5, 3, 0, 2, 0, 3.0},
                    {0.3, 0.3, 0.1}, {1, 0.75, 1.0 / 3.0, 5.0 / 9.0, 1, 0.5, 0.05});
}

TEST(DescriptorsTest, HexapodIsASpineWithSixLegs) {
  // spine s0 (0, 0), s1 (-0.1, 0), s2 (-0.2, 0); legs at (x_s + 0.026, +-0.1), turned
  // 90 deg about y so that their hinges turn about world z: 6 yaw.
  // branching: s0, s2 (3 neighbours) and s1 (4) of floor((9 - 2) / 2) = 3 -> 1.
  // limbs: 6 legs of 9 - ceil(7 / 3) = 6 -> 1; length_of_limbs: 0 of 7.
  // box x: -0.25..0.076 (l0 reaches 0.026 + 0.05), y: -0.15..0.15: 0.326 x 0.3 x 0.1;
  // coverage 9 x 0.001 / 0.00978 = 0.3 / 0.326; proportion 0.3 / 0.326.
  // symmetry: the plane y = 0 holds the spine and mirrors l_k <-> r_k: 6 / 6.
  ExpectDescriptors(LoadModel("morphologies/hexapod.urdf"), {9, 9, 3, 6, 0, 0, 5.4},
                    {0.326, 0.3, 0.1}, {1, 1, 0, 0.3 / 0.326, 0.3 / 0.326, 1, 0.09});
}

TEST(DescriptorsTest, PlainChainOfThreeLinks) {
  // l0 (0, 0), l1 (0.1, 0) yawing, l2 (0.2, 0) pitching; each link a module, no ports, so
  // a module may have any number of neighbours (here at most 2).
  // branching: none possible (floor((3 - 2) / 2) = 0) -> 0; limbs: l0, l2 of 3 - 1 = 2;
  // length_of_limbs: l1 of 1. Box 0.3 x 0.1 x 0.1: coverage 1, proportion 1/3.
  // symmetry: the plane x = 0.1 holds l1 and mirrors l0 <-> l2: 2 / 2.
  const Model model = Plain(Link("l0") + Link("l1") + Link("l2") +
                            Joint("revolute", "l0", "l1", "0.1 0 0", "0 0 1") +
                            Joint("revolute", "l1", "l2", "0.1 0 0", "0 1 0"));
  ExpectDescriptors(model, {3, 2, 1, 1, 0, 0, 1.5}, {0.3, 0.1, 0.1},
                    {0, 1, 1, 1, 1.0 / 3.0, 1, 0.03});
}

TEST(DescriptorsTest, PlainStarOfFourLinks) {
  // c (0, 0) with arms px (0.1, 0) rolling, py (0, 0.1) yawing (continuous), ny (0, -0.1)
  // sliding along z (prismatic: counted apart from the rotations).
  // branching: c (3 neighbours) of floor((4 - 2) / 2) = 1 -> 1; limbs: 3 of
  // 4 - ceil(2 / (3 - 1)) = 3 -> 1; length_of_limbs: 0 of 2.
  // box x: -0.05..0.15, y: -0.15..0.15: 0.2 x 0.3 x 0.1; coverage 0.004 / 0.006; proportion 2/3.
  // symmetry: the plane y = 0 holds c and px and mirrors py <-> ny: 2 / 2.
  const Model model = Plain(Link("c") + Link("px") + Link("py") + Link("ny") +
                            Joint("revolute", "c", "px", "0.1 0 0", "1 0 0") +
                            Joint("continuous", "c", "py", "0 0.1 0", "0 0 1") +
                            Joint("prismatic", "c", "ny", "0 -0.1 0", "0 0 1"));
  ExpectDescriptors(model, {4, 3, 0, 1, 1, 1, 2.0}, {0.2, 0.3, 0.1},
                    {1, 1, 0, 2.0 / 3.0, 2.0 / 3.0, 1, 0.04});
}

TEST(DescriptorsTest, PlainLShapedChainIsPartlySymmetric) {
  // l0 (0, 0), l1 (0.1, 0), l2 (0.1, 0.1); box 0.2 x 0.2 x 0.1 centred at (0.05, 0.05).
  // coverage 0.003 / 0.004. symmetry: the plane x = 0.05 mirrors l0 <-> l1 but not l2 (2 / 3);
  // the plane y = 0.05 mirrors l1 <-> l2 but not l0 (2 / 3); diagonal planes are not tried.
  const Model model = Plain(Link("l0") + Link("l1") + Link("l2") +
                            Joint("revolute", "l0", "l1", "0.1 0 0", "0 1 0") +
                            Joint("revolute", "l1", "l2", "0 0.1 0", "0 1 0"));
  ExpectDescriptors(model, {3, 2, 2, 0, 0, 0, 1.5}, {0.2, 0.2, 0.1},
                    {0, 1, 1, 0.75, 1, 2.0 / 3.0, 0.03});
}

TEST(DescriptorsTest, SingleLinkIsDefined) {
  // one module without neighbours: every graph measure has a zero maximum -> 0; its box
  // fills the bounding box (coverage 1, proportion 1); it lies on every plane (symmetry 0).
  ExpectDescriptors(Plain(Link("only")), {1, 0, 0, 0, 0, 0, 0.5}, {0.1, 0.1, 0.1},
                    {0, 0, 0, 1, 1, 0, 0.01});
  // without collision geometry the box is empty: coverage and proportion are 0, never NaN
  const MorphologyDescriptors bare = Describe(Plain(Link("only", "")));
  for (const char* name :
       {"bbox_x_m", "bbox_y_m", "bbox_z_m", "coverage", "proportion", "symmetry"})
    EXPECT_EQ(bare.Get(name), 0.0) << name;
}

TEST(DescriptorsTest, OverlappingModulesFillTheirUnionOnce) {
  // cubes at (0, 0, 0) and (0.05, 0, 0.05) overlap in 0.05 x 0.1 x 0.05: union
  // 0.002 - 0.00025 = 0.00175 in a 0.15 x 0.1 x 0.15 box -> coverage 7/9
  const Model model =
      Plain(Link("a") + Link("b") + Joint("revolute", "a", "b", "0.05 0 0.05", "0 1 0"));
  EXPECT_NEAR(Describe(model).Get("coverage"), 7.0 / 9.0, 1e-9);
}

TEST(DescriptorsTest, BoxesOfCylindersAndSpheres) {
  // a cylinder (r 0.05, length 0.2) turned about x lies along y: x, z -0.05..0.05,
  // y -0.1..0.1; a sphere (r 0.03) at (0.2, 0, 0) reaches x = 0.23
  const Model model = Plain(
      "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" "
      "izz=\"0.01\" "
      "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
      "<collision><origin rpy=\"1.5707963267948966 0 0\"/><geometry><cylinder radius=\"0.05\" "
      "length=\"0.2\"/></geometry></collision>"
      "<collision><origin xyz=\"0.2 0 0\"/><geometry><sphere "
      "radius=\"0.03\"/></geometry></collision>"
      "</link>");
  const MorphologyDescriptors d = Describe(model);
  EXPECT_NEAR(d.Get("bbox_x_m"), 0.28, 1e-9);
  EXPECT_NEAR(d.Get("bbox_y_m"), 0.2, 1e-9);
  EXPECT_NEAR(d.Get("bbox_z_m"), 0.1, 1e-9);
}

TEST(DescriptorsTest, BoxesOfMeshes) {
  // upper_arm_link.stl is a 0.1 x 0.1 x 0.45 m box from z = 0 to 0.45; turned +90 deg about
  // y it runs along x: 0.45 x 0.1 x 0.1 (the stated 1e-6 m accuracy of the STL's floats)
  const std::string xml =
      "<robot name=\"mesh\"><link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" "
      "iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><origin "
      "rpy=\"0 1.5707963267948966 0\"/><geometry><mesh filename=\"../meshes/upper_arm_link.stl\"/>"
      "</geometry></collision></link></robot>";
  const MorphologyDescriptors d =
      Describe(Compile(LoadUrdfString(xml, "tests/robot3d/data/arm_description/urdf/mesh.urdf")));
  EXPECT_NEAR(d.Get("bbox_x_m"), 0.45, 1e-6);
  EXPECT_NEAR(d.Get("bbox_y_m"), 0.1, 1e-6);
  EXPECT_NEAR(d.Get("bbox_z_m"), 0.1, 1e-6);
}

TEST(DescriptorsTest, RatiosStayInTheUnitIntervalForEveryShippedModel) {
  const char* ratios[] = {"branching", "limbs", "length_of_limbs", "coverage", "proportion",
                          "symmetry",  "size"};
  for (const char* file :
       {"morphologies/caterpillar.urdf", "morphologies/snake.urdf", "morphologies/cross.urdf",
        "morphologies/t_shape.urdf", "morphologies/hexapod.urdf", "models/backbone.urdf",
        "models/scout.urdf", "models/activewheel.urdf", "tests/robot3d/data/humanoid50.urdf",
        "tests/robot3d/data/chain7.urdf"}) {
    const MorphologyDescriptors d = Describe(LoadModel(file));
    for (const auto& [name, value] : d.values)
      EXPECT_TRUE(std::isfinite(value)) << file << " " << name;
    for (const char* name : ratios) {
      EXPECT_GE(d.Get(name), 0.0) << file << " " << name;
      EXPECT_LE(d.Get(name), 1.0) << file << " " << name;
    }
  }
}

TEST(DescriptorsTest, UnknownNameIsAnError) {
  EXPECT_THROW(Describe(Plain(Link("only"))).Get("wingspan"), Error);
}

// the descriptors are near-linear in the modules: a diagonal chain of 10,000 boxes (as many
// distinct x and y faces as boxes, so visiting every ground cell would take 10^8 cells)
TEST(DescriptorsTest, ADiagonalChainOfTenThousandLinksIsDescribedExactly) {
  constexpr int kLinks = 10000;
  std::string xml = "<robot name='diagonal'>";
  for (int i = 0; i < kLinks; ++i) {
    xml += "<link name='l" + std::to_string(i) +
           "'><inertial><mass value='0.1'/><inertia ixx='1e-4' iyy='1e-4' izz='1e-4'/>"
           "</inertial><collision><geometry><box size='0.09 0.05 0.05'/></geometry>"
           "</collision></link>";
  }
  for (int i = 1; i < kLinks; ++i) {
    xml += "<joint name='j" + std::to_string(i) + "' type='fixed'><parent link='l" +
           std::to_string(i - 1) + "'/><child link='l" + std::to_string(i) +
           "'/><origin xyz='0.1 0.1 0'/></joint>";
  }
  const MorphologyDescriptors d = Describe(Compile(LoadUrdfString(xml + "</robot>", "d.urdf")));
  const double x = 0.1 * (kLinks - 1) + 0.09, y = 0.1 * (kLinks - 1) + 0.05;
  EXPECT_NEAR(d.Get("bbox_x_m"), x, 1e-9);
  EXPECT_NEAR(d.Get("bbox_y_m"), y, 1e-9);
  // the boxes do not overlap: their union is their total volume
  EXPECT_NEAR(d.Get("coverage"), kLinks * 0.09 * 0.05 * 0.05 / (x * y * 0.05), 1e-12);
  // mirrored across x = centre a diagonal box lands on no box; the chain is symmetric about
  // neither vertical plane
  EXPECT_EQ(d.Get("symmetry"), 0.0);
}

}  // namespace
}  // namespace robot3d
