#include "robot3d/actuation/actuators.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace robot3d {

Actuators::Actuators(std::vector<const Model*> models) : models_(std::move(models)) {
  commands_.resize(models_.size());
  for (std::size_t r = 0; r < models_.size(); ++r) commands_[r].resize(models_[r]->joints.size());
}

Actuators::JointCommand& Actuators::Command(RobotId robot, JointId joint) {
  CheckId(robot, commands_.size(), "the world");
  CheckId(joint, commands_[robot].size(), RobotName(robot));
  return commands_[robot][joint];
}

const Actuators::JointCommand& Actuators::Command(RobotId robot, JointId joint) const {
  return const_cast<Actuators*>(this)->Command(robot, joint);
}

void Actuators::SetJointTarget(RobotId robot, JointId joint, double position) {
  JointCommand& c = Command(robot, joint);
  c.mode = JointMode::kPosition;
  c.target = position;
  if (!std::isfinite(position)) Reject(robot, joint);
}

void Actuators::SetJointVelocity(RobotId robot, JointId joint, double velocity) {
  JointCommand& c = Command(robot, joint);
  c.mode = JointMode::kVelocity;
  c.target = velocity;
  if (!std::isfinite(velocity)) Reject(robot, joint);
}

void Actuators::SetJointPassive(RobotId robot, JointId joint) {
  JointCommand& c = Command(robot, joint);
  c.mode = JointMode::kPassive;
  c.target = 0.0;
}

JointMode Actuators::mode(RobotId robot, JointId joint) const { return Command(robot, joint).mode; }

double Actuators::target(RobotId robot, JointId joint) const {
  return Command(robot, joint).target;
}

void Actuators::Reject(RobotId robot, JointId joint) {
  // a controller that computes NaN ends the run like a blow-up would, before the value
  // reaches the engine
  JointCommand& c = commands_[robot][joint];
  c.mode = JointMode::kPassive;
  c.target = 0.0;
  if (rejection_.empty()) {
    rejection_ = RobotPrefix(robot, models_.size());
    rejection_.append("non-finite target for joint '")
        .append(models_[robot]->joints[joint].name)
        .append("'");
  }
}

void Actuators::Motors(const PhysicsEngine& engine,
                       const std::vector<std::unique_ptr<MessageBus>>& buses,
                       WorldMotors& motors) const {
  motors.resize(models_.size());
  for (std::size_t r = 0; r < models_.size(); ++r) {
    const std::vector<ModelJoint>& joints = models_[r]->joints;
    const MessageBus& liveness = *buses[r];  // a dead module's joints go limp
    std::vector<JointMotor>& out = motors[r];
    out.resize(joints.size());
    const int robot = static_cast<int>(r);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const ModelJoint& mj = joints[j];
      const JointCommand& js = commands_[r][j];
      double velocity = 0.0;
      double force;
      if (js.mode != JointMode::kPassive &&
          (mj.module < 0 || liveness.alive(ModuleId(mj.module)))) {
        if (js.mode == JointMode::kPosition) {
          // a servo never aims past its joint's range: fighting the stop only costs solver
          // accuracy
          const double target = mj.limited ? std::clamp(js.target, mj.lower, mj.upper) : js.target;
          velocity = ServoVelocity(mj.kp, target, engine.JointPosition(robot, static_cast<int>(j)),
                                   mj.velocity);
        } else {
          velocity = mj.velocity > 0 ? std::clamp(js.target, -mj.velocity, mj.velocity) : js.target;
        }
        force = mj.effort;
      } else {
        // passive: Coulomb friction plus viscous damping as a brake towards zero velocity; a
        // brake never adds energy, so any damping stays stable
        force = mj.friction;
        if (mj.damping > 0)
          force += mj.damping * std::abs(engine.JointVelocity(robot, static_cast<int>(j)));
      }
      out[j] = JointMotor{velocity, force};
    }
  }
}

}  // namespace robot3d
