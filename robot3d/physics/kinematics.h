#pragma once
// Kinematics: where everything of a world is and how fast it moves, read from its engine's
// bodies and joints -- body, link and geom poses, module positions, centres of mass, joint
// positions and velocities. One part of a world (robot3d/sim/state.h: state.kinematics()),
// the same for every engine. Every id is checked (robot3d/common/ids.h).

#include <vector>

#include <Eigen/Geometry>

#include "robot3d/common/ids.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/physics_engine.h"

namespace robot3d {

class Kinematics {
 public:
  Kinematics() = default;
  /// Reads `engine` (which must outlive it) for the robots placed at `robots`.
  Kinematics(const PhysicsEngine* engine, std::vector<RobotPlacement> robots);

  /// COM frame of body `body`, world.
  Eigen::Isometry3d BodyPose(RobotId robot, BodyId body) const;
  /// The body's frame and velocities.
  BodyMotion Body(RobotId robot, BodyId body) const;
  /// Link frame, world (a link fixed to the world: its placement).
  Eigen::Isometry3d LinkPose(RobotId robot, LinkId link) const;
  /// World pose of collision geom `geom` (Model::collisions).
  Eigen::Isometry3d CollisionGeomPose(RobotId robot, GeomId geom) const;
  /// World pose of visual geom `geom` (Model::visuals).
  Eigen::Isometry3d VisualGeomPose(RobotId robot, GeomId geom) const;
  /// The module's main link origin, world (m).
  Eigen::Vector3d ModulePosition(RobotId robot, ModuleId module) const;
  /// The robot's centre of mass, world (m).
  Eigen::Vector3d CenterOfMass(RobotId robot) const;
  /// Velocity (m/s, world) of the world point `point` moving with body `body`.
  Eigen::Vector3d PointVelocity(RobotId robot, BodyId body, const Eigen::Vector3d& point) const;
  /// rad (hinge, in [-pi, pi]) or m (slider)
  double JointPosition(RobotId robot, JointId joint) const;
  /// rad/s or m/s
  double JointVelocity(RobotId robot, JointId joint) const;
  /// World pose of a frame fixed to body `body` at `offset` from its COM frame; body -1 (a link
  /// fused with the world): `offset` at the robot's placement. Links, geoms and sensors are
  /// such frames.
  Eigen::Isometry3d FramePose(RobotId robot, int body, const Eigen::Isometry3d& offset) const;

 private:
  /// The robot's Model, checked (the world's accessor is State::model).
  const Model& model(RobotId robot) const;
  const PhysicsEngine* engine_ = nullptr;
  std::vector<RobotPlacement> robots_;
};

}  // namespace robot3d
