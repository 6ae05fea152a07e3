#pragma once
// Read access for drawing a State: every geom of every robot with its shape,
// size, world pose, robot index, module id and module type, and the arena (walls, boxes, maze
// cells, target zones). The renderer (robot3d/render) calls this once per frame.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "robot3d/sim/state.h"

namespace robot3d {

enum class GeomSet {
  kVisual,     ///< <visual> elements (links without any use their <collision>)
  kCollision,  ///< <collision> elements, as simulated
};

struct SceneGeom {
  ShapeType type = ShapeType::kBox;
  Eigen::Vector3d size =
      Eigen::Vector3d::Zero();         ///< as Shape::size (box edges, radius, length, scale)
  const TriangleMesh* mesh = nullptr;  ///< triangles (already scaled) for kMesh; owned by the Model
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< geom frame in the world
  int robot = 0;                             ///< robot of the world (0..State::robots()-1)
  int link = -1;                             ///< index into that robot's Model::links
  int module = -1;                           ///< index into its Model::modules (-1: none)
  const std::string* module_type = nullptr;  ///< "backbone", "scout", "activewheel", "link"
};

/// Fills `out` (cleared first) with the geoms of `set` of every robot at the state's current
/// pose, robot by robot (robot 0 first), each with its robot index.
void ListGeoms(const State& state, GeomSet set, std::vector<SceneGeom>& out);

/// Same, returning a new vector.
std::vector<SceneGeom> ListGeoms(const State& state, GeomSet set = GeomSet::kVisual);

/// The arena the state was built with (boxes include walls and maze cells).
inline const Arena& SceneArena(const State& state) { return state.options().arena; }

}  // namespace robot3d
