#include "evorof/tasks/pole_physics.h"

#include <cmath>

namespace evorof {

void SinglePole::Step(bool push_right) {
  constexpr double kTotalMass = kMassCart + kMassPole;
  constexpr double kPoleMassLength = kMassPole * kHalfLength;
  constexpr double kFourThirds = 1.3333333333333;
  const double force = push_right ? kForce : -kForce;
  auto& [x, x_dot, theta, theta_dot] = state;
  const double cos_theta = std::cos(theta);
  const double sin_theta = std::sin(theta);
  const double temp = (force + kPoleMassLength * theta_dot * theta_dot * sin_theta) / kTotalMass;
  const double theta_acc =
      (kGravity * sin_theta - cos_theta * temp) /
      (kHalfLength * (kFourThirds - kMassPole * cos_theta * cos_theta / kTotalMass));
  const double x_acc = temp - kPoleMassLength * theta_acc * cos_theta / kTotalMass;
  x += kTau * x_dot;
  x_dot += kTau * x_acc;
  theta += kTau * theta_dot;
  theta_dot += kTau * theta_acc;
}

bool SinglePole::Failed() const {
  return !(std::abs(state[0]) <= kTrackLimit && std::abs(state[2]) <= kAngleLimit);
}

void DoublePole::StandardStart() {
  state = {};
  state[2] = kStartAngle;
}

void DoublePole::Derivatives(double force, const State& s, State& d) {
  const double cos1 = std::cos(s[2]), sin1 = std::sin(s[2]);
  const double cos2 = std::cos(s[4]), sin2 = std::sin(s[4]);
  const double gsin1 = kGravity * sin1, gsin2 = kGravity * sin2;
  const double ml1 = kHalfLength1 * kMassPole1;
  const double ml2 = kHalfLength2 * kMassPole2;
  const double temp1 = kPoleFriction * s[3] / ml1;
  const double temp2 = kPoleFriction * s[5] / ml2;
  const double fi1 = ml1 * s[3] * s[3] * sin1 + 0.75 * kMassPole1 * cos1 * (temp1 + gsin1);
  const double fi2 = ml2 * s[5] * s[5] * sin2 + 0.75 * kMassPole2 * cos2 * (temp2 + gsin2);
  const double mi1 = kMassPole1 * (1 - 0.75 * cos1 * cos1);
  const double mi2 = kMassPole2 * (1 - 0.75 * cos2 * cos2);
  d[1] = (force + fi1 + fi2) / (mi1 + mi2 + kMassCart);
  d[3] = -0.75 * (d[1] * cos1 + gsin1 + temp1) / kHalfLength1;
  d[5] = -0.75 * (d[1] * cos2 + gsin2 + temp2) / kHalfLength2;
}

void DoublePole::Rk4Step(double force) {
  // the same sequence of operations as NEAT 1.2's CartPole::rk4
  const State& y = state;
  State dydx{}, dym{}, dyt{}, yt{};
  Derivatives(force, y, dydx);
  dydx[0] = y[1];
  dydx[2] = y[3];
  dydx[4] = y[5];
  const double hh = kH * 0.5, h6 = kH / 6.0;
  for (int i = 0; i < 6; ++i) yt[i] = y[i] + hh * dydx[i];
  Derivatives(force, yt, dyt);
  dyt[0] = yt[1];
  dyt[2] = yt[3];
  dyt[4] = yt[5];
  for (int i = 0; i < 6; ++i) yt[i] = y[i] + hh * dyt[i];
  Derivatives(force, yt, dym);
  dym[0] = yt[1];
  dym[2] = yt[3];
  dym[4] = yt[5];
  for (int i = 0; i < 6; ++i) {
    yt[i] = y[i] + kH * dym[i];
    dym[i] += dyt[i];
  }
  Derivatives(force, yt, dyt);
  dyt[0] = yt[1];
  dyt[2] = yt[3];
  dyt[4] = yt[5];
  State out;
  for (int i = 0; i < 6; ++i) out[i] = y[i] + h6 * (dydx[i] + dyt[i] + 2.0 * dym[i]);
  state = out;
}

void DoublePole::Act(double output) {
  const double force = (output - 0.5) * kForceMagnitude * 2.0;
  Rk4Step(force);
  Rk4Step(force);
}

bool DoublePole::Failed() const {
  return !(std::abs(state[0]) <= kTrackLimit && std::abs(state[2]) <= kAngleLimit &&
           std::abs(state[4]) <= kAngleLimit);
}

}  // namespace evorof
