#pragma once
// MJCF, MuJoCo's model format, written from compiled Models and an arena: the world the MuJoCo
// engine builds, and the file `robot3d export --mjcf` writes (docs/robot3d.md, "Export").
// Needs no MuJoCo: the text is written here, MuJoCo only reads it.
//
// Each Model body becomes an MJCF body whose frame is the body's centre of mass (as in the
// Model), with its mass and full inertia; a body's joint (hinge or slide) sits in it at the
// URDF anchor and axis; the root body of a free robot has a free joint; a robot's static geoms
// sit in a jointless body welded to the world. Names: body "r{R}b{B}", joint "r{R}j{J}", geom
// "r{R}g{G}", the static body "r{R}static", the ground "ground", arena boxes "box{K}", one
// velocity actuator per joint "r{R}m{J}" (ctrl: the target velocity, force within +-effort).
// An arena's terrain is the geom "terrain": a slope a box turned onto its plane, every other
// kind the hfield "terrain", whose samples and triangles are the Terrain's. MuJoCo 2.2.2 reads
// an hfield's elevation from a file only, so the document names one (MjcfWorld::terrain_file,
// in MuJoCo's binary hfield format) whose bytes MjcfFiles gives.

#include <array>
#include <string>
#include <vector>

#include "robot3d/physics/physics_engine.h"

namespace robot3d {

/// Two bodies of one robot whose contacts MuJoCo is told to skip (<contact><exclude>); body -1
/// is the robot's static body.
struct MjcfExclusion {
  int robot = 0;
  int body1 = -1, body2 = -1;
};

struct MjcfWorld {
  std::vector<RobotPlacement> robots;
  SimOptions options;
  double timestep = 0.005;  ///< s
  std::vector<MjcfExclusion> exclusions;
  /// the terrain's elevation file as the document names it (relative to the document)
  std::string terrain_file = "terrain.hfield";
};

/// A file an MJCF document refers to, by the name it refers to it.
struct MjcfFile {
  std::string name;
  std::string bytes;
};

/// The files WriteMjcf(world)'s document refers to: the terrain's elevation when the arena has
/// one (int32 rows, int32 columns, then float32 samples row by row from -y, each
/// (h - lowest) / (highest - lowest): MuJoCo scales them by the hfield's height range).
std::vector<MjcfFile> MjcfFiles(const MjcfWorld& world);

/// The MJCF document of `world`. Throws robot3d::Error for what MJCF cannot hold.
std::string WriteMjcf(const MjcfWorld& world);

/// The MJCF names (see the header comment).
std::string MjcfBodyName(int robot, int body);  ///< body -1: "r{R}static"
std::string MjcfJointName(int robot, int joint);
std::string MjcfGeomName(int robot, int geom);
std::string MjcfMotorName(int robot, int joint);

}  // namespace robot3d
