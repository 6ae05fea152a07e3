// Sensors of a State: hinge angle and velocity, IMU, IR distance rays (with
// noise from the seeded generator). Touch is recorded by the contact
// callback (sim/step.cc); positions are in sim/state.cc.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/ode_world.h"
#include "robot3d/sim/state.h"

namespace robot3d {

double State::JointPosition(int robot, int joint) const {
  const Ode::Joint& js = ode_->robots[robot].joints[joint];
  return js.hinge ? dJointGetHingeAngle(js.id) : dJointGetSliderPosition(js.id);
}

double State::JointVelocity(int robot, int joint) const {
  const Ode::Joint& js = ode_->robots[robot].joints[joint];
  return js.hinge ? dJointGetHingeAngleRate(js.id) : dJointGetSliderPositionRate(js.id);
}

ImuReading State::Imu(int robot, int module) const {
  const Model& m = *robots_[robot].model;
  const ModelLink& l = m.links[m.modules[module].main_link];
  ImuReading imu;
  const Eigen::Isometry3d pose = LinkPose(robot, m.modules[module].main_link);
  imu.orientation = Eigen::Quaterniond(pose.linear());
  if (l.body >= 0) {
    const dBodyID body = ode_->robots[robot].bodies[l.body];
    const dReal* w = dBodyGetAngularVel(body);
    imu.angular_velocity = pose.linear().transpose() * Eigen::Vector3d(w[0], w[1], w[2]);
    dVector3 v;
    const Eigen::Vector3d p = pose.translation();
    dBodyGetPointVel(body, p.x(), p.y(), p.z(), v);
    imu.linear_velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  return imu;
}

namespace {

struct RayHit {
  dBodyID own;
  double best;
};

// the nearest hit of a ray on a geom, or on the geoms of a space (the robots' spaces when
// they sit in one hash space: the nearest hit does not depend on the order of the pairs)
void RayCallback(void* data, dGeomID a, dGeomID b) {
  if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
    dSpaceCollide2(a, b, data, &RayCallback);
    return;
  }
  auto* h = static_cast<RayHit*>(data);
  const dGeomID other = dGeomGetClass(a) == dRayClass ? b : a;
  if (h->own != nullptr && dGeomGetBody(other) == h->own) return;
  dContactGeom contact;
  if (dCollide(a, b, 1, &contact, sizeof(contact)) > 0) h->best = std::min(h->best, contact.depth);
}

}  // namespace

void State::UpdateIrSensors() {
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    RobotState& rs = robots_[r];
    const Model& m = *rs.model;
    const Ode::Robot& orb = ode_->robots[r];
    for (std::size_t s = 0; s < orb.rays.size(); ++s) {
      const ModelIrSensor& ir = m.ir_sensors[s];
      const Eigen::Isometry3d pose =
          ir.body >= 0 ? BodyPose(static_cast<int>(r), ir.body) * ir.offset : rs.Pose(ir.offset);
      const Eigen::Vector3d p = pose.translation(), d = pose.linear().col(0);
      const dGeomID ray = orb.rays[s];
      dGeomRaySet(ray, p.x(), p.y(), p.z(), d.x(), d.y(), d.z());
      dGeomRaySetLength(ray, ir.range);
      // the nearest hit on the ground, the obstacles and every robot but its own body
      RayHit hit{ir.body >= 0 ? orb.bodies[ir.body] : nullptr, ir.range + 1.0};
      if (ode_->ground) RayCallback(&hit, ray, ode_->ground);
      dSpaceCollide2(ray, reinterpret_cast<dGeomID>(ode_->obstacles), &hit, &RayCallback);
      if (ode_->robot_spaces) {
        dSpaceCollide2(ray, reinterpret_cast<dGeomID>(ode_->robot_spaces), &hit, &RayCallback);
      } else {
        for (const Ode::Robot& target : ode_->robots)
          dSpaceCollide2(ray, reinterpret_cast<dGeomID>(target.space), &hit, &RayCallback);
      }
      double distance = ir.range;
      if (hit.best <= ir.range) {
        distance = hit.best + (ir.noise > 0 ? ir.noise * rs.ir_rng.Normal() : 0.0);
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
