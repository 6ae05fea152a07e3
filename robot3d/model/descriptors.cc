#include "robot3d/model/descriptors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "robot3d/common/error.h"

namespace robot3d {

double MorphologyDescriptors::Get(const std::string& name) const {
  for (const auto& [key, value] : values) {
    if (key == name) return value;
  }
  throw Error("no morphology descriptor named '" + name + "'");
}

namespace {

using Box = Eigen::AlignedBox3d;
using Values = std::vector<std::pair<std::string, double>>;

// num / den, at most 1; 0 when den is not positive
double Ratio(double num, double den) { return den > 0 ? std::min(1.0, num / den) : 0.0; }

Eigen::Vector3d Sizes(const Box& box) {
  return box.isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(box.sizes());
}

// world pose at spawn of something `offset` from `body` (-1: the world)
Eigen::Isometry3d WorldPose(const Model& model, int body, const Eigen::Isometry3d& offset) {
  return body < 0 ? offset : model.bodies[body].spawn * offset;
}

Box MeshBox(const TriangleMesh& mesh, const Eigen::Isometry3d& pose) {
  Box box;
  const std::vector<float>& v = mesh.vertices;
  for (std::size_t i = 0; i + 2 < v.size(); i += 3)
    box.extend(pose * Eigen::Vector3d(v[i], v[i + 1], v[i + 2]));
  return box;
}

// the world-axis box around a shape placed at `pose`
Box ShapeBox(const Shape& shape, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (shape.type) {
    case ShapeType::kBox:
      half = r.cwiseAbs() * (0.5 * shape.size);
      break;
    case ShapeType::kSphere:
      half.setConstant(shape.size.x());
      break;
    case ShapeType::kCylinder:
      for (int i = 0; i < 3; ++i) {
        const double along = std::abs(r(i, 2));  // cylinder axis against world axis i
        half[i] = 0.5 * shape.size.z() * along +
                  shape.size.x() * std::sqrt(std::max(0.0, 1.0 - along * along));
      }
      break;
    case ShapeType::kMesh:
      return MeshBox(*shape.mesh, pose);
  }
  return Box(pose.translation() - half, pose.translation() + half);
}

// per module: the box around its collision geoms at spawn (empty without any)
std::vector<Box> ModuleBoxes(const Model& model) {
  std::vector<Box> boxes(model.modules.size());
  for (const ModelGeom& g : model.collisions) {
    if (g.module >= 0)
      boxes[g.module].extend(ShapeBox(g.shape, WorldPose(model, g.body, g.offset)));
  }
  return boxes;
}

// per module: its box's centre, or its main link's origin when it has no collision geometry
std::vector<Eigen::Vector3d> ModulePositions(const Model& model, const std::vector<Box>& boxes) {
  std::vector<Eigen::Vector3d> at;
  for (std::size_t m = 0; m < model.modules.size(); ++m) {
    if (!boxes[m].isEmpty()) {
      at.push_back(boxes[m].center());
    } else {
      const ModelLink& link = model.links[model.modules[m].main_link];
      at.push_back(WorldPose(model, link.body, link.offset).translation());
    }
  }
  return at;
}

Box Enclosing(const std::vector<Box>& boxes) {
  Box all;
  for (const Box& b : boxes) {
    if (!b.isEmpty()) all.extend(b);
  }
  return all;
}

// sorted distinct box faces along `axis`
std::vector<double> Faces(const std::vector<Box>& boxes, int axis) {
  std::vector<double> faces;
  for (const Box& b : boxes) {
    faces.push_back(b.min()[axis]);
    faces.push_back(b.max()[axis]);
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

// length of the union of z intervals of the boxes that cover the vertical line at (x, y)
double CoveredHeight(const std::vector<Box>& boxes, double x, double y) {
  std::vector<std::pair<double, double>> spans;
  for (const Box& b : boxes) {
    if (b.min().x() <= x && x <= b.max().x() && b.min().y() <= y && y <= b.max().y())
      spans.emplace_back(b.min().z(), b.max().z());
  }
  std::sort(spans.begin(), spans.end());
  double height = 0.0, top = -std::numeric_limits<double>::infinity();
  for (const auto& [low, high] : spans) {
    if (high <= top) continue;
    height += high - std::max(low, top);
    top = high;
  }
  return height;
}

// exact volume of the union of boxes (ground-plane cells between box faces, z spans merged).
// A sweep along x keeps the boxes over the current x cell and visits only the y cells they
// span: the cells and the sum in the same order as visiting every cell (the skipped ones add
// nothing), in about O(n log n) for organisms that are not one dense block.
double UnionVolume(std::vector<Box> boxes) {
  std::erase_if(boxes, [](const Box& b) { return b.isEmpty(); });
  const std::vector<double> xs = Faces(boxes, 0), ys = Faces(boxes, 1);
  std::vector<double> y_middle;
  for (std::size_t j = 0; j + 1 < ys.size(); ++j) y_middle.push_back(0.5 * (ys[j] + ys[j + 1]));
  std::sort(boxes.begin(), boxes.end(),
            [](const Box& a, const Box& b) { return a.min().x() < b.min().x(); });
  std::vector<Box> over;  // the boxes whose x range holds the current cell's middle
  std::vector<std::pair<std::size_t, std::size_t>> spans;  // their y cell ranges [first, end)
  std::size_t next = 0;
  double volume = 0.0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    const double x = 0.5 * (xs[i] + xs[i + 1]);
    while (next < boxes.size() && boxes[next].min().x() <= x) over.push_back(boxes[next++]);
    std::erase_if(over, [x](const Box& b) { return !(x <= b.max().x()); });
    spans.clear();
    for (const Box& b : over) {
      const auto first = std::lower_bound(y_middle.begin(), y_middle.end(), b.min().y());
      const auto end = std::upper_bound(y_middle.begin(), y_middle.end(), b.max().y());
      if (first < end) spans.emplace_back(first - y_middle.begin(), end - y_middle.begin());
    }
    std::sort(spans.begin(), spans.end());
    std::size_t j = 0;
    for (const auto& [first, end] : spans) {
      for (j = std::max(j, first); j < end; ++j) {
        const double height = CoveredHeight(over, x, y_middle[j]);
        volume += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]) * height;
      }
    }
  }
  return volume;
}

// fraction of the modules off the vertical plane {p[axis] = centre} whose mirror image is a
// module of the same type (0 when every module lies on the plane). The modules are sorted
// into cubic cells of twice the tolerance, so a mirror image is looked for in the 27 cells
// around it only: about O(n log n).
double PlaneSymmetry(const Model& model, const std::vector<Eigen::Vector3d>& at, int axis,
                     double centre, double tolerance) {
  using Cell = std::array<std::int64_t, 3>;
  const double cell_size = 2.0 * tolerance;
  const auto CellOf = [&](const Eigen::Vector3d& p) {
    Cell c;
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<std::int64_t>(std::clamp(std::floor(p[k] / cell_size), -1e18, 1e18));
    return c;
  };
  std::vector<std::pair<Cell, std::size_t>> cells;
  for (std::size_t i = 0; i < at.size(); ++i) cells.emplace_back(CellOf(at[i]), i);
  std::sort(cells.begin(), cells.end());
  int off = 0, mirrored = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (std::abs(at[i][axis] - centre) <= tolerance) continue;
    ++off;
    Eigen::Vector3d image = at[i];
    image[axis] = 2.0 * centre - at[i][axis];
    const Cell home = CellOf(image);
    bool found = false;
    for (std::int64_t dx = -1; dx <= 1 && !found; ++dx) {
      for (std::int64_t dy = -1; dy <= 1 && !found; ++dy) {
        for (std::int64_t dz = -1; dz <= 1 && !found; ++dz) {
          const Cell c{home[0] + dx, home[1] + dy, home[2] + dz};
          auto it =
              std::lower_bound(cells.begin(), cells.end(), std::pair<Cell, std::size_t>{c, 0});
          for (; it != cells.end() && it->first == c && !found; ++it) {
            const std::size_t j = it->second;
            found = j != i && model.modules[j].type == model.modules[i].type &&
                    (at[j] - image).norm() <= tolerance;
          }
        }
      }
    }
    if (found) ++mirrored;
  }
  return Ratio(mirrored, off);
}

