// Sensors of a State: hinge angle and velocity, IMU, IR distance rays (with
// noise from the seeded generator). Touch is recorded by the contact
// callback (sim/step.cc); positions are in sim/state.cc.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/state.h"

namespace robot3d {

double State::JointPosition(int robot, int joint) const {
  return engine_->JointPosition(robot, joint);
}

double State::JointVelocity(int robot, int joint) const {
  return engine_->JointVelocity(robot, joint);
}

ImuReading State::Imu(int robot, int module) const {
  const Model& m = *robots_[robot].model;
  const ModelLink& l = m.links[m.modules[module].main_link];
  ImuReading imu;
  const Eigen::Isometry3d pose = LinkPose(robot, m.modules[module].main_link);
  imu.orientation = Eigen::Quaterniond(pose.linear());
  if (l.body >= 0) {
    const Eigen::Vector3d w = engine_->Body(robot, l.body).angular_velocity;
    imu.angular_velocity = pose.linear().transpose() * w;
    imu.linear_velocity = engine_->PointVelocity(robot, l.body, pose.translation());
  }
  return imu;
}

void State::UpdateIrSensors() {
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    RobotState& rs = robots_[r];
    const Model& m = *rs.model;
    const int robot = static_cast<int>(r);
    for (std::size_t s = 0; s < m.ir_sensors.size(); ++s) {
      const ModelIrSensor& ir = m.ir_sensors[s];
      const Eigen::Isometry3d pose =
          ir.body >= 0 ? BodyPose(robot, ir.body) * ir.offset : rs.placement.Pose(ir.offset);
      // the nearest hit on the ground, the obstacles and every robot but its own body
      const double hit =
          engine_->CastRay(robot, ir.body, pose.translation(), pose.linear().col(0), ir.range);
      double distance = ir.range;
      if (hit <= ir.range) {
        distance = hit + (ir.noise > 0 ? ir.noise * rs.ir_rng.Normal() : 0.0);
        distance = std::clamp(distance, 0.0, ir.range);
      }
      rs.ir_distance[s] = distance;
    }
  }
}

}  // namespace robot3d

namespace robot3d {

void ReadModuleSensors(const State& state, int module, ModuleSensors& out) {
  ReadModuleSensors(state, 0, module, out);
}

void ReadModuleSensors(const State& state, int robot, int module, ModuleSensors& out) {
  const ModelModule& m = state.model(robot).modules[module];
  out.ir.resize(m.ir_sensors.size());
  for (std::size_t s = 0; s < m.ir_sensors.size(); ++s)
    out.ir[s] = state.ir_distance(robot, m.ir_sensors[s]);
  out.joint_positions.resize(m.joints.size());
  out.joint_velocities.resize(m.joints.size());
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    out.joint_positions[j] = state.JointPosition(robot, m.joints[j]);
    out.joint_velocities[j] = state.JointVelocity(robot, m.joints[j]);
  }
  out.imu = state.Imu(robot, module);
  out.touching = state.Touching(robot, module);
  out.position = state.ModulePosition(robot, module);
}

GroundPose ReadGroundPose(const State& state, int robot, int module) {
  const Model& m = state.model(robot);
  const Eigen::Isometry3d pose = state.LinkPose(robot, m.modules.at(module).main_link);
  const Eigen::Vector3d forward = pose.linear() * Eigen::Vector3d::UnitX();
  return {pose.translation().head<2>(), std::atan2(forward.y(), forward.x())};
}

RangeBearing Sight(const GroundPose& from, const Eigen::Vector2d& point) {
  const Eigen::Vector2d d = point - from.position;
  double bearing = std::remainder(std::atan2(d.y(), d.x()) - from.heading, 2 * std::numbers::pi);
  if (bearing <= -std::numbers::pi) bearing += 2 * std::numbers::pi;
  return {d.norm(), bearing};
}

}  // namespace robot3d
