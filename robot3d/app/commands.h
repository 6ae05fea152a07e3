#pragma once
// The subcommands of build/bin/robot3d: run, bench, check.

#include <cstdint>
#include <string>
#include <vector>

#include "robot3d/render/state_scene.h"

namespace robot3d::app {

struct RunSettings {
  std::vector<std::string> morphologies;  ///< one URDF per robot of the world
  std::string controller = "sine";        ///< "none", "sine" or "wheels"
  double amplitude = 0.6;                 ///< rad
  double frequency = 0.5;                 ///< Hz
  double phase_lag_deg = 90.0;            ///< degrees
  std::vector<std::string> sine_files;    ///< --sine FILE per robot, or one for all
  double duration = 10.0;                 ///< s
  double dt = 0.005;                      ///< s
  std::uint64_t seed = 1;
  std::string engine = "ode";  ///< physics engine (PhysicsEngineNames)
  int iterations = 10;         ///< QuickStep iterations (engine ode)
  std::string arena;
  std::vector<std::string> spawns;        ///< --spawn X,Y[,Z] per robot (all or none)
  std::vector<double> headings_deg;       ///< --heading per robot, or one for all
  std::vector<double> rolls_deg;          ///< --roll per robot, or one for all
  std::vector<double> pitches_deg;        ///< --pitch per robot, or one for all
  bool rest = false;                      ///< --rest: every robot in its lowest-energy pose
  std::vector<std::string> wheel_speeds;  ///< --wheel-speed L,R (rad/s) per robot, or one for all
  std::string csv;
  std::vector<std::string> packages;  ///< NAME=DIR
  bool strict = false;  ///< unknown URDF attributes, missing visual meshes are errors (--strict)
  render::RecordingFlags recording;   ///< --video, --frames, --snapshot, --filmstrip, ...
};

/// Where `robot3d run` (and the Python module's World) puts the robots of a world that
/// neither the arena's spawn lines nor --spawn place: side by side along -y from the origin,
/// neighbours half their larger horizontal extents plus 0.2 m apart (x, y in m).
std::vector<Eigen::Vector2d> SideBySide(const std::vector<const Model*>& models);

/// Simulates and prints the summary JSON as the last stdout line; returns the exit code.
int Run(const RunSettings& settings, bool bench);

/// Validates and describes a morphology (and, with an engine other than ODE, builds it on that
/// engine); returns the exit code.
int Check(const std::string& morphology, const std::vector<std::string>& packages,
          bool strict = false, const std::string& engine = "ode");

/// The summary JSON `robot3d check` prints as its last line (counts, mass, descriptors; the
/// Python module's robot3d.check), without printing; throws robot3d::Error for bad input.
std::string CheckSummaryJson(const std::string& morphology,
                             const std::vector<std::string>& packages, bool strict = false,
                             const std::string& engine = "ode");

/// What `robot3d export` writes.
struct ExportSettings {
  std::string morphology;
  std::string mjcf;   ///< output MJCF file
  std::string arena;  ///< optional arena file
  std::vector<std::string> packages;
  bool strict = false;
};

/// Writes the morphology (resting on the ground, in the arena) as MJCF; returns the exit code.
int Export(const ExportSettings& settings);

}  // namespace robot3d::app
