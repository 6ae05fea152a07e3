#pragma once
// Which simulation steps get a video frame. Step n is the state after n steps
// of dt (step 0: the initial state). Frame k shows time k / fps; it is taken at
// the step nearest to that time, so when 1 / fps is a whole number of steps
// (dt = 5 ms at 20, 25, 40, 50 fps; dt = 1/600 s at 30 fps) frame times match
// the fps exactly, otherwise within dt / 2.

#include <cstdint>
#include <vector>

namespace robot3d::render {

class FrameSchedule {
 public:
  /// Frames at fps over a run of `duration` seconds stepped by `dt`; throws robot3d::Error when
  /// dt, fps or duration is not positive and finite. The video covers [0, duration): frames at
  /// k / fps for k = 0 .. frame_count() - 1, i.e. ceil(duration * fps) frames.
  FrameSchedule(double dt, double fps, double duration);

  std::int64_t frame_count() const { return static_cast<std::int64_t>(steps_.size()); }
  /// The step of frame k (0 <= k < frame_count()).
  std::int64_t StepOfFrame(std::int64_t k) const { return steps_[static_cast<std::size_t>(k)]; }
  /// The time frame k shows, k / fps, s.
  double TimeOfFrame(std::int64_t k) const { return static_cast<double>(k) / fps_; }
  /// Whether `step` gets at least one frame.
  bool IsFrameStep(std::int64_t step) const { return FramesAtStep(step) > 0; }
  /// How many frames are taken at `step`: 0 or 1, more when fps > 1 / dt (the same state is
  /// then shown in consecutive frames).
  std::int64_t FramesAtStep(std::int64_t step) const;
  /// Index of the first frame taken at `step`, or -1.
  std::int64_t FirstFrameAtStep(std::int64_t step) const;
  /// True when every frame's time is exactly a whole number of steps (to 1e-9 of a step).
  bool exact() const { return exact_; }
  /// Largest |step * dt - k / fps| over the frames, s.
  double max_time_error() const { return max_error_; }
  const std::vector<std::int64_t>& steps() const { return steps_; }

  /// Steps of the run: round(duration / dt).
  std::int64_t total_steps() const { return total_steps_; }

 private:
  double dt_, fps_;
  std::int64_t total_steps_ = 0;
  bool exact_ = true;
  double max_error_ = 0;
  std::vector<std::int64_t> steps_;
};

/// The step nearest to simulation time `time` (s) for step `dt` (s): round(time / dt) with a
/// tolerance of 1e-9 step for times that are whole numbers of steps.
std::int64_t StepAtTime(double time, double dt);

}  // namespace robot3d::render
