// Sensors of a State: hinge angle and velocity, IMU, IR distance rays (with
// noise from the seeded generator). Touch is recorded by the contact
// callback (sim/step.cc); positions are in sim/state.cc.

#include <algorithm>

#include "robot3d/sensors/sensors.h"
#include "robot3d/sim/ode_world.h"
#include "robot3d/sim/state.h"

namespace robot3d {

double State::JointPosition(int joint) const {
  const Ode::Joint& js = ode_->joints[joint];
  return js.hinge ? dJointGetHingeAngle(js.id) : dJointGetSliderPosition(js.id);
}

double State::JointVelocity(int joint) const {
  const Ode::Joint& js = ode_->joints[joint];
  return js.hinge ? dJointGetHingeAngleRate(js.id) : dJointGetSliderPositionRate(js.id);
}

ImuReading State::Imu(int module) const {
  const ModelLink& l = model_->links[model_->modules[module].main_link];
  ImuReading imu;
  const Eigen::Isometry3d pose = LinkPose(model_->modules[module].main_link);
  imu.orientation = Eigen::Quaterniond(pose.linear());
  if (l.body >= 0) {
    const dReal* w = dBodyGetAngularVel(ode_->bodies[l.body]);
    imu.angular_velocity = pose.linear().transpose() * Eigen::Vector3d(w[0], w[1], w[2]);
    dVector3 v;
    const Eigen::Vector3d p = pose.translation();
    dBodyGetPointVel(ode_->bodies[l.body], p.x(), p.y(), p.z(), v);
    imu.linear_velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  return imu;
}

void State::UpdateIrSensors() {
  const Model& m = *model_;
  const std::vector<dGeomID>& rays = ode_->rays;
  struct RayHit {
    const State* state;
    dBodyID own;
    double best;
  };
  for (std::size_t s = 0; s < rays.size(); ++s) {
    const ModelIrSensor& ir = m.ir_sensors[s];
    const Eigen::Isometry3d pose = ir.body >= 0 ? BodyPose(ir.body) * ir.offset
                                                : Eigen::Translation3d(spawn_offset_) * ir.offset;
    const Eigen::Vector3d p = pose.translation(), d = pose.linear().col(0);
    dGeomRaySet(rays[s], p.x(), p.y(), p.z(), d.x(), d.y(), d.z());
    dGeomRaySetLength(rays[s], ir.range);
    RayHit hit{this, ir.body >= 0 ? ode_->bodies[ir.body] : nullptr, ir.range + 1.0};
    auto callback = [](void* data, dGeomID a, dGeomID b) {
      auto* h = static_cast<RayHit*>(data);
      const dGeomID other = dGeomGetClass(a) == dRayClass ? b : a;
      if (h->own != nullptr && dGeomGetBody(other) == h->own) return;
      dContactGeom contact;
      if (dCollide(a, b, 1, &contact, sizeof(contact)) > 0)
        h->best = std::min(h->best, contact.depth);
    };
    if (ode_->ground) callback(&hit, rays[s], ode_->ground);
    dSpaceCollide2(rays[s], reinterpret_cast<dGeomID>(ode_->obstacles), &hit, callback);
    dSpaceCollide2(rays[s], reinterpret_cast<dGeomID>(ode_->organism), &hit, callback);
    double distance = ir.range;
    if (hit.best <= ir.range) {
      distance = hit.best + (ir.noise > 0 ? ir.noise * ir_rng_.Normal() : 0.0);
      distance = std::clamp(distance, 0.0, ir.range);
    }
    ir_distance_[s] = distance;
  }
}

}  // namespace robot3d

namespace robot3d {

void ReadModuleSensors(const State& state, int module, ModuleSensors& out) {
  const ModelModule& m = state.model().modules[module];
  out.ir.resize(m.ir_sensors.size());
  for (std::size_t s = 0; s < m.ir_sensors.size(); ++s)
    out.ir[s] = state.ir_distance(m.ir_sensors[s]);
  out.joint_positions.resize(m.joints.size());
  out.joint_velocities.resize(m.joints.size());
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    out.joint_positions[j] = state.JointPosition(m.joints[j]);
    out.joint_velocities[j] = state.JointVelocity(m.joints[j]);
  }
  out.imu = state.Imu(module);
  out.touching = state.Touching(module);
  out.position = state.ModulePosition(module);
}

}  // namespace robot3d
