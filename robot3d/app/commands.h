#pragma once
// The subcommands of build/bin/robot3d: run, bench, check.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot3d/render/state_scene.h"

namespace robot3d::app {

struct RunSettings {
  std::string morphology;
  std::string controller = "sine";  ///< "none" or "sine"
  double amplitude = 0.6;           ///< rad
  double frequency = 0.5;           ///< Hz
  double phase_lag_deg = 90.0;      ///< degrees
  double duration = 10.0;           ///< s
  double dt = 0.005;                ///< s
  std::uint64_t seed = 1;
  int iterations = 10;  ///< QuickStep iterations
  std::string arena;
  std::optional<Eigen::Vector3d> spawn;
  std::string csv;
  std::vector<std::string> packages;  ///< NAME=DIR
  render::RecordingFlags recording;   ///< --video, --frames, --snapshot, --filmstrip, ...
};

/// Simulates and prints the summary JSON as the last stdout line; returns the exit code.
int Run(const RunSettings& settings, bool bench);

/// Validates and describes a morphology; returns the exit code.
int Check(const std::string& morphology, const std::vector<std::string>& packages);

}  // namespace robot3d::app
