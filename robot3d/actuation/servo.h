#pragma once
// Actuators: the hinge servo (position target, P-gain, URDF effort and
// velocity limits) and the wheel (velocity target). Both are realised as
// ODE joint motors: a velocity constraint whose force is capped at the
// joint's effort, which is stable at any gain and costs nothing per step.

#include <algorithm>
#include <cmath>

namespace robot3d {

enum class JointMode : unsigned char {
  kPassive,   ///< no motor torque (only the URDF <dynamics friction>)
  kPosition,  ///< servo to a position target (rad or m)
  kVelocity,  ///< hold a velocity target (rad/s or m/s), e.g. a wheel
};

/// Velocity the servo commands: kp * (target - position), clamped to
/// +-max_velocity when max_velocity > 0.
inline double ServoVelocity(double kp, double target, double position, double max_velocity) {
  const double v = kp * (target - position);
  return max_velocity > 0 ? std::clamp(v, -max_velocity, max_velocity) : v;
}

}  // namespace robot3d

namespace robot3d {

/// The travelling sine of `robot3d run --controller sine`: target of the
/// k-th actuated joint at time t (s), A (rad), f (Hz), phase lag (rad).
inline double TravellingSine(int k, double t, double amplitude, double frequency,
                             double phase_lag) {
  return amplitude * std::sin(2.0 * 3.14159265358979323846 * frequency * t - k * phase_lag);
}

}  // namespace robot3d
