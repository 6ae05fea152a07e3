#include "robot3d/sensors/sensors.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace robot3d {

Sensors::Sensors(const Kinematics* kinematics, const std::vector<RobotPlacement>& robots,
                 const std::vector<std::uint64_t>& seeds)
    : kinematics_(kinematics) {
  robots_.resize(robots.size());
  for (std::size_t r = 0; r < robots.size(); ++r) {
    RobotSensors& rs = robots_[r];
    const Model& m = *robots[r].model;
    rs.model = &m;
    rs.ir_distance.resize(m.ir_sensors.size());
    for (std::size_t s = 0; s < m.ir_sensors.size(); ++s) rs.ir_distance[s] = m.ir_sensors[s].range;
    rs.ir_rng = evorof::Rng(evorof::DeriveSeed(seeds[r], "ir-noise"));
    rs.touching.assign(m.modules.size(), 0);
  }
}

const Sensors::RobotSensors& Sensors::Robot(RobotId robot) const {
  CheckId(robot, robots_.size(), "the world");
  return robots_[robot];
}

double Sensors::IrDistance(RobotId robot, SensorId sensor) const {
  const RobotSensors& rs = Robot(robot);
  CheckId(sensor, rs.ir_distance.size(), RobotName(robot));
  return rs.ir_distance[sensor];
}

bool Sensors::Touching(RobotId robot, ModuleId module) const {
  const RobotSensors& rs = Robot(robot);
  CheckId(module, rs.touching.size(), RobotName(robot));
  return rs.touching[module] != 0;
}

ImuReading Sensors::Imu(RobotId robot, ModuleId module) const {
  const Model& m = *Robot(robot).model;
  CheckId(module, m.modules.size(), RobotName(robot));
  const LinkId main(m.modules[module].main_link);
  const ModelLink& l = m.links[main];
  ImuReading imu;
  const Eigen::Isometry3d pose = kinematics_->LinkPose(robot, main);
  imu.orientation = Eigen::Quaterniond(pose.linear());
  if (l.body >= 0) {
    const BodyId body(l.body);
    const Eigen::Vector3d w = kinematics_->Body(robot, body).angular_velocity;
    imu.angular_velocity = pose.linear().transpose() * w;
    imu.linear_velocity = kinematics_->PointVelocity(robot, body, pose.translation());
  }
  return imu;
}

GroundPose Sensors::Locate(RobotId robot, ModuleId module) const {
  const Model& m = *Robot(robot).model;
  CheckId(module, m.modules.size(), RobotName(robot));
  const Eigen::Isometry3d pose = kinematics_->LinkPose(robot, LinkId(m.modules[module].main_link));
  const Eigen::Vector3d forward = pose.linear() * Eigen::Vector3d::UnitX();
  return {pose.translation().head<2>(), std::atan2(forward.y(), forward.x())};
}

void Sensors::CastIrRays(PhysicsEngine& engine) {
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    RobotSensors& rs = robots_[r];
    const Model& m = *rs.model;
    const int robot = static_cast<int>(r);
    for (std::size_t s = 0; s < m.ir_sensors.size(); ++s) {
      const ModelIrSensor& ir = m.ir_sensors[s];
      const Eigen::Isometry3d pose = kinematics_->FramePose(RobotId(robot), ir.body, ir.offset);
      // the nearest hit on the ground, the obstacles and every robot but its own body
      const double hit =
          engine.CastRay(robot, ir.body, pose.translation(), pose.linear().col(0), ir.range);
      double distance = ir.range;
      if (hit <= ir.range) {
        distance = hit + (ir.noise > 0 ? ir.noise * rs.ir_rng.Normal() : 0.0);
        distance = std::clamp(distance, 0.0, ir.range);
      }
      rs.ir_distance[s] = distance;
    }
  }
}

void Sensors::TakeContacts(const std::vector<ContactPair>& contacts) {
  for (RobotSensors& rs : robots_) std::fill(rs.touching.begin(), rs.touching.end(), 0);
  for (const ContactPair& c : contacts) {
    // touch: the organism geoms on either side
    for (const ContactSide* side : {&c.a, &c.b}) {
      if (side->kind == ContactSide::Kind::kRobot && side->module >= 0)
        robots_[static_cast<std::size_t>(side->robot)].touching[side->module] = 1;
    }
  }
}

RangeBearing Sight(const GroundPose& from, const Eigen::Vector2d& point) {
  const Eigen::Vector2d d = point - from.position;
  double bearing = std::remainder(std::atan2(d.y(), d.x()) - from.heading, 2 * std::numbers::pi);
  if (bearing <= -std::numbers::pi) bearing += 2 * std::numbers::pi;
  return {d.norm(), bearing};
}

}  // namespace robot3d
