#pragma once
// The control loop of a task: a control tick is `steps_per_tick` physics steps of
// `physics_dt_s`; a task senses at the start of a tick, steps its controllers, sets the
// actuators, then runs the tick's physics with StepTick. The organism world, the wheeled
// world and the target zone all run their ticks through it (docs/architecture.md).

#include <functional>

#include "robot3d/sim/state.h"

namespace robot3d {

/// Called after every physics step of a tick (a recorder taking video frames, a trace).
using StepObserver = std::function<void(const State&)>;

/// How a task's ticks are timed.
struct ControlTiming {
  double physics_dt_s = 0.005;
  int steps_per_tick = 10;

  /// s per control tick
  double tick_s() const { return physics_dt_s * steps_per_tick; }
  /// The control ticks of `duration_s` (at least one): its length rounded to whole ticks.
  long TicksIn(double duration_s) const;
};

/// The physics of one control tick: `timing.steps_per_tick` steps of `timing.physics_dt_s`,
/// calling `observer` (when set) after each; it stops early once the world has diverged.
void StepTick(State& state, const ControlTiming& timing, const StepObserver& observer = {});

}  // namespace robot3d
