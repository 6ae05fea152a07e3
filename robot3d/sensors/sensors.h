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

}  // namespace robot3d
