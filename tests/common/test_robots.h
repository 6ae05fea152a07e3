#pragma once
// Small URDF robots the physics tests build their references on, as text.

#include <cmath>
#include <string>

namespace robot3d::test {

/// A solid cube of `mass` kg and edge `size` m (I = m s^2 / 6 about each axis).
inline std::string BoxUrdf(double mass, double size) {
  const double i = mass * size * size / 6.0;
  return "<robot name='box'><link name='box'><inertial><mass value='" + std::to_string(mass) +
         "'/><inertia ixx='" + std::to_string(i) + "' iyy='" + std::to_string(i) + "' izz='" +
         std::to_string(i) + "'/></inertial><collision><geometry><box size='" +
         std::to_string(size) + " " + std::to_string(size) + " " + std::to_string(size) +
         "'/></geometry></collision></link></robot>";
}

/// A bob of 1 kg (a 5 cm sphere: I = 1e-3 kg m^2 about its centre) at distance `length` below a
/// hinge about +y fixed to the world 2 m up, displaced by `theta0` from the vertical.
inline std::string PendulumUrdf(double length, double theta0) {
  const double x = length * std::sin(theta0), z = -length * std::cos(theta0);
  return "<robot name='pendulum'><link name='world'/><link name='bob'><inertial><origin xyz='" +
         std::to_string(x) + " 0 " + std::to_string(z) +
         "'/><mass value='1'/><inertia ixx='1e-3' iyy='1e-3' izz='1e-3'/></inertial></link>"
         "<joint name='pivot' type='continuous'><parent link='world'/><child link='bob'/>"
         "<origin xyz='0 0 2'/><axis xyz='0 1 0'/></joint></robot>";
}

}  // namespace robot3d::test
