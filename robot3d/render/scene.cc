#include "robot3d/render/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "robot3d/common/error.h"

namespace robot3d::render {

std::shared_ptr<const TriangleMesh> MakeTriangleMesh(
    std::vector<Eigen::Vector3f> vertices, std::vector<std::array<std::uint32_t, 3>> triangles) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices = std::move(vertices);
  mesh->triangles = std::move(triangles);
  mesh->interleaved.reserve(mesh->triangles.size() * 18);
  for (const auto& t : mesh->triangles) {
    for (std::uint32_t index : t) {
      if (index >= mesh->vertices.size()) {
        throw Error("triangle mesh: vertex index " + std::to_string(index) + " out of range (" +
                    std::to_string(mesh->vertices.size()) + " vertices)");
      }
    }
    const Eigen::Vector3f& a = mesh->vertices[t[0]];
    const Eigen::Vector3f& b = mesh->vertices[t[1]];
    const Eigen::Vector3f& c = mesh->vertices[t[2]];
    Eigen::Vector3f n = (b - a).cross(c - a);
    const float norm = n.norm();
    n = norm > 0 ? Eigen::Vector3f(n / norm) : Eigen::Vector3f(0, 0, 1);
    for (const Eigen::Vector3f* v : {&a, &b, &c}) {
      mesh->interleaved.insert(mesh->interleaved.end(), {n.x(), n.y(), n.z()});
      mesh->interleaved.insert(mesh->interleaved.end(), {v->x(), v->y(), v->z()});
    }
  }
  return mesh;
}

Drawable Drawable::Box(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& position) {
  Drawable d;
  d.shape = Shape::kBox;
  d.half_extents = half_extents;
  d.position = position;
  return d;
}

Drawable Drawable::Cylinder(double radius, double length, const Eigen::Vector3d& position) {
  Drawable d;
  d.shape = Shape::kCylinder;
  d.radius = radius;
  d.length = length;
  d.position = position;
  return d;
}

Drawable Drawable::Sphere(double radius, const Eigen::Vector3d& position) {
  Drawable d;
  d.shape = Shape::kSphere;
  d.radius = radius;
  d.position = position;
  return d;
}

Drawable Drawable::Mesh(std::shared_ptr<const TriangleMesh> mesh, const Eigen::Vector3d& position) {
  Drawable d;
  d.shape = Shape::kMesh;
  d.mesh = std::move(mesh);
  d.position = position;
  return d;
}

double Drawable::BoundingRadius() const {
  switch (shape) {
    case Shape::kBox:
      return half_extents.norm();
    case Shape::kCylinder:
      return std::sqrt(radius * radius + 0.25 * length * length);
    case Shape::kSphere:
      return radius;
    case Shape::kMesh: {
      double r = 0;
      if (mesh) {
        for (const Eigen::Vector3f& v : mesh->vertices) {
          r = std::max(r, v.cast<double>().cwiseProduct(mesh_scale).norm());
        }
      }
      return r;
    }
  }
  return 0;
}

Colour ModuleTypeColour(ModuleType type) {
  switch (type) {
    case ModuleType::kBackbone:
      return {0.20f, 0.42f, 0.85f};
    case ModuleType::kScout:
      return {0.25f, 0.70f, 0.30f};
    case ModuleType::kActiveWheel:
      return {0.95f, 0.55f, 0.12f};
    case ModuleType::kOther:
      return {0.60f, 0.60f, 0.63f};
    case ModuleType::kArena:
      return {0.72f, 0.62f, 0.50f};
  }
  return {0.6f, 0.6f, 0.6f};
}

Colour ModuleRoleColour(ModuleType type, ModuleRole role, bool past_hinge) {
  Colour c = ModuleTypeColour(type);
  auto scale = [&](float f) { c = {c.r * f, c.g * f, c.b * f}; };
  if (role == ModuleRole::kSpine) scale(0.72f);
  if (role == ModuleRole::kLimb) {
    // half way to a light cyan: limbs read apart from a dark spine
    constexpr Colour kLight{0.40f, 0.86f, 0.90f};
    c = {0.45f * c.r + 0.55f * kLight.r, 0.45f * c.g + 0.55f * kLight.g,
         0.45f * c.b + 0.55f * kLight.b};
  }
  if (past_hinge) scale(0.78f);
  return c;
}

Colour RobotColour(int robot) {
  // red and blue first, then the rest of the palette; repeats after 12 robots
  static constexpr std::array<int, 12> kOrder = {3, 0, 2, 1, 4, 5, 6, 7, 8, 9, 10, 11};
  return ModuleIdColour(kOrder[static_cast<std::size_t>(robot < 0 ? 0 : robot % 12)]);
}

Colour ModuleIdColour(int module_id) {
  // twelve well-separated hues (a qualitative palette), repeating
  static constexpr std::array<Colour, 12> kPalette = {{{0.12f, 0.47f, 0.71f},
                                                       {1.00f, 0.50f, 0.05f},
                                                       {0.17f, 0.63f, 0.17f},
                                                       {0.84f, 0.15f, 0.16f},
                                                       {0.58f, 0.40f, 0.74f},
                                                       {0.55f, 0.34f, 0.29f},
                                                       {0.89f, 0.47f, 0.76f},
                                                       {0.50f, 0.50f, 0.50f},
                                                       {0.74f, 0.74f, 0.13f},
                                                       {0.09f, 0.75f, 0.81f},
                                                       {0.40f, 0.20f, 0.60f},
                                                       {0.10f, 0.30f, 0.20f}}};
  if (module_id < 0) return ModuleTypeColour(ModuleType::kOther);
  return kPalette[static_cast<std::size_t>(module_id) % kPalette.size()];
}

Colour DrawableColour(const Drawable& drawable, ColourMode mode) {
  if (drawable.colour) return *drawable.colour;
  if (mode == ColourMode::kByModuleId && drawable.module_type != ModuleType::kArena &&
      drawable.module_id >= 0) {
    return ModuleIdColour(drawable.module_id);
  }
  if (mode == ColourMode::kByRobot && drawable.module_type != ModuleType::kArena) {
    return RobotColour(drawable.robot_id);
  }
  if (drawable.module_type == ModuleType::kArena) return ModuleTypeColour(drawable.module_type);
  return ModuleRoleColour(drawable.module_type, drawable.module_role, drawable.past_hinge);
}

ColourMode ParseColourMode(std::string_view text) {
  if (text == "type") return ColourMode::kByModuleType;
  if (text == "id") return ColourMode::kByModuleId;
  if (text == "robot") return ColourMode::kByRobot;
  throw Error("colour mode '" + std::string(text) + "': expected 'type', 'id' or 'robot'");
}

Extent OrganismExtent(const Scene& scene) {
  Extent extent;
  int count = 0;
  for (const Drawable& d : scene.drawables) {
    if (d.module_type == ModuleType::kArena) continue;
    extent.centre += d.position;
    ++count;
  }
  if (count == 0) return extent;
  extent.centre /= count;
  for (const Drawable& d : scene.drawables) {
    if (d.module_type == ModuleType::kArena) continue;
    extent.radius =
        std::max(extent.radius, (d.position - extent.centre).norm() + d.BoundingRadius());
  }
  return extent;
}

}  // namespace robot3d::render
