#pragma once
// Settings of one simulated world: the physics engine and its own table, gravity, contacts,
// spawn, divergence guard, messages. Defaults are the documented ones (docs/robot3d.md).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "robot3d/comm/message_bus.h"
#include "robot3d/world/arena.h"

namespace robot3d {

/// The contact model every engine honours, in physical terms (docs/robot3d.md, "Contacts").
struct ContactOptions {
  double friction = 1.0;         ///< Coulomb coefficient between organism parts (ground: arena)
  int max_contacts = 4;          ///< contact points per geom pair
  double bounce = 0.0;           ///< coefficient of restitution in [0, 1]
  double bounce_velocity = 0.1;  ///< m/s, minimum approach speed for bounce (ODE)
  /// Softness: a contact pushes back as a spring-damper on the bodies it joins, of time
  /// constant `time_constant_s` and damping ratio `damping_ratio` (per unit of the pair's
  /// effective mass: stiffness 1/(tau zeta)^2, damping 2/tau). 0: each engine's own table
  /// (ODE contact_erp and contact_cfm, MuJoCo contact_time_s and contact_damping_ratio).
  double time_constant_s = 0.0;
  double damping_ratio = 1.0;

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Number("friction", friction, 0.0, 100.0,
             "Coulomb friction between robot parts and between robots (ground and obstacles: "
             "the arena)");
    v.Integer("points", max_contacts, 1, 64, "contact points per pair of geoms");
    v.Number("restitution", bounce, 0.0, 1.0, "coefficient of restitution (0: no bounce)");
    v.Number("restitution_min_speed_m_s", bounce_velocity, 0.0, 100.0,
             "slowest approach that bounces, m/s (ODE)");
    v.Number("time_constant_s", time_constant_s, 0.0, 10.0,
             "contact softness: spring-damper time constant, s (0: the engine's own table)");
    v.Number("damping_ratio", damping_ratio, 0.01, 100.0,
             "contact softness: damping ratio of the spring-damper");
  }
};

// Each options struct lists its fields once for experiment files (`Fields`, the visitors of
// evorof/common/options.h): [environment.simulation.ode], [environment.simulation.mujoco].

/// ODE's own knobs (engine "ode"): QuickStep and its constraint softness.
struct OdeOptions {
  int iterations = 10;           ///< QuickStep iterations (see docs/performance.md)
  double over_relaxation = 1.3;  ///< QuickStep SOR factor
  double erp = 0.2;              ///< joint error reduction per step
  double cfm = 1e-5;             ///< global constraint force mixing
  double contact_erp = 0.2;      ///< contact error reduction per step
  double contact_cfm = 1e-5;     ///< contact constraint force mixing (softness)

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Integer("iterations", iterations, 1, 1000, "QuickStep iterations");
    v.Number("over_relaxation", over_relaxation, 0.1, 1.9, "QuickStep SOR over-relaxation");
    v.Number("erp", erp, 0.0, 1.0, "joint error reduction per step");
    v.Number("cfm", cfm, 0.0, 1.0, "joint constraint force mixing");
    v.Number("contact_erp", contact_erp, 0.0, 1.0, "contact error reduction per step");
    v.Number("contact_cfm", contact_cfm, 0.0, 1.0, "contact constraint force mixing (softness)");
  }
};

/// MuJoCo's own knobs (engine "mujoco"): its solver and contact softness (docs/robot3d.md).
struct MujocoOptions {
  int iterations = 100;                ///< constraint solver iterations (Newton)
  double tolerance = 1e-8;             ///< solver early-termination tolerance
  double contact_time_s = 0.02;        ///< contact solref time constant (s), >= 2 physics steps
  double contact_damping_ratio = 1.0;  ///< contact solref damping ratio
  /// per motor: its velocity gain is this many times the joint's effective inertia per step
  /// (at 30 an unloaded joint's velocity error falls 31-fold in a step; a wheel carrying a
  /// Scout keeps its speed within 1 %)
  double motor_stiffness = 30;

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Integer("iterations", iterations, 1, 1000, "constraint solver (Newton) iterations");
    v.Number("tolerance", tolerance, 0.0, 1.0, "solver early-termination tolerance");
    v.Number("contact_time_s", contact_time_s, 1e-4, 10.0,
             "contact time constant, s (at least two physics steps)");
    v.Number("contact_damping_ratio", contact_damping_ratio, 0.01, 100.0, "contact damping ratio");
    v.Number("motor_stiffness", motor_stiffness, 0.01, 1e4,
             "motor velocity gain per step, in units of the joint's effective inertia");
  }
};

/// The physics engine of a world and every engine's own knobs. A task's simulation table reads
/// it: `engine`, and the tables `ode` and `mujoco`; only the chosen engine's table acts.
struct EngineOptions {
  std::string engine = "ode";  ///< PhysicsEngineNames(): "ode" or "mujoco"
  ContactOptions contact;      ///< the same on every engine
  OdeOptions ode;
  MujocoOptions mujoco;

  template <class Visitor>
  void Fields(Visitor& v) {
    v.Choice("engine", engine, {"ode", "mujoco"},
             "physics engine (docs/robot3d.md, Engines); mujoco where the build has it");
    v.Table("contact", contact, "contacts on every engine: friction, restitution, softness");
    v.Table("ode", ode, "ODE's settings (engine ode)");
    v.Table("mujoco", mujoco, "MuJoCo's settings (engine mujoco)");
  }
};

struct SimOptions {
  EngineOptions physics;                     ///< the engine, the contacts, each engine's knobs
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< m/s^2
  bool self_collision = true;  ///< contacts between organism bodies not joined by a joint
  /// root link position; default: x = y = 0, lowest collision point `spawn_clearance` above ground
  std::optional<Eigen::Vector3d> spawn;
  double spawn_clearance = 0.001;  ///< m
  double max_distance = 1000.0;    ///< m from the origin: further is divergence
  double max_speed = 1000.0;       ///< m/s or rad/s: faster is divergence
  /// s: a robot's contact with an obstacle or robot it touched less than this long ago
  /// continues the collision event instead of starting one (State::collisions)
  double collision_gap_s = 0.5;
  std::uint64_t seed = 1;  ///< the engine's generator, IR noise, message drops
  Arena arena;
  MessageBusOptions messages;
};

}  // namespace robot3d
