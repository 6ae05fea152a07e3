#pragma once
// The ODE engine (engine "ode", the default): ODE 0.16's QuickStep world with hinge and slider
// joints driven by AMotor / LMotor velocity motors, simple or hash collision spaces per
// robot, contact filtering within a robot and ray geoms. Every ODE handle is inside
// ode_engine.cc; this header names no ODE type.
//
// ODE keeps process-global state (its QuickStep random generator, its message handlers):
// each OdeEngine keeps its own generator state and restores it around its steps, and every
// ODE call of every world is made under one process-wide lock, so that worlds stepped
// interleaved, or from several threads, give the bytes each gives alone.

#include <cstddef>
#include <memory>
#include <vector>

#include "robot3d/physics/physics_engine.h"

namespace robot3d {

/// Collision geoms of one robot above which its geoms sit in a hash space (candidate pairs in
/// about O(n) per step, whatever the robot's shape: ODE's sweep-and-prune space sorts along one
/// axis first and degrades to O(n^2) on a chain across it) instead of a simple space (every
/// pair tested, O(n^2)); robots of at most this many geoms keep the simple space's pair order
/// and so their trajectories.
constexpr std::size_t kHashSpaceGeoms = 256;
/// Robots in one world above which their spaces sit in one hash space, so that the pairs of
/// robots whose geoms may touch are found in about O(n) instead of testing all n(n-1)/2 pairs;
/// worlds up to that size keep the pairwise order their recorded trajectories depend on.
constexpr std::size_t kHashSpaceRobots = 16;

std::unique_ptr<PhysicsEngine> MakeOdeEngine(const std::vector<RobotPlacement>& robots,
                                             const SimOptions& options);

}  // namespace robot3d
