#pragma once
// Cart-pole physics of the standard benchmarks (../docs/configuration.md, tasks).
//
// Single pole: Barto, Sutton & Anderson 1983, Euler with tau = 0.02 s.
// Double pole: NEAT 1.2 experiments.cpp, RK4 with h = 0.01 s, two steps per
// decision. Lengths are half-lengths in m, masses in kg, angles in rad.

#include <array>

namespace evorof {

/// Single pole on a cart; state x [m], x' [m/s], theta [rad], theta' [rad/s].
class SinglePole {
 public:
  static constexpr double kGravity = 9.8;           ///< m/s^2
  static constexpr double kMassCart = 1.0;          ///< kg
  static constexpr double kMassPole = 0.1;          ///< kg
  static constexpr double kHalfLength = 0.5;        ///< m
  static constexpr double kForce = 10.0;            ///< N, bang-bang
  static constexpr double kTau = 0.02;              ///< s per decision
  static constexpr double kTrackLimit = 2.4;        ///< m
  static constexpr double kAngleLimit = 0.2094384;  ///< rad (12 degrees)

  std::array<double, 4> state{};  ///< x, x', theta, theta'

  /// One Euler step with +kForce when `push_right`, else -kForce.
  void Step(bool push_right);
  bool Failed() const;
};

/// Two poles on a cart; state x, x', theta1, theta1', theta2, theta2'.
class DoublePole {
 public:
  static constexpr double kGravity = -9.8;           ///< m/s^2 (NEAT's sign)
  static constexpr double kMassCart = 1.0;           ///< kg
  static constexpr double kMassPole1 = 0.1;          ///< kg
  static constexpr double kMassPole2 = 0.01;         ///< kg
  static constexpr double kHalfLength1 = 0.5;        ///< m
  static constexpr double kHalfLength2 = 0.05;       ///< m
  static constexpr double kPoleFriction = 0.000002;  ///< MUP
  static constexpr double kForceMagnitude = 10.0;    ///< N
  static constexpr double kH = 0.01;                 ///< s per RK4 step
  static constexpr double kTrackLimit = 2.4;         ///< m
  static constexpr double kAngleLimit = 0.628329;    ///< rad (36 degrees)
  static constexpr double kStartAngle = 0.07;        ///< rad, theta1 at the standard start

  using State = std::array<double, 6>;
  State state{};

  /// The standard start: theta1 = 0.07 rad, everything else 0.
  void StandardStart();
  /// Accelerations of `s` under `force` [N] into d[1], d[3], d[5].
  static void Derivatives(double force, const State& s, State& d);
  /// One RK4 step of kH seconds.
  void Rk4Step(double force);
  /// One decision: force = (output - 0.5) * 2 * 10 N for two RK4 steps (0.02 s).
  void Act(double output);
  bool Failed() const;
};

}  // namespace evorof
