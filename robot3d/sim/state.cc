#include "robot3d/sim/state.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "robot3d/common/error.h"

namespace robot3d {
State::State(const Model& model, SimOptions options) : options_(std::move(options)) {
  CheckOptions();
  // where the organism goes: the root link at --spawn, or resting 1 mm above the ground
  RobotPlacement placement{&model, Eigen::Vector3d::Zero(), 0.0};
  if (options_.spawn) {
    placement.position = *options_.spawn;
  } else if (!model.fixed_to_world) {
    placement.position = Eigen::Vector3d(0, 0, options_.spawn_clearance - model.lowest_point);
  }
  robots_.resize(1);
  robots_[0].model = &model;
  robots_[0].placement = placement;
  Build();
}

State::State(std::vector<RobotPlacement> robots, SimOptions options)
    : options_(std::move(options)) {
  CheckOptions();
  if (robots.empty()) throw Error("a world needs at least one robot");
  if (options_.spawn) {
    throw Error(
        "SimOptions::spawn places the organism of a single-robot world; give each "
        "robot its position in its RobotPlacement");
  }
  robots_.resize(robots.size());
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const RobotPlacement& p = robots[r];
    if (p.model == nullptr) throw Error("robot " + std::to_string(r) + ": no model");
    if (!p.position.allFinite() || !std::isfinite(p.heading_rad)) {
      throw Error("robot " + std::to_string(r) + ": the placement must be finite");
    }
    robots_[r].model = p.model;
    robots_[r].placement = p;
  }
  Build();
}

void State::CheckOptions() const {
  if (const std::string unknown = UnknownEngine(options_.physics.engine); !unknown.empty())
    throw Error(unknown);
  if (!(options_.physics.ode.iterations >= 1)) throw Error("QuickStep iterations must be >= 1");
  if (!(options_.physics.mujoco.iterations >= 1))
    throw Error("MuJoCo solver iterations must be >= 1");
  const MujocoOptions& mj = options_.physics.mujoco;
  if (!(mj.tolerance >= 0 && mj.contact_time_s > 0 && mj.contact_damping_ratio > 0 &&
        mj.motor_stiffness > 0 && std::isfinite(mj.tolerance) && std::isfinite(mj.contact_time_s) &&
        std::isfinite(mj.contact_damping_ratio) && std::isfinite(mj.motor_stiffness))) {
    throw Error(
        "MuJoCo options must be finite: tolerance >= 0, contact time, damping ratio and motor "
        "stiffness > 0");
  }
  const bool finite =
      options_.gravity.allFinite() && std::isfinite(options_.physics.ode.over_relaxation) &&
      std::isfinite(options_.physics.ode.erp) && std::isfinite(options_.physics.ode.cfm) &&
      std::isfinite(options_.contact.friction) && std::isfinite(options_.physics.ode.contact_erp) &&
      std::isfinite(options_.physics.ode.contact_cfm) && std::isfinite(options_.contact.bounce) &&
      std::isfinite(options_.spawn_clearance) && (!options_.spawn || options_.spawn->allFinite()) &&
      std::isfinite(options_.collision_gap_s) && options_.collision_gap_s >= 0;
  if (!finite) {
    throw Error(
        "simulation options must be finite (gravity, solver, contacts, spawn, collision gap >= 0)");
  }
  if (!(options_.contact.max_contacts >= 1 && options_.contact.max_contacts <= 64)) {
    throw Error("contact points per pair must be in [1, 64]");
  }
}

State::~State() = default;

void State::Reset() { Build(); }

void State::Place(int robot, const Eigen::Vector3d& position, double heading_rad) {
  RobotState& rs = robots_.at(static_cast<std::size_t>(robot));
  if (!position.allFinite() || !std::isfinite(heading_rad))
    throw Error(RobotPrefix(robot) + "the placement must be finite");
  rs.placement.position = position;
  rs.placement.heading_rad = heading_rad;
  Build();
}

std::string State::RobotPrefix(int robot) const {
  return robots_.size() > 1 ? "robot " + std::to_string(robot) + ": " : std::string();
}

void State::Build() {
  engine_.reset();
  std::vector<RobotPlacement> placements;
  for (const RobotState& rs : robots_) placements.push_back(rs.placement);
  engine_ = MakePhysicsEngine(placements, options_);
  motors_.assign(robots_.size(), {});
  for (std::size_t r = 0; r < robots_.size(); ++r) BuildRobot(static_cast<int>(r));
  time_ = 0.0;
  steps_ = 0;
  contact_count_ = 0;
  diverged_ = false;
  divergence_.clear();
}

