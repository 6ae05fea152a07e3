// Terrain lines of arena files (docs/robot3d.md, "Arena files"): each generator's heights
// against its analytic surface, a CSV grid's and a PNG's samples and the triangles between
// them, the same seed giving the same rough ground, and hostile lines refused with file:line.

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>

#include "robot3d/common/error.h"
#include "robot3d/world/arena.h"
#include "tests/common/scratch_dir.h"

namespace robot3d {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text, const std::string& file = "t.arena") {
  try {
    ParseArena(text, file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(TerrainTest, SlopeRisesAtTanThetaFromItsFoot) {
  // 4 m x 2 m centred at (2, 0): the foot at x = 0
  const Terrain t = ParseArena("terrain slope deg 10 size_m 4 2 center_m 2 0\n", "s.arena").terrain;
  ASSERT_TRUE(t.present());
  EXPECT_EQ(t.kind, "slope");
  const double tan10 = std::tan(10 * std::numbers::pi / 180);
  for (double x : {0.0, 0.37, 1.0, 2.5, 3.99})
    for (double y : {-0.9, 0.0, 0.6}) EXPECT_NEAR(t.HeightAt({x, y}), tan10 * x, 1e-12) << x;
  // the ground around it
  EXPECT_EQ(t.HeightAt({-0.1, 0.0}), 0.0);
  EXPECT_EQ(t.HeightAt({1.0, 1.1}), 0.0);
  EXPECT_NEAR(t.Highest(), tan10 * 4, 1e-12);
}

TEST(TerrainTest, StepsAreFlatTreadsOfKTimesTheirHeight) {
  const Terrain t =
      ParseArena("terrain steps height_m 0.03 depth_m 0.3 size_m 3 1 center_m 1.5 0\n", "s.arena")
          .terrain;
  ASSERT_TRUE(t.present());
  // tread k covers [0.3 k, 0.3 (k + 1) - riser] at 0.03 k; risers at most kStepRiser wide
  EXPECT_LE(t.spacing.x(), kStepRiser + 1e-12);
  for (int k = 0; k < 10; ++k) {
    for (double f : {0.05, 0.5, 0.95}) {
      const double x = 0.3 * k + f * (0.3 - t.spacing.x());
      EXPECT_NEAR(t.HeightAt({x, 0.2}), 0.03 * k, 1e-12) << "tread " << k << " at " << x;
    }
  }
}

TEST(TerrainTest, CsvGridIsItsSamplesAndPlanarTrianglesBetween) {
  test_support::ScratchDir dir("terrain_csv");
  // the first line is the far edge (+y); columns run along +x
  Write(dir / "grid.csv", "# heights\n0,1,2\n0,0.5,1\n\n0,0,0\n");
  Write(dir / "t.arena", "terrain heightfield grid.csv size_m 2 2 height_m 0.5\n");
  const Terrain t = LoadArenaFile(dir / "t.arena").terrain;
  ASSERT_EQ(t.columns, 3);
  ASSERT_EQ(t.rows, 3);
  // centred at the origin: samples at x, y in {-1, 0, 1}, row 0 at y = -1
  EXPECT_DOUBLE_EQ(t.HeightAt({-1, -1}), 0.0);
  EXPECT_DOUBLE_EQ(t.HeightAt({1, 1}), 1.0);   // 2 x 0.5
  EXPECT_DOUBLE_EQ(t.HeightAt({0, 0}), 0.25);  // 0.5 x 0.5
  EXPECT_DOUBLE_EQ(t.HeightAt({1, 0}), 0.5);
  // at a cell's centre: the mean of its diagonal's ends (-1,-1)..(0,0) etc.
  EXPECT_DOUBLE_EQ(t.HeightAt({-0.5, -0.5}), 0.5 * (0.0 + 0.25));
  EXPECT_DOUBLE_EQ(t.HeightAt({0.5, 0.5}), 0.5 * (0.25 + 1.0));
  // within a triangle the plane through its corners: below the diagonal of the cell
  // (0..1, 0..1): corners (0,0)=0.25, (1,0)=0.5, (1,1)=1.0
  EXPECT_DOUBLE_EQ(t.HeightAt({0.75, 0.25}), 0.25 + 0.25 * 0.75 + 0.5 * 0.25);
  // a planar grid is its plane everywhere, at cell centres and between
  Write(dir / "plane.csv", "0.4,0.5,0.6\n0.2,0.3,0.4\n0,0.1,0.2\n");
  Write(dir / "p.arena", "terrain heightfield plane.csv size_m 2 2\n");
  const Terrain p = LoadArenaFile(dir / "p.arena").terrain;
  for (double x : {-0.75, -0.25, 0.25, 0.75})
    for (double y : {-0.75, -0.25, 0.25, 0.75})
      EXPECT_NEAR(p.HeightAt({x, y}), 0.1 * (x + 1) + 0.2 * (y + 1), 1e-12) << x << "," << y;
}

TEST(TerrainTest, PngGrayIsItsValueOverTheMaximumTimesHeight) {
  test_support::ScratchDir dir("terrain_png");
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = 2;
  image.height = 2;
  image.format = PNG_FORMAT_GRAY;
  const png_byte pixels[4] = {0, 51, 255, 102};  // top row (+y) first
  ASSERT_NE(png_image_write_to_file(&image, (dir / "h.png").c_str(), 0, pixels, 0, nullptr), 0);
  Write(dir / "t.arena", "terrain heightfield h.png size_m 1 1 height_m 0.2 center_m 0.5 0.5\n");
  const Terrain t = LoadArenaFile(dir / "t.arena").terrain;
  EXPECT_DOUBLE_EQ(t.HeightAt({0, 1}), 0.0);
  EXPECT_DOUBLE_EQ(t.HeightAt({1, 1}), 0.2 * 51 / 255);
  EXPECT_DOUBLE_EQ(t.HeightAt({0, 0}), 0.2);
  EXPECT_DOUBLE_EQ(t.HeightAt({1, 0}), 0.2 * 102 / 255);
  // 16 bits as stored (this writer names a linear gamma: the samples are not converted by it)
  image.format = PNG_FORMAT_LINEAR_Y;
  const png_uint_16 deep[4] = {0, 65535, 32768, 1000};
  ASSERT_NE(png_image_write_to_file(&image, (dir / "d.png").c_str(), 0, deep, 0, nullptr), 0);
  Write(dir / "d.arena", "terrain heightfield d.png size_m 1 1 height_m 2 center_m 0.5 0.5\n");
  const Terrain d = LoadArenaFile(dir / "d.arena").terrain;
  EXPECT_DOUBLE_EQ(d.HeightAt({1, 1}), 2.0);
  EXPECT_DOUBLE_EQ(d.HeightAt({0, 0}), 2.0 * 32768 / 65535);
  EXPECT_DOUBLE_EQ(d.HeightAt({1, 0}), 2.0 * 1000 / 65535);
  // a colour image is refused
  image.format = PNG_FORMAT_RGB;
  const png_byte rgb[12] = {};
  ASSERT_NE(png_image_write_to_file(&image, (dir / "c.png").c_str(), 0, rgb, 0, nullptr), 0);
  Write(dir / "c.arena", "terrain heightfield c.png size_m 1 1 height_m 0.2\n");
  EXPECT_THAT(ErrorOf("terrain heightfield c.png size_m 1 1 height_m 0.2\n", dir / "c.arena"),
              HasSubstr("c.arena:1: terrain: cannot read the heightfield PNG"));
  // one wider than 1025 samples is refused from its header
  image.format = PNG_FORMAT_GRAY;
  image.width = 2000;
  const std::vector<png_byte> wide(2000 * 2, 7);
  ASSERT_NE(png_image_write_to_file(&image, (dir / "w.png").c_str(), 0, wide.data(), 0, nullptr),
            0);
  EXPECT_THAT(ErrorOf("terrain heightfield w.png size_m 1 1 height_m 0.2\n", dir / "w.arena"),
              HasSubstr("w.arena:1: terrain: cannot read the heightfield PNG '" + (dir / "w.png") +
                        "': 2000 x 2 pixels: from 2 to 1025 a side"));
}

TEST(TerrainTest, RoughGroundIsTheSameForTheSameSeed) {
  const auto rough = [](int seed) {
    return ParseArena("terrain rough amplitude_m 0.03 cell_m 0.1 size_m 2 seed " +
                          std::to_string(seed) + "\n",
                      "r.arena")
        .terrain;
  };
  const Terrain a = rough(7), b = rough(7), c = rough(8);
  ASSERT_EQ(a.columns, 21);
  ASSERT_EQ(a.rows, 21);
  EXPECT_EQ(a.heights, b.heights);
  EXPECT_NE(a.heights, c.heights);
  // every sample within [0, amplitude), the border 0 (level with the ground around it)
  for (double h : a.heights) {
    EXPECT_GE(h, 0.0);
    EXPECT_LT(h, 0.03);
  }
  for (int k = 0; k < a.columns; ++k) {
    EXPECT_EQ(a.Sample(k, 0), 0.0);
    EXPECT_EQ(a.Sample(k, a.rows - 1), 0.0);
    EXPECT_EQ(a.Sample(0, k), 0.0);
  }
  // the grid is centred: samples from -1 to 1
  EXPECT_DOUBLE_EQ(a.origin.x(), -1.0);
}

TEST(TerrainTest, HighestWithinCoversTheSquare) {
  const Terrain t = ParseArena("terrain slope deg 10 size_m 4 4\n", "s.arena").terrain;
  const double tan10 = std::tan(10 * std::numbers::pi / 180);
  // a slope's highest point over a square is at its +x edge
  EXPECT_NEAR(t.HighestWithin({0, 0}, 0.1), tan10 * 2.1, 1e-12);
  EXPECT_NEAR(t.HighestWithin({1.95, 0}, 0.1), tan10 * 4, 1e-12);
  EXPECT_EQ(t.HighestWithin({5, 0}, 0.1), 0.0);
  EXPECT_EQ(Terrain().HighestWithin({0, 0}, 1.0), 0.0);
}

TEST(TerrainTest, TrianglesCloseTheSurfaceWithASkirt) {
  const Terrain t = ParseArena("terrain slope deg 10 size_m 4 4\n", "s.arena").terrain;
  std::vector<float> vertices;
  std::vector<int> indices;
  TerrainTriangles(t, vertices, indices);
  // 16 x 16 cells of 0.25 m, two triangles each; the skirt: two triangles per border edge of
  // the +x side and the two sides along x; the foot's edges are level with the ground: none
  ASSERT_EQ(t.columns, 17);
  EXPECT_EQ(indices.size() / 3, 512u + 32u + 64u);
  // every surface triangle faces up
  for (int k = 0; k < 512; ++k) {
    Eigen::Vector3d p[3];
    for (int i = 0; i < 3; ++i) {
      const auto v = static_cast<std::size_t>(indices[3 * k + i]) * 3;
      p[i] = Eigen::Vector3d(vertices[v], vertices[v + 1], vertices[v + 2]);
    }
    EXPECT_GT((p[1] - p[0]).cross(p[2] - p[0]).z(), 0.0);
  }
}

TEST(TerrainTest, HostileLinesAreRefusedWithFileAndLine) {
  test_support::ScratchDir dir("terrain_bad");
  Write(dir / "nan.csv", "0,1\nnan,0\n");
  Write(dir / "short.csv", "0,1,2\n0,1\n");
  Write(dir / "word.csv", "0,1\n0,x1\n");
  Write(dir / "neg.csv", "0,1\n0,-1\n");
  Write(dir / "flat.csv", "0,0\n0,0\n");
  Write(dir / "one.csv", "0,1,2\n");
  std::string wide;
  for (int k = 0; k < 1100; ++k) wide += k ? ",1" : "0";
  Write(dir / "wide.csv", wide + "\n" + wide + "\n");
  Write(dir / "bad.png", "not a png");
  const std::string arena = dir / "t.arena";
  const struct {
    std::string text;
    std::string expected;
  } cases[] = {
      {"terrain\n", "t.arena:1: terrain: usage: terrain rough|slope|steps|heightfield"},
      {"terrain hills\n", "t.arena:1: terrain: unknown terrain kind 'hills'"},
      {"terrain slope\n", "t.arena:1: terrain: 'deg' is required"},
      {"terrain slope deg nan\n", "t.arena:1: terrain: 'nan' is not finite"},
      {"terrain slope deg 10 seed 3\n", "'seed' is no key of a slope terrain"},
      {"terrain slope deg 10 deg 11\n", "t.arena:1: terrain: 'deg' given twice"},
      {"terrain slope deg 85\n", "a slope of at most 80 degrees"},
      {"terrain slope deg 10 size_m\n", "'size_m' needs a value"},
      {"terrain slope deg 10 size_m 0 1\n", "'0' must be > 0"},
      {"terrain slope deg 80 size_m 9999\n", "the terrain rises to"},
      {"terrain rough amplitude_m 0.1 cell_m 0.001 size_m 10000 10000\n",
       "t.arena:1: terrain: the grid would have 10000000 cells along x: at most 1024"},
      {"terrain rough amplitude_m 0.1 size_m 1e9\n", "outside the sanity range"},
      {"terrain rough amplitude_m 0.1 seed -1\n", "seed '-1' is not an integer"},
      {"terrain rough amplitude_m 0.1 seed 99999999999999999999999\n", "is not an integer"},
      {"terrain steps height_m 0.03 depth_m 5 size_m 4\n", "step depth is larger"},
      {"terrain steps height_m 0.03 depth_m 0.3 size_m 100\n", "cells along x: at most 1024"},
      {"terrain slope deg 10\nterrain slope deg 5\n",
       "t.arena:2: terrain: a second 'terrain' line (the first is line 1)"},
      {"terrain heightfield missing.png size_m 1 1 height_m 1\n",
       "t.arena:1: terrain: cannot read the heightfield PNG"},
      {"terrain heightfield missing.csv size_m 1 1\n", "t.arena:1: terrain: "},
      {"terrain heightfield bad.png size_m 1 1 height_m 1\n",
       "t.arena:1: terrain: cannot read the heightfield PNG"},
      {"terrain heightfield h.tif size_m 1 1\n", "neither a .png nor a .csv"},
      {"terrain heightfield h.png size_m 1 1\n", "'height_m' is required for a PNG"},
      {"terrain heightfield nan.csv size_m 1 1\n", "nan.csv:2: terrain: 'nan' is not finite"},
      {"terrain heightfield short.csv size_m 1 1\n",
       "short.csv:2: terrain: 2 values, but the first row (line 1) has 3"},
      {"terrain heightfield word.csv size_m 1 1\n",
       "word.csv:2: terrain: value 2: 'x1' is not a decimal number"},
      {"terrain heightfield neg.csv size_m 1 1\n", "neg.csv:2: terrain: '-1' is outside [0, 1e4]"},
      {"terrain heightfield flat.csv size_m 1 1\n", "t.arena:1: terrain: every sample"},
      {"terrain heightfield one.csv size_m 1 1\n", "one.csv:1: terrain: a grid needs at least 2"},
      {"terrain heightfield wide.csv size_m 1 1\n",
       "wide.csv:1: terrain: more than 1025 values in a row"},
  };
  for (const auto& c : cases) {
    const std::string message = ErrorOf(c.text, arena);
    EXPECT_THAT(message, HasSubstr(c.expected)) << c.text;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace robot3d
