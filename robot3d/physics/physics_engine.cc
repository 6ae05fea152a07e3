#include "robot3d/physics/physics_engine.h"

#include <cmath>

#include "robot3d/common/error.h"
#include "robot3d/physics/ode/ode_engine.h"
#ifdef ROBOT3D_HAS_MUJOCO
#include "robot3d/physics/mujoco/mujoco_engine.h"
#endif

namespace robot3d {

RobotPlacement RobotPlacement::OnGround(const Model& model, double x, double y, double heading_rad,
                                        double clearance, const Terrain& terrain) {
  // a turn about z moves no point up or down: the lowest point stays the model's, and the
  // footprint is a disc (on flat ground the height is clearance - lowest_point bit for bit)
  const double ground =
      terrain.HighestWithin(Eigen::Vector2d(x, y), model.footprint_radius) + clearance;
  return RobotPlacement{&model, Eigen::Vector3d(x, y, ground - model.lowest_point), heading_rad};
}

Eigen::Vector3d RobotPlacement::Point(const Eigen::Vector3d& p) const {
  if (heading_rad == 0.0) return p + position;
  return Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) * p + position;
}

Eigen::Vector3d RobotPlacement::Direction(const Eigen::Vector3d& d) const {
  if (heading_rad == 0.0) return d;
  return Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) * d;
}

Eigen::Matrix3d RobotPlacement::Rotation(const Eigen::Matrix3d& r) const {
  if (heading_rad == 0.0) return r;
  return Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r;
}

Eigen::Isometry3d RobotPlacement::Pose(const Eigen::Isometry3d& pose) const {
  if (heading_rad == 0.0) return Eigen::Translation3d(position) * pose;
  return Eigen::Translation3d(position) * Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
         pose;
}

Eigen::Isometry3d BodyMotion::Pose() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = orientation.toRotationMatrix();
  pose.translation() = position;
  return pose;
}

std::vector<std::string> PhysicsEngineNames() {
#ifdef ROBOT3D_HAS_MUJOCO
  return {"ode", "mujoco"};
#else
  return {"ode"};
#endif
}

std::string UnknownEngine(const std::string& name) {
  for (const std::string& n : PhysicsEngineNames())
    if (n == name) return "";
  return "unknown physics engine '" + name + "': this build has " + PhysicsEngineList() +
         (name == "mujoco" ? " (built with -DROBOT3D_MUJOCO=OFF)" : "");
}

std::string PhysicsEngineList() {
  std::string list;
  for (const std::string& n : PhysicsEngineNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

Eigen::Vector3d RollerGrip(const ModelRollers& rollers, const Eigen::Isometry3d& body_pose,
                           const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  // the normal pointing into the wheel, so that the angle's sign does not depend on which
  // geom the engine put first
  Eigen::Vector3d n = normal.normalized();
  if (n.dot(body_pose.translation() - point) < 0) n = -n;
  const Eigen::Vector3d axle = body_pose.linear() * rollers.axle;
  const Eigen::Vector3d along = axle - axle.dot(n) * n;  // the axle in the contact plane
  if (!(along.norm() > 1e-9)) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d a = along.normalized();
  const Eigen::Vector3d rolling = a.cross(n);
  return std::cos(rollers.angle) * rolling + std::sin(rollers.angle) * a;
}

std::unique_ptr<PhysicsEngine> MakePhysicsEngine(const std::vector<RobotPlacement>& robots,
                                                 const SimOptions& options) {
  if (options.physics.engine == "ode") return MakeOdeEngine(robots, options);
#ifdef ROBOT3D_HAS_MUJOCO
  if (options.physics.engine == "mujoco") return MakeMujocoEngine(robots, options);
#endif
  throw Error(UnknownEngine(options.physics.engine));
}

}  // namespace robot3d
