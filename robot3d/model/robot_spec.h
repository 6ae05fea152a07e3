#pragma once
// RobotSpec: the editable description of an organism as read from a URDF
// file (links, joints, geometry, inertia) plus the robot3d extension elements
// (modules, docking connections, ports, sensors). Compile() turns it into the
// immutable Model that the simulator steps.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace robot3d {

/// A triangle mesh in its own frame (metres), already scaled.
struct TriangleMesh {
  std::string path;             ///< resolved file path it was read from
  std::vector<float> vertices;  ///< x, y, z per vertex (3 x vertex count)
  std::vector<int> indices;     ///< three vertex indices per triangle
  std::size_t triangle_count() const { return indices.size() / 3; }
};

enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

/// The shape of one geometry element.
struct Shape {
  ShapeType type = ShapeType::kBox;
  /// box: full edge lengths x, y, z (m); cylinder: radius, -, length (m), axis z;
  /// sphere: radius, -, - (m); mesh: scale x, y, z.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::shared_ptr<const TriangleMesh> mesh;  ///< only for kMesh
};

/// One visual or collision element of a link, placed in the link frame.
struct GeomSpec {
  Shape shape;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< link frame -> geom frame
  int line = 0;                                              ///< line in the URDF file
};

struct LinkSpec {
  std::string name;
  double mass = 0.0;  ///< kg; 0 when the link has no <inertial>
  Eigen::Isometry3d inertial_origin = Eigen::Isometry3d::Identity();  ///< link -> COM frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2 about the COM, COM frame axes
  std::vector<GeomSpec> collisions;
  std::vector<GeomSpec> visuals;
  int line = 0;
};

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// Name of a joint type as written in URDF.
const char* JointTypeName(JointType type);

struct JointSpec {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent;  ///< parent link name ("world" fixes the child to the world)
  std::string child;   ///< child link name
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< parent link -> child link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           ///< unit, in the child frame
  double lower = 0.0, upper = 0.0;                           ///< rad (revolute) or m (prismatic)
  double effort = 0.0;                                       ///< N m or N; 0 = no motor
  double velocity = 0.0;                                     ///< rad/s or m/s; 0 = unlimited
  double damping = 0.0;                                      ///< N m s/rad or N s/m
  double friction = 0.0;                                     ///< N m or N (Coulomb)
  int line = 0;
};

/// A docking port: a face of a module where another module can dock.
struct PortSpec {
  std::string name;  ///< e.g. "front", "back", "left", "right"
  std::string link;  ///< link the port sits on
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< link -> port (x points out)
};

/// One robot module of the organism: a group of links.
struct ModuleSpec {
  std::string name;
  std::string type;                ///< "backbone", "scout", "activewheel", or "link" (plain URDF)
  std::vector<std::string> links;  ///< links that belong to the module
  std::string main_link;           ///< link whose pose is the module's pose
  std::vector<PortSpec> ports;
  int line = 0;
};

/// A docking connection between two modules (through a fixed joint).
struct DockSpec {
  std::string module_a, port_a, module_b, port_b;
  std::string joint;  ///< the fixed joint that realises it (may be empty)
  int line = 0;
};

/// An infrared distance sensor: a ray along +x of its frame.
struct IrSensorSpec {
  std::string name;
  std::string link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< link -> sensor (ray along +x)
  double range = 0.3;                                        ///< m
  double noise = 0.0;  ///< standard deviation of additive Gaussian noise (m)
  int line = 0;
};

/// How a controller commands a joint: a position target (a hinge's servo) or a velocity (a
/// wheel, a drive).
enum class JointControl { kPosition, kVelocity };

/// Name of a control as written in `<robot3d:servo control>`: "position" or "velocity".
const char* JointControlName(JointControl control);

/// Per-joint servo settings from the extension element <robot3d:servo>.
struct ServoSpec {
  std::string joint;
  double kp = 20.0;  ///< 1/s: commanded joint velocity = kp * (target - angle)
  /// position or velocity; unset: by the joint's type (continuous: velocity, else position)
  std::optional<JointControl> control;
  int line = 0;
};

/// Rollers on the rim of a wheel (an omni-wheel or a mecanum wheel), from <robot3d:rollers>:
/// the wheel's contacts grip along one direction and slip across it.
struct RollerSpec {
  std::string joint;            ///< the wheel's joint (velocity-controlled)
  double angle = 0.0;           ///< rad, grip direction from the rolling direction to the axle
  double friction_ratio = 0.05;  ///< friction across the grip, a fraction of the contact's
  int line = 0;
};

/// The whole organism as read from one URDF file.
struct RobotSpec {
  std::string name;
  std::string file;  ///< path it was read from
  std::vector<LinkSpec> links;
  std::vector<JointSpec> joints;  ///< depth-first URDF order from the root
  std::vector<ModuleSpec> modules;
  std::vector<DockSpec> docks;
  std::vector<IrSensorSpec> ir_sensors;
  std::vector<ServoSpec> servos;
  std::vector<RollerSpec> rollers;
  std::string root_link;
  bool fixed_to_world = false;  ///< a link named "world" holds the root
  bool has_extensions = false;  ///< any robot3d element present

  const LinkSpec* FindLink(const std::string& name) const;
  const JointSpec* FindJoint(const std::string& name) const;
};

}  // namespace robot3d
