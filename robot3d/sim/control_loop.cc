#include "robot3d/sim/control_loop.h"

#include <algorithm>
#include <cmath>

namespace robot3d {

long ControlTiming::TicksIn(double duration_s) const {
  return std::max(1L, std::lround(duration_s / tick_s()));
}

void StepTick(State& state, const ControlTiming& timing, const StepObserver& observer) {
  for (int k = 0; k < timing.steps_per_tick && !state.diverged(); ++k) {
    state.Step(timing.physics_dt_s);
    if (observer) observer(state);
  }
}

}  // namespace robot3d
