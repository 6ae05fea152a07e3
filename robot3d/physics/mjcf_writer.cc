#include "robot3d/physics/mjcf_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <unordered_map>

#include "robot3d/common/error.h"

namespace robot3d {
namespace {

// numbers exact to the last bit
std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v == 0.0 ? 0.0 : v);
  return buffer;
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

std::string Quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

std::string Attr(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + value + "\"";
}

// a frame as pos and quat attributes
std::string Frame(const Eigen::Isometry3d& pose) {
  return Attr("pos", Vec(pose.translation())) + Attr("quat", Quat(pose.linear()));
}

// The coefficient of restitution of a one-sided spring-damper contact of damping ratio zeta < 1:
// x'' + 2 zeta x' + x = 0 from x = 0 at unit speed, until its push -x'' = 2 zeta x' + x falls
// to zero and the bodies part. With wd = sqrt(1 - zeta^2) and theta = wd t the push is
// e^(-zeta t) (2 zeta cos(theta) + (1 - 2 zeta^2) sin(theta) / wd), zero first at
// theta = pi - atan2(2 zeta, (1 - 2 zeta^2) / wd); the speed they part at is -x' there.
double SpringDamperRestitution(double zeta) {
  const double wd = std::sqrt(1 - zeta * zeta);
  const double theta = std::numbers::pi - std::atan2(2 * zeta, (1 - 2 * zeta * zeta) / wd);
  return -std::exp(-zeta * theta / wd) * (std::cos(theta) - zeta * std::sin(theta) / wd);
}

// The damping ratio whose one-sided spring-damper has restitution e (in (0, 1]).
double RestitutionDampingRatio(double e) {
  double low = 1e-4, high = 0.99;  // restitution falls as the damping ratio grows
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (low + high);
    (SpringDamperRestitution(mid) > e ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

// m: how deep an hfield's solid reaches below its lowest sample
constexpr double kTerrainBase = 0.05;

// A slope is a box on MuJoCo: its plane exactly, and sliding on it as on MuJoCo's ground (its
// hfield contacts, one per triangle prism with normals a little off, slide a box at anything
// from half to all of g (sin - mu cos)).
bool IsSlope(const Terrain& t) { return t.present() && t.kind == "slope"; }

class Writer {
 public:
  explicit Writer(const MjcfWorld& world) : world_(world) {}

  std::string Document() {
    const SimOptions& o = world_.options;
    out_ += "<mujoco model=\"robot3d\">\n";
    out_ += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
    out_ += "  <option" + Attr("timestep", Num(world_.timestep)) + Attr("gravity", Vec(o.gravity)) +
            Attr("integrator", "implicit") +
            Attr("iterations", std::to_string(o.physics.mujoco.iterations)) +
            Attr("tolerance", Num(o.physics.mujoco.tolerance)) + Attr("cone", "pyramidal") + "/>\n";
    std::size_t geoms = o.arena.boxes.size() + 1, joints = 0, robot_geoms = 0;
    for (const RobotPlacement& r : world_.robots) {
      robot_geoms += r.model->collisions.size();
      joints += r.model->joints.size();
    }
    geoms += robot_geoms;
    // a geom on the terrain touches several of its triangles' prisms at once
    if (o.arena.terrain.present()) geoms += 1 + 2 * robot_geoms;
    // room for every geom touching the ground and a neighbour at once (a full buffer stops the
    // world with a message); MuJoCo 2.2.2 allocates its constraint matrices at this size, the
    // largest growing with its square, so it is kept as small as that
    const std::size_t contacts = 64 + 4 * geoms;
    out_ += "  <size" + Attr("nconmax", std::to_string(contacts)) +
            Attr("njmax", std::to_string(4 * contacts + 2 * joints)) + "/>\n";
    // contact softness: the neutral spring-damper when given, else MuJoCo's own table; a
    // restitution e is the damping ratio whose one-sided spring-damper rebounds at e times the
    // approach speed
    const ContactOptions& contact = o.physics.contact;
    double time = o.physics.mujoco.contact_time_s, damping = o.physics.mujoco.contact_damping_ratio;
    std::string impedance;
    if (contact.time_constant_s > 0) {
      time = contact.time_constant_s;
      damping = contact.damping_ratio;
    }
    if (contact.bounce > 0) damping = RestitutionDampingRatio(contact.bounce);
    if (contact.time_constant_s > 0 || contact.bounce > 0) {
      // an impedance near 0 makes MuJoCo's soft contact the plain spring-damper of solref
      // (its reference acceleration added to the free motion): the same contact as ODE's
      impedance = Attr("solimp", "0.001 0.001 0.001");
    }
    out_ += "  <default><geom condim=\"3\" contype=\"1\" conaffinity=\"1\"" +
            Attr("solref", Num(time) + " " + Num(damping)) + impedance +
            Attr("friction", Num(o.physics.contact.friction) + " 0 0") + "/></default>\n";
    Meshes();
    out_ += "  <worldbody>\n";
    if (o.arena.ground) {
      out_ += "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" priority=\"1\"" +
              Attr("friction", Num(o.arena.ground_friction) + " 0 0") + "/>\n";
    }
    if (const Terrain& t = o.arena.terrain; IsSlope(t)) {
      // a box turned about y, its top face the slope's plane, deep enough to reach the ground
      // under the slope's high edge
      const double rise = t.Highest(), theta = std::atan2(rise, t.size().x());
      const double length = std::hypot(t.size().x(), rise);
      const double depth = rise * std::cos(theta) + kTerrainBase;
      const Eigen::Vector3d top(t.origin.x() + 0.5 * t.size().x(),
                                t.origin.y() + 0.5 * t.size().y(), 0.5 * rise);
      const Eigen::Vector3d normal(-std::sin(theta), 0, std::cos(theta));
      out_ += "    <geom name=\"terrain\" type=\"box\" priority=\"1\"" +
              Attr("pos", Vec(top - 0.5 * depth * normal)) +
              Attr("size", Vec(Eigen::Vector3d(0.5 * length, 0.5 * t.size().y(), 0.5 * depth))) +
              Attr("euler", "0 " + Num(-theta) + " 0") +
              Attr("friction", Num(o.arena.ground_friction) + " 0 0") + "/>\n";
    } else if (t.present()) {
      // the hfield's lowest sample at the geom's z, its range above it
      const Eigen::Vector2d centre = t.origin + 0.5 * t.size();
      out_ += "    <geom name=\"terrain\" type=\"hfield\" hfield=\"terrain\" priority=\"1\"" +
              Attr("pos", Vec(Eigen::Vector3d(centre.x(), centre.y(), t.Lowest()))) +
              Attr("friction", Num(o.arena.ground_friction) + " 0 0") + "/>\n";
    }
    for (std::size_t k = 0; k < o.arena.boxes.size(); ++k) {
      const ArenaBox& box = o.arena.boxes[k];
      out_ += "    <geom" + Attr("name", "box" + std::to_string(k)) +
              " type=\"box\" priority=\"1\"" + Attr("pos", Vec(box.center)) +
              Attr("size", Vec(0.5 * box.size)) + Attr("euler", "0 0 " + Num(box.yaw)) +
              Attr("friction", Num(o.arena.obstacle_friction) + " 0 0") + "/>\n";
    }
    for (std::size_t r = 0; r < world_.robots.size(); ++r) Robot(static_cast<int>(r));
    out_ += "  </worldbody>\n";
    if (!world_.exclusions.empty()) {
      out_ += "  <contact>\n";
      for (const MjcfExclusion& e : world_.exclusions) {
        out_ += "    <exclude" + Attr("body1", MjcfBodyName(e.robot, e.body1)) +
                Attr("body2", MjcfBodyName(e.robot, e.body2)) + "/>\n";
      }
      out_ += "  </contact>\n";
    }
    out_ += "  <actuator>\n";
    for (std::size_t r = 0; r < world_.robots.size(); ++r) {
      const Model& m = *world_.robots[r].model;
      for (std::size_t j = 0; j < m.joints.size(); ++j) {
        const int robot = static_cast<int>(r), joint = static_cast<int>(j);
        const double effort = m.joints[j].effort;
        // a velocity servo: force kv (ctrl - velocity) within +-effort
        out_ +=
            "    <general" + Attr("name", MjcfMotorName(robot, joint)) +
            Attr("joint", MjcfJointName(robot, joint)) + Attr("gainprm", "1") +
            Attr("biastype", "affine") + Attr("biasprm", "0 0 -1") + Attr("forcelimited", "true") +
            Attr("forcerange", Num(-std::max(effort, 1e-9)) + " " + Num(std::max(effort, 1e-9))) +
            "/>\n";
      }
    }
    out_ += "  </actuator>\n</mujoco>\n";
    return out_;
  }

 private:
  void Meshes() {
    bool any = false;
    if (const Terrain& t = world_.options.arena.terrain; t.present() && !IsSlope(t)) {
      // size: half extents, the height range and the depth of its base below the lowest sample
      any = true;
      out_ += "  <asset>\n    <hfield name=\"terrain\"" + Attr("file", world_.terrain_file) +
              Attr("size", Num(0.5 * t.size().x()) + " " + Num(0.5 * t.size().y()) + " " +
                               Num(t.Highest() - t.Lowest()) + " " + Num(kTerrainBase)) +
              "/>\n";
    }
    for (const RobotPlacement& r : world_.robots) {
      for (const ModelGeom& g : r.model->collisions) {
        if (g.shape.type != ShapeType::kMesh || mesh_names_.count(g.shape.mesh.get())) continue;
        if (!any) out_ += "  <asset>\n";
        any = true;
        const TriangleMesh& mesh = *g.shape.mesh;
        const std::string name = "mesh" + std::to_string(mesh_names_.size());
        mesh_names_[g.shape.mesh.get()] = name;
        std::string vertices, faces;
        for (float v : mesh.vertices) {
          if (!vertices.empty()) vertices.push_back(' ');
          vertices.append(Num(v));
        }
        for (int i : mesh.indices) {
          if (!faces.empty()) faces.push_back(' ');
          faces.append(std::to_string(i));
        }
        out_ += "    <mesh" + Attr("name", name) + Attr("vertex", vertices) + Attr("face", faces) +
                "/>\n";
      }
    }
    if (any) out_ += "  </asset>\n";
  }

  void Geom(int robot, int g, const Eigen::Isometry3d& frame, const std::string& indent) {
    const ModelGeom& mg = world_.robots[static_cast<std::size_t>(robot)].model->collisions[g];
    const Eigen::Vector3d& s = mg.shape.size;
    std::string shape;
    switch (mg.shape.type) {
      case ShapeType::kBox:
        shape = Attr("type", "box") + Attr("size", Vec(0.5 * s));
        break;
      case ShapeType::kSphere:
        shape = Attr("type", "sphere") + Attr("size", Num(s.x()));
        break;
      case ShapeType::kCylinder:
        shape = Attr("type", "cylinder") + Attr("size", Num(s.x()) + " " + Num(0.5 * s.z()));
        break;
      case ShapeType::kMesh:
        shape = Attr("type", "mesh") + Attr("mesh", mesh_names_.at(mg.shape.mesh.get()));
        break;
    }
    out_ += indent + "<geom" + Attr("name", MjcfGeomName(robot, g)) + shape + Frame(frame) + "/>\n";
  }

  void Robot(int robot) {
    const RobotPlacement& placement = world_.robots[static_cast<std::size_t>(robot)];
    const Model& m = *placement.model;
    // each body's joint to its parent (-1: none, a free body)
    joint_of_.assign(m.bodies.size(), -1);
    for (std::size_t j = 0; j < m.joints.size(); ++j)
      joint_of_[static_cast<std::size_t>(m.joints[j].child_body)] = static_cast<int>(j);
    children_.assign(m.bodies.size() + 1, {});  // the last: children of the world
    for (std::size_t b = 0; b < m.bodies.size(); ++b) {
      const int j = joint_of_[b];
      const int parent = j >= 0 ? m.joints[static_cast<std::size_t>(j)].parent_body : -1;
      children_[parent >= 0 ? static_cast<std::size_t>(parent) : m.bodies.size()].push_back(
          static_cast<int>(b));
    }
    // the static geoms: a body welded to the world
    bool statics = false;
    for (const ModelGeom& g : m.collisions) statics = statics || g.body < 0;
    if (statics) {
      out_ += "    <body" + Attr("name", MjcfBodyName(robot, -1)) + ">\n";
      for (std::size_t g = 0; g < m.collisions.size(); ++g) {
        if (m.collisions[g].body < 0)
          Geom(robot, static_cast<int>(g), placement.Pose(m.collisions[g].offset), "      ");
      }
      out_ += "    </body>\n";
    }
    for (int b : children_[m.bodies.size()]) Body(robot, b, Eigen::Isometry3d::Identity(), "    ");
  }

  void Body(int robot, int b, const Eigen::Isometry3d& parent_world, const std::string& indent) {
    const RobotPlacement& placement = world_.robots[static_cast<std::size_t>(robot)];
    const Model& m = *placement.model;
    const ModelBody& mb = m.bodies[static_cast<std::size_t>(b)];
    const Eigen::Isometry3d world = placement.Pose(mb.spawn);
    out_ += indent + "<body" + Attr("name", MjcfBodyName(robot, b)) +
            Frame(parent_world.inverse() * world) + ">\n";
    const std::string in = indent + "  ";
    const Eigen::Matrix3d& i = mb.inertia;
    out_ += in + "<inertial pos=\"0 0 0\"" + Attr("mass", Num(mb.mass)) +
            Attr("fullinertia", Num(i(0, 0)) + " " + Num(i(1, 1)) + " " + Num(i(2, 2)) + " " +
                                    Num(i(0, 1)) + " " + Num(i(0, 2)) + " " + Num(i(1, 2))) +
            "/>\n";
    const int j = joint_of_[static_cast<std::size_t>(b)];
    if (j < 0) {
      out_ += in + "<freejoint" + Attr("name", MjcfJointName(robot, -1 - b)) + "/>\n";
    } else {
      const ModelJoint& mj = m.joints[static_cast<std::size_t>(j)];
      const Eigen::Vector3d anchor = world.inverse() * placement.Point(mj.anchor);
      const Eigen::Vector3d axis = world.linear().transpose() * placement.Direction(mj.axis);
      const bool slide = mj.type == JointType::kPrismatic;
      std::string range;
      if (mj.limited) {
        // a hinge's stops within [-pi, pi], as every engine reads its angle
        const double lo = slide ? mj.lower : std::max(mj.lower, -std::numbers::pi);
        const double hi = slide ? mj.upper : std::min(mj.upper, std::numbers::pi);
        range = Attr("limited", "true") + Attr("range", Num(lo) + " " + Num(hi));
      } else {
        range = Attr("limited", "false");
      }
      out_ += in + "<joint" + Attr("name", MjcfJointName(robot, j)) +
              Attr("type", slide ? "slide" : "hinge") + Attr("pos", Vec(anchor)) +
              Attr("axis", Vec(axis)) + range + "/>\n";
    }
    for (std::size_t g = 0; g < m.collisions.size(); ++g) {
      if (m.collisions[g].body == b) Geom(robot, static_cast<int>(g), m.collisions[g].offset, in);
    }
    for (int child : children_[static_cast<std::size_t>(b)]) Body(robot, child, world, in);
    out_ += indent + "</body>\n";
  }

  const MjcfWorld& world_;
  std::string out_;
  std::unordered_map<const TriangleMesh*, std::string> mesh_names_;
  std::vector<int> joint_of_;
  std::vector<std::vector<int>> children_;
};

// "r{robot}{kind}{index}" (appended: GCC 12 warns falsely on a chain of string +)
std::string Name(const char* kind, int robot, int index) {
  std::string name = "r";
  name.append(std::to_string(robot)).append(kind);
  if (index >= 0) name.append(std::to_string(index));
  return name;
}

}  // namespace

std::string MjcfBodyName(int robot, int body) {
  return body < 0 ? Name("static", robot, -1) : Name("b", robot, body);
}
std::string MjcfJointName(int robot, int joint) {
  return joint < 0 ? Name("free", robot, -1 - joint) : Name("j", robot, joint);
}
std::string MjcfGeomName(int robot, int geom) { return Name("g", robot, geom); }
std::string MjcfMotorName(int robot, int joint) { return Name("m", robot, joint); }

std::vector<MjcfFile> MjcfFiles(const MjcfWorld& world) {
  const Terrain& t = world.options.arena.terrain;
  if (!t.present() || IsSlope(t)) return {};
  std::string bytes;
  const auto put = [&bytes](const auto& value) {
    const char* p = reinterpret_cast<const char*>(&value);
    bytes.append(p, sizeof value);
  };
  put(static_cast<std::int32_t>(t.rows));
  put(static_cast<std::int32_t>(t.columns));
  const double lowest = t.Lowest(), range = t.Highest() - lowest;
  for (double h : t.heights) put(static_cast<float>((h - lowest) / range));
  return {MjcfFile{world.terrain_file, std::move(bytes)}};
}

std::string WriteMjcf(const MjcfWorld& world) {
  for (const RobotPlacement& r : world.robots)
    if (r.model == nullptr) throw Error("MJCF: a robot without a model");
  // an hfield scales its samples by their range: one of no range has none
  if (const Terrain& t = world.options.arena.terrain;
      t.present() && !IsSlope(t) && !(t.Highest() > t.Lowest()))
    throw Error("MJCF: a terrain whose samples are all one height (it is the ground)");
  return Writer(world).Document();
}

}  // namespace robot3d
