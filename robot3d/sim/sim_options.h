#pragma once
// Settings of one simulated world: solver, contacts, spawn, divergence
// guard, messages. Defaults are the documented ones (docs/robot3d.md).

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "robot3d/comm/message_bus.h"
#include "robot3d/sim/arena.h"

namespace robot3d {

/// Contact parameters of every contact joint (ODE dContact surface).
struct ContactOptions {
  double friction = 1.0;         ///< Coulomb coefficient between organism parts (ground: arena)
  int max_contacts = 4;          ///< contact points per geom pair
  double soft_erp = 0.2;         ///< contact error reduction per step
  double soft_cfm = 1e-5;        ///< contact constraint force mixing (softness)
  double bounce = 0.0;           ///< restitution
  double bounce_velocity = 0.1;  ///< m/s, minimum approach speed for bounce
};

struct SimOptions {
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< m/s^2
  int iterations = 10;                       ///< QuickStep iterations (see docs/performance.md)
  double over_relaxation = 1.3;              ///< QuickStep SOR factor
  double erp = 0.2;                          ///< joint error reduction per step
  double cfm = 1e-5;                         ///< global constraint force mixing
  ContactOptions contact;
  bool self_collision = true;  ///< contacts between organism bodies not joined by a joint
  /// root link position; default: x = y = 0, lowest collision point `spawn_clearance` above ground
  std::optional<Eigen::Vector3d> spawn;
  double spawn_clearance = 0.001;  ///< m
  double max_distance = 1000.0;    ///< m from the origin: further is divergence
  double max_speed = 1000.0;       ///< m/s or rad/s: faster is divergence
  /// s: a robot's contact with an obstacle or robot it touched less than this long ago
  /// continues the collision event instead of starting one (State::collisions)
  double collision_gap_s = 0.5;
  std::uint64_t seed = 1;          ///< ODE's generator, IR noise, message drops
  Arena arena;
  MessageBusOptions messages;
};

}  // namespace robot3d
