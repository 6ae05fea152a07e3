#pragma once
// Everything one module senses in a control tick, gathered in one call: what
// a module's controller (issue: organism locomotion) reads each tick.

#include <vector>

#include <Eigen/Geometry>

#include "robot3d/sim/state.h"

namespace robot3d {

struct ModuleSensors {
  std::vector<double> ir;                ///< m, per Model::modules[m].ir_sensors, in that order
  std::vector<double> joint_positions;   ///< rad or m, per Model::modules[m].joints
  std::vector<double> joint_velocities;  ///< rad/s or m/s, per Model::modules[m].joints
  ImuReading imu;
  bool touching = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< main link origin, world (m)
};

/// Fills `out` for module `module` from the state as it is now (IR values from
/// the last UpdateIrSensors / BeginControlTick). Reuses `out`'s storage.
void ReadModuleSensors(const State& state, int module, ModuleSensors& out);

/// The same for module `module` of robot `robot` (robot 0 above).
void ReadModuleSensors(const State& state, int robot, int module, ModuleSensors& out);

// Virtual sensors: what a robot would know from a position system, on the ground plane
// (docs/robot3d.md, "Virtual sensors"). Tasks scale them into controller inputs.

/// Where a robot is on the ground: the main link of one of its modules.
struct GroundPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< m, world x and y
  double heading = 0.0;  ///< rad in (-pi, pi]: the link's +x from world +x, counter-clockwise
};

/// The ground pose of module `module` of robot `robot` (its main link), as it is now.
GroundPose ReadGroundPose(const State& state, int robot, int module);

/// Distance and bearing from a pose to a point on the ground.
struct RangeBearing {
  double distance = 0.0;  ///< m
  double bearing = 0.0;   ///< rad in (-pi, pi]: 0 straight ahead, positive to the left
};
RangeBearing Sight(const GroundPose& from, const Eigen::Vector2d& point);

/// True when the pose's position is inside the zone (its rim included).
inline bool InZone(const GroundPose& pose, const TargetZone& zone) {
  return (pose.position - zone.center).norm() <= zone.radius;
}

}  // namespace robot3d
