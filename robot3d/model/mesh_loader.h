#pragma once
// Triangle meshes (STL, COLLADA/DAE, OBJ, ...) read through assimp.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "robot3d/common/error.h"
#include "robot3d/model/robot_spec.h"

namespace robot3d {

/// Reads every mesh of the file, with the node transforms applied, scaled by
/// `scale` per axis. Throws robot3d::Error at `where` when the file is
/// missing, unreadable or holds no triangles.
std::shared_ptr<const TriangleMesh> LoadMesh(const std::string& path, const Eigen::Vector3d& scale,
                                             const SourceLocation& where);

}  // namespace robot3d