void State::BuildRobot(int robot) {
  RobotState& rs = robots_[static_cast<std::size_t>(robot)];
  const Model& m = *rs.model;
  rs.joints.assign(m.joints.size(), JointCommand{});
  motors_[static_cast<std::size_t>(robot)].assign(m.joints.size(), JointMotor{});
  rs.ir_distance.assign(m.ir_sensors.size(), 0.0);
  for (std::size_t s = 0; s < m.ir_sensors.size(); ++s) rs.ir_distance[s] = m.ir_sensors[s].range;
  // robot 0 draws from the world's seed as a single organism does; the others from their own
  const std::uint64_t seed = robot == 0
                                 ? options_.seed
                                 : evorof::DeriveSeed(evorof::DeriveSeed(options_.seed, "robot"),
                                                      {static_cast<std::uint64_t>(robot)});
  rs.ir_rng = evorof::Rng(evorof::DeriveSeed(seed, "ir-noise"));
  rs.touching.assign(m.modules.size(), 0);
  rs.contacts_now.clear();
  rs.contacts_recent.clear();
  rs.contacts_now.reserve(16);
  rs.contacts_recent.reserve(16);
  rs.collisions = 0;
  rs.colliding = false;
  std::vector<std::vector<int>> neighbours;
  for (const ModelModule& module : m.modules) neighbours.push_back(module.neighbours);
  rs.bus = std::make_unique<MessageBus>(std::move(neighbours), options_.messages, seed);
}

void State::SetJointTarget(int robot, int joint, double position) {
  JointCommand& c = robots_.at(robot).joints.at(joint);
  c.mode = JointMode::kPosition;
  c.target = position;
  if (!std::isfinite(position)) RejectTarget(robot, joint);
}

void State::SetJointVelocity(int robot, int joint, double velocity) {
  JointCommand& c = robots_.at(robot).joints.at(joint);
  c.mode = JointMode::kVelocity;
  c.target = velocity;
  if (!std::isfinite(velocity)) RejectTarget(robot, joint);
}

void State::RejectTarget(int robot, int joint) {
  // a controller that computes NaN ends the run like a blow-up would, before
  // the value reaches ODE
  RobotState& rs = robots_[static_cast<std::size_t>(robot)];
  rs.joints[joint].mode = JointMode::kPassive;
  rs.joints[joint].target = 0.0;
  if (!diverged_) {
    diverged_ = true;
    divergence_ =
        RobotPrefix(robot) + "non-finite target for joint '" + rs.model->joints[joint].name + "'";
  }
}

void State::SetJointPassive(int robot, int joint) {
  JointCommand& c = robots_.at(robot).joints.at(joint);
  c.mode = JointMode::kPassive;
  c.target = 0.0;
}

Eigen::Isometry3d State::BodyPose(int robot, int body) const {
  return engine_->Body(robot, body).Pose();
}

Eigen::Isometry3d State::LinkPose(int robot, int link) const {
  const RobotState& rs = robots_[robot];
  const ModelLink& l = rs.model->links[link];
  if (l.body < 0) return rs.placement.Pose(l.offset);
  return BodyPose(robot, l.body) * l.offset;
}

Eigen::Vector3d State::ModulePosition(int robot, int module) const {
  return LinkPose(robot, robots_[robot].model->modules[module].main_link).translation();
}

Eigen::Vector3d State::CenterOfMass(int robot) const {
  const RobotState& rs = robots_.at(robot);
  const std::size_t bodies = rs.model->bodies.size();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t b = 0; b < bodies; ++b) {
    sum += rs.model->bodies[b].mass * engine_->Body(robot, static_cast<int>(b)).position;
    mass += rs.model->bodies[b].mass;
  }
  return mass > 0 ? Eigen::Vector3d(sum / mass) : rs.placement.position;
}

Eigen::Isometry3d State::CollisionGeomPose(int robot, int g) const {
  const RobotState& rs = robots_[robot];
  const ModelGeom& mg = rs.model->collisions[g];
  if (mg.body < 0) return rs.placement.Pose(mg.offset);
  return BodyPose(robot, mg.body) * mg.offset;
}

Eigen::Isometry3d State::VisualGeomPose(int robot, int g) const {
  const RobotState& rs = robots_[robot];
  const ModelGeom& mg = rs.model->visuals[g];
  if (mg.body < 0) return rs.placement.Pose(mg.offset);
  return BodyPose(robot, mg.body) * mg.offset;
}

void State::BeginControlTick() {
  for (RobotState& rs : robots_) rs.bus->AdvanceTick();
  bool rays = false;
  for (const RobotState& rs : robots_) rays = rays || !rs.model->ir_sensors.empty();
  if (rays) UpdateIrSensors();
}

}  // namespace robot3d
