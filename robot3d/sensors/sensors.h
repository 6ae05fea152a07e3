#pragma once
// Sensors: what the modules of a world sense -- IR distance rays (with noise from each robot's
// seeded generator), touch, the IMU of each module's main link -- and the virtual sensors of a
// position system on the ground plane (docs/robot3d.md, "Virtual sensors"). One part of a
// world (robot3d/sim/state.h: state.sensors()), the same for every engine; joint positions
// and velocities are the world's kinematics (robot3d/physics/kinematics.h). Every id is
// checked (robot3d/common/ids.h).

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "evorof/common/rng.h"
#include "robot3d/common/ids.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/kinematics.h"
#include "robot3d/physics/physics_engine.h"
#include "robot3d/world/arena.h"

namespace robot3d {

/// Inertial measurement of a module (its main link).
struct ImuReading {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< link frame in world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< rad/s, link frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< m/s, world frame
};

/// Where a robot is on the ground: the main link of one of its modules.
struct GroundPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< m, world x and y
  double heading = 0.0;  ///< rad in (-pi, pi]: the link's +x from world +x, counter-clockwise
};

/// Distance and bearing from a pose to a point on the ground.
struct RangeBearing {
  double distance = 0.0;  ///< m
  double bearing = 0.0;   ///< rad in (-pi, pi]: 0 straight ahead, positive to the left
};
RangeBearing Sight(const GroundPose& from, const Eigen::Vector2d& point);

/// True when the pose's position is inside the zone (its rim included).
inline bool InZone(const GroundPose& pose, const TargetZone& zone) {
  return (pose.position - zone.center).norm() <= zone.radius;
}

class Sensors {
 public:
  Sensors() = default;
  /// The sensors of the robots placed at `robots`, read through `kinematics` (which must
  /// outlive it); robot r's IR noise drawn from a generator seeded with `seeds[r]`. IR
  /// distances start at their range, nothing touches.
  Sensors(const Kinematics* kinematics, const std::vector<RobotPlacement>& robots,
          const std::vector<std::uint64_t>& seeds);

  /// Distance (m) in [0, range] from the last CastIrRays(); range when nothing is hit.
  double IrDistance(RobotId robot, SensorId sensor) const;
  /// True when a geom of `module` touched something outside its body in the last step.
  bool Touching(RobotId robot, ModuleId module) const;
  ImuReading Imu(RobotId robot, ModuleId module) const;
  /// The ground pose of the module's main link, as it is now.
  GroundPose Locate(RobotId robot, ModuleId module) const;

  /// Casts every IR ray of every robot once on `engine` (the one `kinematics` reads).
  void CastIrRays(PhysicsEngine& engine);
  /// Touch from the contacts of the last step.
  void TakeContacts(const std::vector<ContactPair>& contacts);

 private:
  struct RobotSensors {
    const Model* model = nullptr;
    std::vector<double> ir_distance;  ///< per Model::ir_sensors
    evorof::Rng ir_rng{0};
    std::vector<unsigned char> touching;  ///< per Model::modules
  };
  const RobotSensors& Robot(RobotId robot) const;
  const Kinematics* kinematics_ = nullptr;
  std::vector<RobotSensors> robots_;
};

}  // namespace robot3d
