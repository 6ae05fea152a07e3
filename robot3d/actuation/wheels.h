#pragma once
// Wheels: the continuous joints of a robot that roll it over the ground, found
// from the geometry of the model (never from joint names), and driven at a
// target angular speed per side (differential drive).
//
// The robot frame is the main link of the module that owns the root body, at
// spawn: +x forward, +y left (for one module's wheels: that module's main link).
// A velocity-controlled joint (a continuous joint, unless <robot3d:servo control>
// says otherwise) whose axis is within 45 degrees of the frame's y axis is a
// drive wheel; it is on the left (y > 0) or on the right by where its anchor
// sits. Any other velocity-controlled joint (a caster, a spinning sensor) is not
// driven.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot3d/common/ids.h"

namespace robot3d {

struct Model;
class Actuators;

/// One drive wheel of a robot.
struct Wheel {
  int joint = -1;          ///< index into Model::joints
  int side = 0;            ///< +1 left (y > 0 in the robot frame), -1 right, 0 on the centre line
  double forward = 1.0;    ///< +1 or -1: the sign of a joint velocity that drives the robot forward
  double max_speed = 0.0;  ///< the URDF velocity limit (rad/s); 0 when the URDF gives none
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< in the frame, at spawn (m)
};

/// The drive wheels of a robot and the frame they were found in.
struct WheelSet {
  std::vector<Wheel> wheels;
  int module = 0;                ///< the module whose main link is the robot frame
  std::vector<int> held_joints;  ///< the other actuated joints (e.g. a Scout's head hinge)
  bool any_continuous = false;   ///< velocity-controlled joints exist (wheels or not)
  bool has_left() const;
  bool has_right() const;
  /// The lowest URDF velocity limit of the wheels that have one (rad/s); 0 when none has.
  /// One speed scale for every wheel, so that equal speeds on both sides drive straight.
  double SpeedLimit() const;
  /// The joint (Model::joints index) of the first wheel without a velocity limit; -1: none.
  int UnlimitedWheel() const;
  /// Can steer: a wheel on each side.
  bool steerable() const { return has_left() && has_right(); }
  /// Why `model` cannot be driven ("" when it can): no continuous joint, none sideways, one
  /// side only. `file` names the robot in the message.
  std::string Problem(const std::string& file) const;
};

/// Finds the drive wheels of `model` (see the header comment).
WheelSet FindWheels(const Model& model);
/// The drive wheels among the joints of module `module` of `model`, in the frame of the
/// module's main link.
WheelSet FindModuleWheels(const Model& model, int module);

/// Drives robot `robot` through a world's actuators: every left wheel at `left`, every right
/// wheel at `right` (rad/s, positive forward), a wheel on the centre line at their mean; each
/// capped at its URDF velocity limit and its effort. The held joints servo to 0.
void DriveWheels(Actuators& actuators, RobotId robot, const WheelSet& wheels, double left,
                 double right);

}  // namespace robot3d
