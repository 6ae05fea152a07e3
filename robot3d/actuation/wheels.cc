#include "robot3d/actuation/wheels.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot3d/actuation/actuators.h"
#include "robot3d/model/model.h"

namespace robot3d {
namespace {

// A joint counts as a wheel when its axis is within 45 degrees of the robot's y axis.
constexpr double kLateralAxis = std::numbers::sqrt2 / 2;
// A wheel this close to the centre line (m) drives with the mean of both sides.
constexpr double kCentreLine = 1e-3;

}  // namespace

bool WheelSet::has_left() const {
  return std::any_of(wheels.begin(), wheels.end(), [](const Wheel& w) { return w.side > 0; });
}

bool WheelSet::has_right() const {
  return std::any_of(wheels.begin(), wheels.end(), [](const Wheel& w) { return w.side < 0; });
}

double WheelSet::SpeedLimit() const {
  double limit = 0;
  for (const Wheel& w : wheels)
    if (w.max_speed > 0) limit = limit > 0 ? std::min(limit, w.max_speed) : w.max_speed;
  return limit;
}

int WheelSet::UnlimitedWheel() const {
  for (const Wheel& w : wheels)
    if (!(w.max_speed > 0)) return w.joint;
  return -1;
}

std::string WheelSet::Problem(const std::string& file) const {
  if (steerable()) return "";
  if (wheels.empty() && !any_continuous) return file + ": no continuous joints (wheels) to drive";
  if (wheels.empty())
    return file + ": no continuous joint turns about the robot's y axis (a wheel)";
  return file + ": wheels on one side only (" + (has_left() ? "left" : "right") +
         "); the robot cannot steer";
}

namespace {

// the wheels among `joints` in the frame of module `module`'s main link at spawn
WheelSet WheelsIn(const Model& m, int module, const std::vector<int>& joints) {
  WheelSet set;
  set.module = module;
  const ModelLink& frame_link =
      m.links[static_cast<std::size_t>(m.modules[static_cast<std::size_t>(module)].main_link)];
  const Eigen::Isometry3d frame =
      frame_link.body >= 0
          ? m.bodies[static_cast<std::size_t>(frame_link.body)].spawn * frame_link.offset
          : frame_link.offset;
  for (int j : joints) {
    const ModelJoint& joint = m.joints[static_cast<std::size_t>(j)];
    const Eigen::Vector3d axis = frame.linear().transpose() * joint.axis;
    const bool velocity = joint.control == JointControl::kVelocity;
    if (velocity) set.any_continuous = true;
    if (!velocity || std::abs(axis.y()) < kLateralAxis) {
      if (!velocity && joint.actuated()) set.held_joints.push_back(j);
      continue;  // a velocity joint that is not a drive wheel stays passive
    }
    Wheel w;
    w.joint = j;
    w.anchor = frame.inverse() * joint.anchor;
    w.side = w.anchor.y() > kCentreLine ? 1 : w.anchor.y() < -kCentreLine ? -1 : 0;
    // spinning by w about a sideways axis a rolls the robot along +x at w * r * a.y
    w.forward = axis.y() > 0 ? 1.0 : -1.0;
    w.max_speed = joint.velocity;
    set.wheels.push_back(w);
  }
  return set;
}

}  // namespace

WheelSet FindWheels(const Model& m) {
  if (m.modules.empty()) return {};
  std::vector<int> all(m.joints.size());
  for (std::size_t j = 0; j < all.size(); ++j) all[j] = static_cast<int>(j);
  return WheelsIn(
      m, m.root_body >= 0 ? std::max(0, m.bodies[static_cast<std::size_t>(m.root_body)].module) : 0,
      all);
}

WheelSet FindModuleWheels(const Model& m, int module) {
  return WheelsIn(m, module, m.modules[static_cast<std::size_t>(module)].joints);
}

void DriveWheels(Actuators& actuators, RobotId robot, const WheelSet& set, double left,
                 double right) {
  for (const Wheel& w : set.wheels) {
    const double u = w.side > 0 ? left : w.side < 0 ? right : 0.5 * (left + right);
    actuators.SetJointVelocity(robot, JointId{w.joint}, w.forward * u);
  }
  for (int j : set.held_joints) actuators.SetJointTarget(robot, JointId{j}, 0.0);
}

}  // namespace robot3d
