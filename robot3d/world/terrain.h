#pragma once
// Terrain: a height grid lying on the ground of an arena (the `terrain` line of an arena file,
// docs/robot3d.md "Arena files"). Every kind (rough ground from a seed, a slope, steps, a
// heightfield from a grayscale PNG or a CSV grid) becomes the same grid of samples, and the
// surface between them is the same two triangles per cell for every reader: the engines' ground
// (an ODE triangle mesh, a MuJoCo hfield), the renderer's mesh and HeightAt below.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace robot3d {

/// The sanity limit of a terrain grid: at most this many cells along each axis.
inline constexpr int kMaxTerrainCells = 1024;

struct Terrain {
  std::string kind;  ///< "" (no terrain), "rough", "slope", "steps" or "heightfield"
  int line = 0;      ///< the arena line that made it
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();   ///< m, the sample of least x and y
  Eigen::Vector2d spacing = Eigen::Vector2d::Ones();  ///< m between samples along x and y
  int columns = 0;                                    ///< samples along x (>= 2 when present)
  int rows = 0;                                       ///< samples along y (>= 2 when present)
  /// heights (m, >= 0) rows x columns: row r at y = origin.y + r spacing.y, column c at
  /// x = origin.x + c spacing.x, as heights[r * columns + c]
  std::vector<double> heights;

  bool present() const { return !heights.empty(); }
  double Sample(int column, int row) const {
    return heights[static_cast<std::size_t>(row) * static_cast<std::size_t>(columns) +
                   static_cast<std::size_t>(column)];
  }
  /// m: the grid's full extent along x and y
  Eigen::Vector2d size() const { return {(columns - 1) * spacing.x(), (rows - 1) * spacing.y()}; }
  double Highest() const;  ///< m; 0 without terrain
  double Lowest() const;   ///< m; 0 without terrain

  /// Height (m) of the surface above (x, y): within the grid each cell is two triangles split
  /// along its diagonal from (x0, y0) to (x1, y1) (as MuJoCo splits an hfield's cells); 0 (the
  /// ground) outside the grid and without terrain.
  double HeightAt(const Eigen::Vector2d& point) const;

  /// The highest surface point (m) over the square of half-side `radius` around `centre`;
  /// 0 when the square misses the grid (or there is no terrain).
  double HighestWithin(const Eigen::Vector2d& centre, double radius) const;
};

/// The terrain's surface as triangles (CCW seen from above) plus the skirt: vertical walls
/// from the grid's border down to z = 0, so that the terrain is closed to a robot coming from
/// the flat ground around it. `vertices` gets x, y, z per vertex (m), `indices` three per
/// triangle.
void TerrainTriangles(const Terrain& terrain, std::vector<float>& vertices,
                      std::vector<int>& indices);

/// Rough ground: columns x rows samples `cell` apart from `origin`, each `amplitude` x a
/// uniform draw in [0, 1) from Rng(DeriveSeed(seed, "terrain")), the border samples 0.
Terrain RoughTerrain(const Eigen::Vector2d& origin, double cell, int columns, int rows,
                     double amplitude, std::uint64_t seed);

/// A slope rising along +x from the grid's low-x edge: height tan(degrees) (x - origin.x),
/// sampled kSlopeCell apart or closer (at most kMaxTerrainCells cells a side).
inline constexpr double kSlopeCell = 0.25;  ///< m
Terrain SlopeTerrain(const Eigen::Vector2d& origin, const Eigen::Vector2d& size, double degrees);

/// Steps rising along +x: tread k (from the low-x edge, k = 0, 1, ...) at height k `height`
/// covers x in [origin.x + k depth, origin.x + (k + 1) depth - riser]; each riser climbs
/// within one sample spacing `riser` = depth / ceil(depth / kStepRiser).
inline constexpr double kStepRiser = 0.01;  ///< m, the widest riser of a step
Terrain StepsTerrain(const Eigen::Vector2d& origin, const Eigen::Vector2d& size, double height,
                     double depth);

/// The samples of a grayscale PNG (1 to 16 bits, no alpha; the first image row at +y: a map seen
/// from above) as stored, whatever gamma the file names: each value / its maximum (255 for 8
/// bits and fewer, widened; 65535 for 16), at most kMaxTerrainCells + 1 samples a side (checked
/// before the pixels are read). Returned row 0 first (least y). Throws robot3d::Error naming
/// `path`.
std::vector<double> ReadHeightPng(const std::string& path, int& columns, int& rows);

/// The samples of a CSV grid read from `text` (one line per row, the first at +y; decimal
/// numbers >= 0 separated by commas; `#` lines and blank lines skipped; every row the same
/// length, at most kMaxTerrainCells + 1 rows and columns). Throws robot3d::Error with
/// `path:line` for a bad line.
std::vector<double> ParseHeightCsv(const std::string& text, const std::string& path, int& columns,
                                   int& rows);

}  // namespace robot3d
