#include "robot3d/model/mesh_loader.h"

#include <cmath>
#include <filesystem>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

namespace robot3d {
namespace {

// appends the meshes of `node` and its children, transformed to the file frame
void AppendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size() / 3);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices.push_back(static_cast<float>(p.x * scale.x()));
      out.vertices.push_back(static_cast<float>(p.y * scale.y()));
      out.vertices.push_back(static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (int k = 0; k < 3; ++k) out.indices.push_back(base + static_cast<int>(face.mIndices[k]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNode(scene, *node.mChildren[c], transform, scale, out);
  }
}

}  // namespace

std::shared_ptr<const TriangleMesh> LoadMesh(const std::string& path, const Eigen::Vector3d& scale,
                                             const SourceLocation& where) {
  if (const std::string reason = evorof::NotAFile(path); !reason.empty())
    throw Error(where, "mesh file '" + path + "': " + reason);
  Assimp::Importer importer;
  // URDF meshes are z-up in metres: keep COLLADA's axes (assimp would turn them
  // y-up) but apply its <unit meter=...>
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw Error(where, "cannot read mesh '" + path + "': " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->path = path;
  AppendNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, *mesh);
  if (mesh->indices.empty()) throw Error(where, "mesh '" + path + "' holds no triangles");
  for (float x : mesh->vertices) {
    if (!std::isfinite(x)) throw Error(where, "mesh '" + path + "' has a non-finite vertex");
    // the sanity range of every origin (docs/urdf-extensions.md): ODE takes no 1e30 m vertex
    if (std::abs(x) > 1e3)
      throw Error(where, "mesh '" + path + "' has a vertex outside the sanity range [-1e3, 1e3] m");
  }
  return mesh;
}

}  // namespace robot3d
