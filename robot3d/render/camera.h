#pragma once
// Cameras: follow (tracks a target point, exponentially smoothed), fixed
// (position and look-at), top (looks straight down on the smoothed target),
// orbit (circles the smoothed target).

#include <string_view>

#include <Eigen/Core>

namespace robot3d::render {

enum class CameraMode { kFollow, kFixed, kTop, kOrbit };

/// Parses "follow", "fixed", "top" or "orbit"; throws robot3d::Error otherwise.
CameraMode ParseCameraMode(std::string_view text);

/// Settings of a camera; the fields a mode does not use are ignored.
struct CameraOptions {
  CameraMode mode = CameraMode::kFollow;
  double fov_deg = 45;  ///< vertical field of view, degrees
  /// Distance from the target (follow, orbit) or height above it (top), m; <= 0: chosen at the
  /// first frame from the organism's radius r: 1.4 r / tan(fov / 2), at least 0.4 m (its
  /// diameter then spans about 70% of the image height).
  double distance = 0;
  double elevation_deg = 30;    ///< follow and orbit: angle of the eye above the horizontal
  double azimuth_deg = -70;     ///< follow, orbit start: direction target -> eye, from +x, CCW
  double smoothing_time = 0.5;  ///< time constant of the target's exponential smoothing, s
  double orbit_period = 20;     ///< orbit: seconds per revolution (negative: clockwise)
  Eigen::Vector3d position{1.5, -1.5, 1.0};  ///< fixed: eye position, m
  Eigen::Vector3d look_at{0, 0, 0.05};       ///< fixed: point looked at, m
};

/// Where a frame is seen from.
struct CameraView {
  Eigen::Vector3d eye{1, -1, 1};
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_deg = 45;
};

/// A camera that moves with simulation time.
class Camera {
 public:
  explicit Camera(const CameraOptions& options = {});

  /// The view at simulation time `time` (s, non-decreasing between calls) for a target point
  /// (e.g. the organism's centre of mass) of radius `target_radius` (m). The first call
  /// starts the smoothing at the target itself; afterwards the smoothed target s moves as
  /// s += (1 - exp(-dt / smoothing_time)) (target - s).
  CameraView Update(double time, const Eigen::Vector3d& target, double target_radius = 0.3);

  /// Forgets the smoothing history (the next Update starts at its target).
  void Reset() { started_ = false; }

  const CameraOptions& options() const { return options_; }
  const Eigen::Vector3d& smoothed_target() const { return smoothed_; }

 private:
  CameraOptions options_;
  bool started_ = false;
  double last_time_ = 0;
  double distance_ = 0;
  Eigen::Vector3d smoothed_ = Eigen::Vector3d::Zero();
};

/// Column-major 4x4 matrices for OpenGL: perspective projection and look-at view.
Eigen::Matrix4d PerspectiveMatrix(double fov_deg, double aspect, double near_m, double far_m);
Eigen::Matrix4d LookAtMatrix(const CameraView& view);

/// Projects a world point to pixel coordinates (x from the left, y from the top) of a
/// width x height image; returns false when the point is behind the camera.
bool ProjectToPixel(const CameraView& view, int width, int height, const Eigen::Vector3d& point,
                    Eigen::Vector2d& pixel);

}  // namespace robot3d::render
