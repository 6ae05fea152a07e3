#pragma once
// Reads an organism from a URDF file: validation with line numbers
// (tinyxml2), the kinematic tree through urdfdom, the robot3d extension
// elements (modules, ports, docking connections, sensors, servos) and meshes.

#include <map>
#include <string>

#include "robot3d/model/robot_spec.h"

namespace robot3d {

/// How file references inside a URDF are resolved.
struct LoadOptions {
  /// package name -> directory for package://NAME/...; searched before ROS_PACKAGE_PATH.
  std::map<std::string, std::string> packages;
  /// read ROS_PACKAGE_PATH from the environment for package:// URIs
  bool use_ros_package_path = true;
};

/// Parses and validates a URDF file. Throws robot3d::Error naming the file,
/// line and element for every kind of bad input (never crashes on it).
RobotSpec LoadUrdfFile(const std::string& path, const LoadOptions& options = {});

/// Same, from a string; `file` names it in error messages and anchors relative mesh paths.
RobotSpec LoadUrdfString(const std::string& xml, const std::string& file,
                         const LoadOptions& options = {});

/// Resolves a mesh URI (relative path, absolute path, file://, package://NAME/...)
/// against the directory of the URDF file. Returns the path (may not exist).
std::string ResolveMeshPath(const std::string& uri, const std::string& urdf_file,
                            const LoadOptions& options);

}  // namespace robot3d
