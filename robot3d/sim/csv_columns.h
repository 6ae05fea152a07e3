#pragma once
// The one naming of the CSV columns of a simulation's trace, used by every writer: robot3d
// run --csv, a run directory's hinges.csv and com.csv, evorof replay-organism --csv and
// best/trajectory.csv (docs/robot3d.md, "CSV columns"):
//   t                      time, s
//   <joint>.angle          a joint's position, rad (m0_hinge.angle)
//   com.x, com.y, com.z    the centre of mass, m
// In a world of several robots each robot's columns are prefixed with rK. (r1.com.x).

#include <string>
#include <string_view>

namespace robot3d {

/// "<prefix><joint>.angle"
inline std::string JointAngleColumn(std::string_view joint, std::string_view prefix = {}) {
  std::string column(prefix);
  column.append(joint).append(".angle");
  return column;
}

/// "<prefix>com.<axis>", axis 'x', 'y' or 'z'
inline std::string ComColumn(char axis, std::string_view prefix = {}) {
  std::string column(prefix);
  column.append("com.").push_back(axis);
  return column;
}

/// The prefix of robot k's columns in a world of `robots` robots: "" for one robot, else "rK."
inline std::string RobotColumnPrefix(std::size_t k, std::size_t robots) {
  if (robots <= 1) return {};
  std::string prefix("r");
  prefix.append(std::to_string(k)).append(".");
  return prefix;
}

}  // namespace robot3d
