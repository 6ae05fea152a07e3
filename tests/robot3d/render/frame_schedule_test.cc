#include "robot3d/render/frame_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot3d/common/error.h"

namespace robot3d::render {
namespace {

TEST(FrameScheduleTest, WholeStepsPerFrameAreExact) {
  // 5 ms steps at 40 fps: every 5th step, 20 s -> 800 frames
  const FrameSchedule schedule(0.005, 40, 20);
  EXPECT_EQ(schedule.frame_count(), 800);
  EXPECT_EQ(schedule.total_steps(), 4000);
  EXPECT_TRUE(schedule.exact());
  for (std::int64_t k = 0; k < schedule.frame_count(); ++k)
    EXPECT_EQ(schedule.StepOfFrame(k), 5 * k);
  EXPECT_TRUE(schedule.IsFrameStep(0));
  EXPECT_TRUE(schedule.IsFrameStep(3995));
  EXPECT_FALSE(schedule.IsFrameStep(4000));  // the video covers [0, 20)
  EXPECT_FALSE(schedule.IsFrameStep(7));
  EXPECT_EQ(schedule.FirstFrameAtStep(10), 2);
}

TEST(FrameScheduleTest, ThirtyFpsOnFiveMsStepsTakesTheNearestStep) {
  const FrameSchedule schedule(0.005, 30, 20);
  EXPECT_EQ(schedule.frame_count(), 600);
  EXPECT_FALSE(schedule.exact());
  EXPECT_LE(schedule.max_time_error(), 0.0025 + 1e-12);
  EXPECT_NEAR(schedule.max_time_error(), 0.005 / 3, 1e-9);
  // frame k at k / 30 s: step round(k * 20 / 3)
  EXPECT_EQ(schedule.StepOfFrame(1), 7);
  EXPECT_EQ(schedule.StepOfFrame(2), 13);
  EXPECT_EQ(schedule.StepOfFrame(3), 20);
  for (std::int64_t k = 1; k < schedule.frame_count(); ++k) {
    EXPECT_GT(schedule.StepOfFrame(k), schedule.StepOfFrame(k - 1));
    EXPECT_NEAR(schedule.StepOfFrame(k) * 0.005, schedule.TimeOfFrame(k), 0.0025 + 1e-12);
  }
  // dt = 1/600 s: 20 steps per frame, exact
  EXPECT_TRUE(FrameSchedule(1.0 / 600, 30, 20).exact());
}

TEST(FrameScheduleTest, FrameCountCoversTheDuration) {
  EXPECT_EQ(FrameSchedule(0.001, 30, 1).frame_count(), 30);
  EXPECT_EQ(FrameSchedule(0.001, 30, 1.01).frame_count(), 31);
  EXPECT_EQ(FrameSchedule(0.001, 30, 0.01).frame_count(), 1);
  EXPECT_EQ(FrameSchedule(0.001, 25, 0.1).frame_count(), 3);  // 0.1 * 25 = 2.5 -> 3
}

TEST(FrameScheduleTest, FasterThanTheStepRepeatsStates) {
  // 100 steps per second at 240 fps: 2 or 3 frames per step
  const FrameSchedule schedule(0.01, 240, 1);
  EXPECT_EQ(schedule.frame_count(), 240);
  std::int64_t frames = 0;
  for (std::int64_t step = 0; step <= schedule.total_steps(); ++step) {
    frames += schedule.FramesAtStep(step);
    EXPECT_LE(schedule.FramesAtStep(step), 3);
  }
  EXPECT_EQ(frames, 240);
}

TEST(FrameScheduleTest, RejectsNonPositiveValues) {
  EXPECT_THROW(FrameSchedule(0, 30, 1), Error);
  EXPECT_THROW(FrameSchedule(0.005, -1, 1), Error);
  EXPECT_THROW(FrameSchedule(0.005, 30, 0), Error);
  EXPECT_THROW(FrameSchedule(0.005, NAN, 1), Error);
}

TEST(FrameScheduleTest, StepAtTimeRoundsToTheNearestStep) {
  EXPECT_EQ(StepAtTime(0.0, 0.005), 0);
  EXPECT_EQ(StepAtTime(2.5, 0.005), 500);
  EXPECT_EQ(StepAtTime(0.1, 0.001), 100);  // 0.1 / 0.001 = 100.00000000000001
  EXPECT_EQ(StepAtTime(0.0074, 0.005), 1);
  EXPECT_EQ(StepAtTime(0.0076, 0.005), 2);
}

}  // namespace
}  // namespace robot3d::render
