#pragma once
// The MuJoCo engine (engine "mujoco", MuJoCo 2.2.2 from Debian's libmujoco-dev): the world as
// MJCF (robot3d/physics/mjcf_writer.h) compiled by MuJoCo from memory, stepped with its
// implicit integrator; each joint's motor is a velocity actuator whose gain follows the
// joint's inertia (docs/robot3d.md, "Engines"). Every MuJoCo type is inside mujoco_engine.cc;
// this header names none. MuJoCo keeps no global state a world depends on: worlds may be
// stepped from several threads at once.

#include <memory>
#include <string>
#include <vector>

#include "robot3d/physics/mjcf_writer.h"
#include "robot3d/physics/physics_engine.h"

namespace robot3d {

std::unique_ptr<PhysicsEngine> MakeMujocoEngine(const std::vector<RobotPlacement>& robots,
                                                const SimOptions& options);

/// What MuJoCo made of an MJCF document: its compiler's message ("" when it compiled) and, per
/// body (the world first) and per joint at the zero configuration, what it computed.
struct MjcfReport {
  std::string error;
  std::vector<std::string> bodies;
  std::vector<double> masses;              ///< kg, per body
  std::vector<Eigen::Vector3d> inertias;   ///< kg m^2, principal moments ascending, per body
  std::vector<Eigen::Vector3d> positions;  ///< m, world, per body frame
  std::vector<std::string> joints;
  std::vector<Eigen::Vector3d> joint_axes;     ///< world, per joint
  std::vector<Eigen::Vector3d> joint_anchors;  ///< m, world, per joint
  int actuators = 0;
};

/// Loads `mjcf` with MuJoCo's own mj_loadXML (from memory, beside it the `files` it refers to:
/// MjcfFiles) and reports on it.
MjcfReport LoadMjcfReport(const std::string& mjcf, const std::vector<MjcfFile>& files = {});

}  // namespace robot3d