// the better of the vertical planes normal to world x and y through the box centre
double Symmetry(const Model& model, const std::vector<Eigen::Vector3d>& at, const Box& bbox) {
  Box frame = bbox;
  if (frame.isEmpty()) {
    for (const Eigen::Vector3d& p : at) frame.extend(p);
  }
  if (frame.isEmpty()) return 0.0;
  const double tolerance = std::max(1e-3 * Sizes(frame).maxCoeff(), 1e-9);
  const Eigen::Vector3d centre = frame.center();
  return std::max(PlaneSymmetry(model, at, 0, centre.x(), tolerance),
                  PlaneSymmetry(model, at, 1, centre.y(), tolerance));
}

int CountDegree(const Model& model, std::size_t low, std::size_t high) {
  return static_cast<int>(
      std::count_if(model.modules.begin(), model.modules.end(), [&](const ModelModule& m) {
        return m.neighbours.size() >= low && m.neighbours.size() <= high;
      }));
}

// most neighbours a module can have: with ports on every module the largest port (or
// neighbour) count, otherwise any other module
int DegreeCap(const Model& model) {
  const int n = static_cast<int>(model.modules.size());
  int cap = 0;
  for (const ModelModule& m : model.modules) {
    if (m.ports.empty()) return std::max(n - 1, 0);
    cap = std::max({cap, static_cast<int>(m.ports.size()), static_cast<int>(m.neighbours.size())});
  }
  return cap;
}

