#pragma once
// Actuators: what the controllers asked of every joint of a world -- a position target for a
// servo, a velocity for a wheel, or nothing (passive) -- and the engine motors that realise it
// each step (servo P-gain, URDF effort and velocity limits, a dead module's joints limp, the
// passive joints' friction and damping as a brake). One part of a world (robot3d/sim/state.h:
// state.actuators()), the same for every engine. Every id is checked (robot3d/common/ids.h).

#include <memory>
#include <string>
#include <vector>

#include "robot3d/actuation/servo.h"
#include "robot3d/comm/message_bus.h"
#include "robot3d/common/ids.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/physics_engine.h"

namespace robot3d {

class Actuators {
 public:
  Actuators() = default;
  /// Every joint of every robot passive. The models must outlive it.
  explicit Actuators(std::vector<const Model*> models);

  /// Servo `joint` to `position` (rad or m) with its kp and URDF limits. A non-finite target
  /// leaves the joint passive and is the world's divergence (rejection()).
  void SetJointTarget(RobotId robot, JointId joint, double position);
  /// Drive `joint` at `velocity` (rad/s or m/s), capped by its URDF limits (wheels).
  void SetJointVelocity(RobotId robot, JointId joint, double velocity);
  /// No motor torque on `joint` (its URDF friction and damping still act).
  void SetJointPassive(RobotId robot, JointId joint);
  JointMode mode(RobotId robot, JointId joint) const;
  double target(RobotId robot, JointId joint) const;

  /// Why the first non-finite command was refused ("robot 1: non-finite target for joint
  /// 'j'"), "" when none was.
  const std::string& rejection() const { return rejection_; }

  /// The motors of the next step of `engine`, one per joint of every robot; `buses[r]` says
  /// which modules of robot r are alive.
  void Motors(const PhysicsEngine& engine, const std::vector<std::unique_ptr<MessageBus>>& buses,
              WorldMotors& motors) const;

 private:
  struct JointCommand {
    JointMode mode = JointMode::kPassive;
    double target = 0.0;
  };
  JointCommand& Command(RobotId robot, JointId joint);
  const JointCommand& Command(RobotId robot, JointId joint) const;
  void Reject(RobotId robot, JointId joint);

  std::vector<const Model*> models_;
  std::vector<std::vector<JointCommand>> commands_;  ///< [robot][Model::joints]
  std::string rejection_;
};

}  // namespace robot3d
