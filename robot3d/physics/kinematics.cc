#include "robot3d/physics/kinematics.h"

#include <utility>

namespace robot3d {

Kinematics::Kinematics(const PhysicsEngine* engine, std::vector<RobotPlacement> robots)
    : engine_(engine), robots_(std::move(robots)) {}

const Model& Kinematics::model(RobotId robot) const {
  CheckId(robot, robots_.size(), "the world");
  return *robots_[robot].model;
}

Eigen::Isometry3d Kinematics::FramePose(RobotId robot, int body,
                                        const Eigen::Isometry3d& offset) const {
  CheckId(robot, robots_.size(), "the world");
  // a link fused with the world has no body: it stays where its robot was placed
  if (body < 0) return robots_[robot].Pose(offset);
  return engine_->Body(robot, body).Pose() * offset;
}

BodyMotion Kinematics::Body(RobotId robot, BodyId body) const {
  CheckId(body, model(robot).bodies.size(), RobotName(robot));
  return engine_->Body(robot, body);
}

Eigen::Isometry3d Kinematics::BodyPose(RobotId robot, BodyId body) const {
  return Body(robot, body).Pose();
}

Eigen::Isometry3d Kinematics::LinkPose(RobotId robot, LinkId link) const {
  const Model& m = model(robot);
  CheckId(link, m.links.size(), RobotName(robot));
  const ModelLink& l = m.links[link];
  return FramePose(robot, l.body, l.offset);
}

Eigen::Isometry3d Kinematics::CollisionGeomPose(RobotId robot, GeomId geom) const {
  const Model& m = model(robot);
  CheckId(geom, m.collisions.size(), RobotName(robot) + " (collision geoms)");
  const ModelGeom& g = m.collisions[geom];
  return FramePose(robot, g.body, g.offset);
}

Eigen::Isometry3d Kinematics::VisualGeomPose(RobotId robot, GeomId geom) const {
  const Model& m = model(robot);
  CheckId(geom, m.visuals.size(), RobotName(robot) + " (visual geoms)");
  const ModelGeom& g = m.visuals[geom];
  return FramePose(robot, g.body, g.offset);
}

Eigen::Vector3d Kinematics::ModulePosition(RobotId robot, ModuleId module) const {
  const Model& m = model(robot);
  CheckId(module, m.modules.size(), RobotName(robot));
  return LinkPose(robot, LinkId(m.modules[module].main_link)).translation();
}

Eigen::Vector3d Kinematics::CenterOfMass(RobotId robot) const {
  const Model& m = model(robot);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    sum += m.bodies[b].mass * engine_->Body(robot, static_cast<int>(b)).position;
    mass += m.bodies[b].mass;
  }
  return mass > 0 ? Eigen::Vector3d(sum / mass) : robots_[robot].position;
}

Eigen::Vector3d Kinematics::PointVelocity(RobotId robot, BodyId body,
                                          const Eigen::Vector3d& point) const {
  CheckId(body, model(robot).bodies.size(), RobotName(robot));
  return engine_->PointVelocity(robot, body, point);
}

double Kinematics::JointPosition(RobotId robot, JointId joint) const {
  CheckId(joint, model(robot).joints.size(), RobotName(robot));
  return engine_->JointPosition(robot, joint);
}

double Kinematics::JointVelocity(RobotId robot, JointId joint) const {
  CheckId(joint, model(robot).joints.size(), RobotName(robot));
  return engine_->JointVelocity(robot, joint);
}

}  // namespace robot3d
