#pragma once
// The ODE objects of one State (internal to robot3d/sim): world, spaces,
// contact group, ground, meshes; destroyed together.

#include <unordered_map>
#include <vector>

#include <ode/ode.h>

#include "robot3d/model/robot_spec.h"
#include "robot3d/sim/state.h"

namespace robot3d {

// the ODE objects of one world; destroyed together
struct State::Ode {
  dWorldID world = nullptr;
  dSpaceID organism = nullptr;
  dSpaceID obstacles = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID ground = nullptr;
  std::vector<dGeomID> free_geoms;  ///< geoms in no space (rays)
  std::vector<dTriMeshDataID> meshes;
  std::unordered_map<const TriangleMesh*, dTriMeshDataID> mesh_data;
  std::vector<unsigned char> excluded;  ///< (bodies+1)^2 pair matrix; last index: static
  int slots = 0;

  Ode() {
    world = dWorldCreate();
    organism = dSimpleSpaceCreate(nullptr);
    obstacles = dHashSpaceCreate(nullptr);
    contacts = dJointGroupCreate(0);
  }
  ~Ode() {
    for (dGeomID g : free_geoms) dGeomDestroy(g);
    if (ground) dGeomDestroy(ground);
    dSpaceDestroy(organism);
    dSpaceDestroy(obstacles);
    for (dTriMeshDataID d : meshes) dGeomTriMeshDataDestroy(d);
    dJointGroupDestroy(contacts);
    dWorldDestroy(world);
  }
  bool Excluded(int a, int b) const { return excluded[a * slots + b] != 0; }
  void Exclude(int a, int b) {
    excluded[a * slots + b] = 1;
    excluded[b * slots + a] = 1;
  }
};

}  // namespace robot3d
