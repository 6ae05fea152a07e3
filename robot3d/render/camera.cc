#include "robot3d/render/camera.h"

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "robot3d/common/error.h"

namespace robot3d::render {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Eigen::Vector3d Direction(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * kDegree;
  const double e = elevation_deg * kDegree;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

}  // namespace

CameraMode ParseCameraMode(std::string_view text) {
  if (text == "follow") return CameraMode::kFollow;
  if (text == "fixed") return CameraMode::kFixed;
  if (text == "top") return CameraMode::kTop;
  if (text == "orbit") return CameraMode::kOrbit;
  throw Error("camera '" + std::string(text) + "': expected follow, fixed, top or orbit");
}

Camera::Camera(const CameraOptions& options) : options_(options) {
  if (!(options_.fov_deg > 1 && options_.fov_deg < 170)) {
    throw Error("camera: field of view " + std::to_string(options_.fov_deg) +
                " degrees is out of range (1..170)");
  }
  if (!(options_.smoothing_time >= 0) || !std::isfinite(options_.distance) ||
      !options_.position.allFinite() || !options_.look_at.allFinite()) {
    throw Error("camera: smoothing time, distance, position and look-at must be finite");
  }
  if (options_.mode == CameraMode::kFixed && (options_.position - options_.look_at).norm() < 1e-9) {
    throw Error("camera: the fixed camera's position and look-at point coincide");
  }
}

CameraView Camera::Update(double time, const Eigen::Vector3d& target, double target_radius) {
  if (!started_) {
    started_ = true;
    smoothed_ = target;
    last_time_ = time;
    // frame the organism: its diameter takes about 70% of the image height
    const double half_fov = 0.5 * options_.fov_deg * kDegree;
    distance_ = options_.distance > 0
                    ? options_.distance
                    : std::max(0.4, 1.4 * std::max(target_radius, 0.05) / std::tan(half_fov));
  } else if (target.allFinite()) {
    const double dt = std::max(time - last_time_, 0.0);
    last_time_ = std::max(time, last_time_);
    const double alpha =
        options_.smoothing_time > 0 ? 1.0 - std::exp(-dt / options_.smoothing_time) : 1.0;
    smoothed_ += alpha * (target - smoothed_);
  }
  CameraView view;
  view.fov_deg = options_.fov_deg;
  switch (options_.mode) {
    case CameraMode::kFixed:
      view.eye = options_.position;
      view.centre = options_.look_at;
      break;
    case CameraMode::kFollow:
      view.centre = smoothed_;
      view.eye = smoothed_ + distance_ * Direction(options_.azimuth_deg, options_.elevation_deg);
      break;
    case CameraMode::kOrbit: {
      const double turns = options_.orbit_period != 0 ? time / options_.orbit_period : 0.0;
      view.centre = smoothed_;
      view.eye = smoothed_ + distance_ * Direction(options_.azimuth_deg + 360.0 * turns,
                                                   options_.elevation_deg);
      break;
    }
    case CameraMode::kTop:
      view.centre = smoothed_;
      view.eye = smoothed_ + Eigen::Vector3d(0, 0, distance_);
      view.up = Eigen::Vector3d::UnitY();
      break;
  }
  // a view straight along the up vector needs another up
  if ((view.eye - view.centre).normalized().cross(view.up).norm() < 1e-6) {
    view.up = Eigen::Vector3d::UnitY();
  }
  return view;
}

Eigen::Matrix4d PerspectiveMatrix(double fov_deg, double aspect, double near_m, double far_m) {
  const double f = 1.0 / std::tan(0.5 * fov_deg * kDegree);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4d LookAtMatrix(const CameraView& view) {
  const Eigen::Vector3d forward = (view.centre - view.eye).normalized();
  const Eigen::Vector3d side = forward.cross(view.up).normalized();
  const Eigen::Vector3d up = side.cross(forward);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = side.transpose();
  m.block<1, 3>(1, 0) = up.transpose();
  m.block<1, 3>(2, 0) = -forward.transpose();
  m(0, 3) = -side.dot(view.eye);
  m(1, 3) = -up.dot(view.eye);
  m(2, 3) = forward.dot(view.eye);
  return m;
}

bool ProjectToPixel(const CameraView& view, int width, int height, const Eigen::Vector3d& point,
                    Eigen::Vector2d& pixel) {
  const Eigen::Matrix4d m =
      PerspectiveMatrix(view.fov_deg, static_cast<double>(width) / height, 0.01, 100.0) *
      LookAtMatrix(view);
  const Eigen::Vector4d clip = m * point.homogeneous();
  if (clip.w() <= 0) return false;
  const double x = clip.x() / clip.w();
  const double y = clip.y() / clip.w();
  pixel = {(x + 1) * 0.5 * width, (1 - y) * 0.5 * height};
  return true;
}

}  // namespace robot3d::render
