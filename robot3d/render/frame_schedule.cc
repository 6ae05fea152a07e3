#include "robot3d/render/frame_schedule.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "robot3d/common/error.h"

namespace robot3d::render {

std::int64_t StepAtTime(double time, double dt) {
  // ties (exactly half a step) go to the earlier step; 1e-9 absorbs rounding of time / dt
  return static_cast<std::int64_t>(std::ceil(time / dt - 0.5 - 1e-9));
}

FrameSchedule::FrameSchedule(double dt, double fps, double duration) : dt_(dt), fps_(fps) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(dt) || !positive(fps) || !positive(duration)) {
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer),
                  "frame schedule: dt %g s, fps %g and duration %g s must be positive and finite",
                  dt, fps, duration);
    throw Error(buffer);
  }
  total_steps_ = std::max<std::int64_t>(0, StepAtTime(duration, dt));
  const double frames = std::ceil(duration * fps - 1e-9);
  if (frames > 1e7) throw Error("frame schedule: more than 10 million frames");
  const auto count = static_cast<std::int64_t>(frames);
  steps_.reserve(static_cast<std::size_t>(count));
  for (std::int64_t k = 0; k < count; ++k) {
    const double time = static_cast<double>(k) / fps;
    const std::int64_t step = std::min(StepAtTime(time, dt), total_steps_);
    const double error = std::abs(static_cast<double>(step) * dt - time);
    max_error_ = std::max(max_error_, error);
    if (error > 1e-9 * dt) exact_ = false;
    steps_.push_back(step);
  }
}

std::int64_t FrameSchedule::FramesAtStep(std::int64_t step) const {
  const auto range = std::equal_range(steps_.begin(), steps_.end(), step);
  return range.second - range.first;
}

std::int64_t FrameSchedule::FirstFrameAtStep(std::int64_t step) const {
  const auto it = std::lower_bound(steps_.begin(), steps_.end(), step);
  if (it == steps_.end() || *it != step) return -1;
  return it - steps_.begin();
}

}  // namespace robot3d::render
