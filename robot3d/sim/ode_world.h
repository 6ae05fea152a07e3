#pragma once
// The ODE objects of one State: world, spaces, contact group, ground, meshes,
// and per robot the handles of its bodies, geoms, joints and rays; destroyed
// together.
//
// Private to robot3d: included only by robot3d's own .cc files (sim/,
// sensors/), never by a header. Nothing outside robot3d sees an ODE type.

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <ode/ode.h>

#include "robot3d/model/robot_spec.h"
#include "robot3d/sim/state.h"

namespace robot3d {

// the ODE objects of one world; destroyed together
struct State::Ode {
  /// the ODE side of one non-fixed joint
  struct Joint {
    dJointID id = nullptr;     ///< hinge or slider (with the URDF stops)
    dJointID motor = nullptr;  ///< AMotor / LMotor on the same axis: servo, wheel, brake
    bool hinge = true;
  };
  /// the ODE objects of one robot
  struct Robot {
    dSpaceID space = nullptr;     ///< its collision geoms: a simple space, a hash space when many
    std::vector<dBodyID> bodies;  ///< per Model::bodies; body data: the body index
    std::vector<dGeomID> geoms;   ///< per Model::collisions; geom data: index into geom_owner
    std::vector<dGeomID> rays;    ///< per Model::ir_sensors
    std::vector<Joint> joints;    ///< per Model::joints
    /// body slot pairs whose contacts are filtered (joined, fused, overlapping at spawn), each
    /// as the key low * slots + high, sorted and distinct once SortExclusions() ran; the last
    /// slot (bodies) is the static world. Memory and look-up scale with the pairs, not bodies^2.
    std::vector<std::uint64_t> excluded;
    int slots = 0;

    std::uint64_t PairKey(int a, int b) const {
      const auto low = static_cast<std::uint64_t>(std::min(a, b));
      const auto high = static_cast<std::uint64_t>(std::max(a, b));
      return low * static_cast<std::uint64_t>(slots) + high;
    }
    bool Excluded(int a, int b) const {
      return std::binary_search(excluded.begin(), excluded.end(), PairKey(a, b));
    }
    void Exclude(int a, int b) { excluded.push_back(PairKey(a, b)); }
    void SortExclusions() {
      std::sort(excluded.begin(), excluded.end());
      excluded.erase(std::unique(excluded.begin(), excluded.end()), excluded.end());
    }
  };
  /// whose an organism geom is (dGeomGetData of a robot's collision geom indexes these)
  struct GeomOwner {
    int robot = 0;
    int module = -1;
  };

  dWorldID world = nullptr;
  dSpaceID obstacles = nullptr;
  /// above kHashSpaceRobots robots: a hash space holding every robot's space (not cleaned up
  /// with it: the robots' spaces are destroyed first)
  dSpaceID robot_spaces = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID ground = nullptr;
  std::vector<Robot> robots;
  std::vector<GeomOwner> geom_owner;  ///< every robot's collision geoms, robot by robot
  std::vector<dContact> contact_buffer;
  std::vector<dGeomID> free_geoms;  ///< geoms in no space (rays)
  std::vector<dTriMeshDataID> meshes;
  std::unordered_map<const TriangleMesh*, dTriMeshDataID> mesh_data;

  Ode() {
    world = dWorldCreate();
    obstacles = dHashSpaceCreate(nullptr);
    contacts = dJointGroupCreate(0);
  }
  ~Ode() {
    for (dGeomID g : free_geoms) dGeomDestroy(g);
    if (ground) dGeomDestroy(ground);
    for (Robot& r : robots)
      if (r.space) dSpaceDestroy(r.space);
    if (robot_spaces) dSpaceDestroy(robot_spaces);
    dSpaceDestroy(obstacles);
    for (dTriMeshDataID d : meshes) dGeomTriMeshDataDestroy(d);
    dJointGroupDestroy(contacts);
    dWorldDestroy(world);
  }
  Ode(const Ode&) = delete;
  Ode& operator=(const Ode&) = delete;

  // the collision callbacks of a step (sim/step.cc)
  static void NearCallback(void* data, dGeomID a, dGeomID b);
  /// two robots' spaces whose boxes overlap (from robot_spaces): their geoms' pairs
  static void RobotPairCallback(void* data, dGeomID a, dGeomID b);
  static void AddContacts(State& state, dGeomID a, dGeomID b, double friction);
};

}  // namespace robot3d
