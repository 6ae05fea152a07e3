#include "robot3d/render/camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "robot3d/common/error.h"

namespace robot3d::render {
namespace {

TEST(CameraTest, ParsesModes) {
  EXPECT_EQ(ParseCameraMode("follow"), CameraMode::kFollow);
  EXPECT_EQ(ParseCameraMode("fixed"), CameraMode::kFixed);
  EXPECT_EQ(ParseCameraMode("top"), CameraMode::kTop);
  EXPECT_EQ(ParseCameraMode("orbit"), CameraMode::kOrbit);
  try {
    ParseCameraMode("chase");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "camera 'chase': expected follow, fixed, top or orbit");
  }
}

TEST(CameraTest, FollowSmoothsTheTargetExponentially) {
  CameraOptions options;
  options.smoothing_time = 0.5;
  options.distance = 2;
  Camera camera(options);
  camera.Update(0, Eigen::Vector3d::Zero());
  // a step of the target to x = 1 at t = 0: s(t) = 1 - exp(-t / tau), whatever the sampling
  const Eigen::Vector3d target(1, 0, 0);
  double t = 0;
  for (int i = 0; i < 30; ++i) {
    t += 1.0 / 30;
    camera.Update(t, target);
  }
  EXPECT_NEAR(camera.smoothed_target().x(), 1 - std::exp(-1.0 / 0.5), 1e-12);
  Camera coarse(options);
  coarse.Update(0, Eigen::Vector3d::Zero());
  coarse.Update(0.4, target);
  const CameraView view = coarse.Update(1.0, target);
  EXPECT_NEAR(coarse.smoothed_target().x(), 1 - std::exp(-1.0 / 0.5), 1e-12);
  // the eye keeps its distance and elevation from the smoothed target
  EXPECT_NEAR((view.eye - view.centre).norm(), 2.0, 1e-12);
  EXPECT_NEAR(std::asin((view.eye - view.centre).z() / 2.0), 30 * M_PI / 180, 1e-12);
}

TEST(CameraTest, ZeroSmoothingTracksExactly) {
  CameraOptions options;
  options.smoothing_time = 0;
  Camera camera(options);
  camera.Update(0, Eigen::Vector3d::Zero());
  const CameraView view = camera.Update(0.1, Eigen::Vector3d(3, 4, 0.1));
  EXPECT_TRUE(view.centre.isApprox(Eigen::Vector3d(3, 4, 0.1)));
}

TEST(CameraTest, FixedTopAndOrbitViews) {
  CameraOptions fixed;
  fixed.mode = CameraMode::kFixed;
  fixed.position = {3, 0, 1};
  fixed.look_at = {0, 0, 0.5};
  Camera camera(fixed);
  const CameraView a = camera.Update(0, {10, 10, 0});
  EXPECT_TRUE(a.eye.isApprox(fixed.position));
  EXPECT_TRUE(a.centre.isApprox(fixed.look_at));

  CameraOptions top;
  top.mode = CameraMode::kTop;
  top.distance = 4;
  Camera above(top);
  const CameraView b = above.Update(0, {1, 2, 0.1});
  EXPECT_TRUE(b.eye.isApprox(Eigen::Vector3d(1, 2, 4.1)));
  EXPECT_TRUE(b.up.isApprox(Eigen::Vector3d::UnitY()));

  CameraOptions orbit;
  orbit.mode = CameraMode::kOrbit;
  orbit.distance = 2;
  orbit.orbit_period = 8;
  orbit.smoothing_time = 0;
  Camera around(orbit);
  const CameraView start = around.Update(0, Eigen::Vector3d::Zero());
  const CameraView quarter = around.Update(2, Eigen::Vector3d::Zero());
  const CameraView full = around.Update(8, Eigen::Vector3d::Zero());
  EXPECT_TRUE(full.eye.isApprox(start.eye, 1e-12));
  // a quarter turn later the horizontal direction is rotated by 90 degrees
  const Eigen::Vector2d s = start.eye.head<2>(), q = quarter.eye.head<2>();
  EXPECT_NEAR(s.dot(q), 0, 1e-9);
  EXPECT_GT(s.x() * q.y() - s.y() * q.x(), 0);  // counterclockwise
}

TEST(CameraTest, AutomaticDistanceFramesTheOrganism) {
  Camera camera;
  const CameraView view = camera.Update(0, Eigen::Vector3d::Zero(), 0.5);
  // radius 0.5 m at 45 degrees: 1.4 r / tan(22.5 deg)
  EXPECT_NEAR((view.eye - view.centre).norm(), 1.4 * 0.5 / std::tan(22.5 * M_PI / 180), 1e-9);
  Camera small;
  EXPECT_NEAR((small.Update(0, Eigen::Vector3d::Zero(), 0.01).eye).norm(), 0.4, 1e-9);
}

TEST(CameraTest, ProjectionPutsTheCentreInTheImageCentre) {
  CameraView view;
  view.eye = {2, -3, 1.5};
  view.centre = {0.2, 0.1, 0.3};
  Eigen::Vector2d pixel;
  ASSERT_TRUE(ProjectToPixel(view, 640, 480, view.centre, pixel));
  EXPECT_NEAR(pixel.x(), 320, 1e-9);
  EXPECT_NEAR(pixel.y(), 240, 1e-9);
  // a point above the centre (z up) is higher in the image (smaller y)
  ASSERT_TRUE(ProjectToPixel(view, 640, 480, view.centre + Eigen::Vector3d(0, 0, 0.1), pixel));
  EXPECT_LT(pixel.y(), 240);
  EXPECT_FALSE(ProjectToPixel(view, 640, 480, view.eye + (view.eye - view.centre), pixel));
}

TEST(CameraTest, RejectsBadOptions) {
  CameraOptions bad;
  bad.fov_deg = 0;
  EXPECT_THROW(Camera{bad}, Error);
  CameraOptions same;
  same.mode = CameraMode::kFixed;
  same.position = same.look_at;
  EXPECT_THROW(Camera{same}, Error);
}

}  // namespace
}  // namespace robot3d::render