// most modules with 3 or more neighbours in a tree of n modules: b of them need b + 2
// leaves, so 2 b + 2 <= n (none when no module can have 3 neighbours)
int MaxBranching(int n, int cap) { return cap < 3 ? 0 : std::max(n - 2, 0) / 2; }

// most modules with one neighbour in a tree of n modules of at most `cap` neighbours:
// k inner modules hold at most k (cap - 2) + 2 leaves, so k >= (n - 2) / (cap - 1)
int MaxLimbs(int n, int cap) {
  if (n < 2) return 0;
  const int c = std::max(cap, 2);
  return n - (n - 2 + c - 2) / (c - 1);
}

// most modules with two neighbours in a tree of n modules: a chain's inner ones
int MaxExtension(int n) { return std::max(n - 2, 0); }

void AddJointCounts(const Model& model, Values& out) {
  int prismatic = 0;
  int by_axis[3] = {0, 0, 0};  // world x (roll), y (pitch), z (yaw)
  for (const ModelJoint& j : model.joints) {
    if (j.type == JointType::kPrismatic) {
      ++prismatic;
      continue;
    }
    int axis = 0;  // the first of x, y, z with the largest absolute component
    j.axis.cwiseAbs().maxCoeff(&axis);
    ++by_axis[axis];
  }
  out.insert(out.end(), {{"moving_joints", static_cast<double>(model.joints.size())},
                         {"joints_pitch", by_axis[1]},
                         {"joints_yaw", by_axis[2]},
                         {"joints_roll", by_axis[0]},
                         {"joints_prismatic", prismatic}});
}

void AddGraphMeasures(const Model& model, Values& out) {
  const int n = static_cast<int>(model.modules.size()), cap = DegreeCap(model);
  out.insert(out.end(),
             {{"branching", Ratio(CountDegree(model, 3, SIZE_MAX), MaxBranching(n, cap))},
              {"limbs", Ratio(CountDegree(model, 1, 1), MaxLimbs(n, cap))},
              {"length_of_limbs", Ratio(CountDegree(model, 2, 2), MaxExtension(n))}});
}

}  // namespace

MorphologyDescriptors Describe(const Model& model) {
  const std::vector<Box> boxes = ModuleBoxes(model);
  const Box bbox = Enclosing(boxes);
  const Eigen::Vector3d extent = Sizes(bbox);
  const double n = static_cast<double>(model.modules.size());
  MorphologyDescriptors d;
  Values& out = d.values;
  out.emplace_back("modules", n);
  AddJointCounts(model, out);
  out.insert(out.end(), {{"mass_kg", model.total_mass},
                         {"bbox_x_m", extent.x()},
                         {"bbox_y_m", extent.y()},
                         {"bbox_z_m", extent.z()}});
  AddGraphMeasures(model, out);
  const double ground_long = extent.head<2>().maxCoeff(),
               ground_short = extent.head<2>().minCoeff();
  out.insert(out.end(), {{"coverage", Ratio(UnionVolume(boxes), extent.prod())},
                         {"proportion", Ratio(ground_short, ground_long)},
                         {"symmetry", Symmetry(model, ModulePositions(model, boxes), bbox)},
                         {"size", Ratio(n, kDescriptorMaxModules)}});
  return d;
}

}  // namespace robot3d
