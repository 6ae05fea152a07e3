#include "robot3d/sim/state.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "robot3d/common/error.h"
#include "robot3d/common/ode_library.h"
#include "robot3d/sim/ode_world.h"

namespace robot3d {
namespace {

// collision categories
constexpr unsigned long kOrganism = 1, kGround = 2, kObstacle = 4, kRay = 8;

void ToOde(const Eigen::Matrix3d& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = r(i, j);
    out[4 * i + 3] = 0;
  }
}

Eigen::Isometry3d PoseOf(const dReal* p, const dReal* q) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return pose;
}

}  // namespace

RobotPlacement RobotPlacement::OnGround(const Model& model, double x, double y, double heading_rad,
                                        double clearance) {
  // a turn about z moves no point up or down: the lowest point stays the model's
  return RobotPlacement{&model, Eigen::Vector3d(x, y, clearance - model.lowest_point), heading_rad};
}

// the zero configuration placed in the world; a heading of 0 is a pure translation, computed
// exactly as a translation (no rotation by the identity), so such a placement is bit for bit
// the single-organism spawn
Eigen::Vector3d State::RobotState::Point(const Eigen::Vector3d& p) const {
  if (placement.heading_rad == 0.0) return p + placement.position;
  return Eigen::AngleAxisd(placement.heading_rad, Eigen::Vector3d::UnitZ()) * p +
         placement.position;
}

Eigen::Vector3d State::RobotState::Direction(const Eigen::Vector3d& d) const {
  if (placement.heading_rad == 0.0) return d;
  return Eigen::AngleAxisd(placement.heading_rad, Eigen::Vector3d::UnitZ()) * d;
}

Eigen::Matrix3d State::RobotState::Rotation(const Eigen::Matrix3d& r) const {
  if (placement.heading_rad == 0.0) return r;
  return Eigen::AngleAxisd(placement.heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r;
}

Eigen::Isometry3d State::RobotState::Pose(const Eigen::Isometry3d& pose) const {
  if (placement.heading_rad == 0.0) return Eigen::Translation3d(placement.position) * pose;
  return Eigen::Translation3d(placement.position) *
         Eigen::AngleAxisd(placement.heading_rad, Eigen::Vector3d::UnitZ()) * pose;
}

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
  if (!(options_.iterations >= 1)) throw Error("QuickStep iterations must be >= 1");
  const bool finite =
      options_.gravity.allFinite() && std::isfinite(options_.over_relaxation) &&
      std::isfinite(options_.erp) && std::isfinite(options_.cfm) &&
      std::isfinite(options_.contact.friction) && std::isfinite(options_.contact.soft_erp) &&
      std::isfinite(options_.contact.soft_cfm) && std::isfinite(options_.contact.bounce) &&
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
  EnsureOdeInitialised();
  SeedOde(options_.seed);
  ode_.reset();
  ode_ = std::make_unique<Ode>();
  Ode& o = *ode_;
  dWorldSetGravity(o.world, options_.gravity.x(), options_.gravity.y(), options_.gravity.z());
  dWorldSetERP(o.world, options_.erp);
  dWorldSetCFM(o.world, options_.cfm);
  dWorldSetQuickStepNumIterations(o.world, options_.iterations);
  dWorldSetQuickStepW(o.world, options_.over_relaxation);
  o.robots.resize(robots_.size());
  o.geom_owner.clear();
  for (std::size_t r = 0; r < robots_.size(); ++r) BuildRobot(static_cast<int>(r));
  if (robots_.size() > kHashSpaceRobots) {
    o.robot_spaces = dHashSpaceCreate(nullptr);
    dSpaceSetCleanup(o.robot_spaces, 0);
    for (Ode::Robot& r : o.robots) dSpaceAdd(o.robot_spaces, reinterpret_cast<dGeomID>(r.space));
  }

  // ground and arena
  const Arena& arena = options_.arena;
  if (arena.ground) {
    o.ground = dCreatePlane(nullptr, 0, 0, 1, 0);
    dGeomSetCategoryBits(o.ground, kGround);
    dGeomSetCollideBits(o.ground, kOrganism | kRay);
  }
  for (std::size_t k = 0; k < arena.boxes.size(); ++k) {
    const ArenaBox& box = arena.boxes[k];
    dGeomID geom = dCreateBox(o.obstacles, box.size.x(), box.size.y(), box.size.z());
    // the geom's data: the box's index (what a collision event is with)
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(k)));
    dGeomSetPosition(geom, box.center.x(), box.center.y(), box.center.z());
    dMatrix3 r;
    ToOde(Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), r);
    dGeomSetRotation(geom, r);
    dGeomSetCategoryBits(geom, kObstacle);
    dGeomSetCollideBits(geom, kOrganism | kRay);
  }

  // contact surface: the same for every contact but the friction
  o.contact_buffer.assign(static_cast<std::size_t>(options_.contact.max_contacts), dContact{});
  for (dContact& c : o.contact_buffer) {
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    if (options_.contact.bounce > 0) c.surface.mode |= dContactBounce;
    c.surface.soft_erp = options_.contact.soft_erp;
    c.surface.soft_cfm = options_.contact.soft_cfm;
    c.surface.bounce = options_.contact.bounce;
    c.surface.bounce_vel = options_.contact.bounce_velocity;
  }
  time_ = 0.0;
  steps_ = 0;
  contact_count_ = 0;
  diverged_ = false;
  divergence_.clear();
}

void State::BuildRobot(int robot) {
  RobotState& rs = robots_[static_cast<std::size_t>(robot)];
  const Model& m = *rs.model;
  Ode& o = *ode_;
  Ode::Robot& orb = o.robots[static_cast<std::size_t>(robot)];
  // a simple space tests every pair of geoms (O(n^2) per step); above kHashSpaceGeoms a hash
  // space finds the candidate pairs in about O(n). Robots up to that size keep the simple
  // space, whose pair order their recorded trajectories depend on.
  orb.space = m.collisions.size() > kHashSpaceGeoms ? dHashSpaceCreate(nullptr)
                                                    : dSimpleSpaceCreate(nullptr);

  // bodies at their COM frames
  orb.bodies.assign(m.bodies.size(), nullptr);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const ModelBody& mb = m.bodies[b];
    dBodyID body = dBodyCreate(o.world);
    const Eigen::Vector3d p = rs.Point(mb.spawn.translation());
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dMatrix3 r;
    ToOde(rs.Rotation(mb.spawn.linear()), r);
    dBodySetRotation(body, r);
    dMass mass;
    const Eigen::Matrix3d& i = mb.inertia;
    dMassSetParameters(&mass, mb.mass, 0, 0, 0, i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2),
                       i(1, 2));
    dBodySetMass(body, &mass);
    dBodySetData(body, reinterpret_cast<void*>(static_cast<std::intptr_t>(b)));
    orb.bodies[b] = body;
  }

  // collision geoms, offset from their body (static ones placed in the world)
  orb.geoms.assign(m.collisions.size(), nullptr);
  for (std::size_t g = 0; g < m.collisions.size(); ++g) {
    const ModelGeom& mg = m.collisions[g];
    const Eigen::Vector3d& s = mg.shape.size;
    dGeomID geom = nullptr;
    switch (mg.shape.type) {
      case ShapeType::kBox:
        geom = dCreateBox(orb.space, s.x(), s.y(), s.z());
        break;
      case ShapeType::kSphere:
        geom = dCreateSphere(orb.space, s.x());
        break;
      case ShapeType::kCylinder:
        geom = dCreateCylinder(orb.space, s.x(), s.z());
        break;
      case ShapeType::kMesh: {
        dTriMeshDataID& data = o.mesh_data[mg.shape.mesh.get()];
        if (data == nullptr) {
          data = dGeomTriMeshDataCreate();
          const TriangleMesh& mesh = *mg.shape.mesh;
          dGeomTriMeshDataBuildSingle(data, mesh.vertices.data(), 3 * sizeof(float),
                                      static_cast<int>(mesh.vertices.size() / 3),
                                      mesh.indices.data(), static_cast<int>(mesh.indices.size()),
                                      3 * sizeof(int));
          o.meshes.push_back(data);
        }
        geom = dCreateTriMesh(orb.space, data, nullptr, nullptr, nullptr);
        break;
      }
    }
    dGeomSetCategoryBits(geom, kOrganism);
    dGeomSetCollideBits(geom, kOrganism | kGround | kObstacle | kRay);
    // the geom's data: its owner (robot and module) in geom_owner
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(o.geom_owner.size())));
    o.geom_owner.push_back(Ode::GeomOwner{robot, mg.module});
    dMatrix3 r;
    if (mg.body >= 0) {
      ToOde(mg.offset.linear(), r);
      dGeomSetBody(geom, orb.bodies[mg.body]);
      dGeomSetOffsetPosition(geom, mg.offset.translation().x(), mg.offset.translation().y(),
                             mg.offset.translation().z());
      dGeomSetOffsetRotation(geom, r);
    } else {
      ToOde(rs.Rotation(mg.offset.linear()), r);
      const Eigen::Vector3d p = rs.Point(mg.offset.translation());
      dGeomSetPosition(geom, p.x(), p.y(), p.z());
      dGeomSetRotation(geom, r);
    }
    orb.geoms[g] = geom;
  }

  // joints: body 1 is the child, so positions and velocities follow the URDF sign
  rs.joints.assign(m.joints.size(), JointCommand{});
  orb.joints.assign(m.joints.size(), Ode::Joint{});
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const ModelJoint& mj = m.joints[j];
    Ode::Joint& js = orb.joints[j];
    const dBodyID child = orb.bodies[mj.child_body];
    const dBodyID parent = mj.parent_body >= 0 ? orb.bodies[mj.parent_body] : nullptr;
    const Eigen::Vector3d a = rs.Point(mj.anchor);
    const Eigen::Vector3d axis = rs.Direction(mj.axis);
    if (mj.type == JointType::kPrismatic) {
      js.id = dJointCreateSlider(o.world, nullptr);
      js.hinge = false;
      dJointAttach(js.id, child, parent);
      dJointSetSliderAxis(js.id, axis.x(), axis.y(), axis.z());
      if (mj.limited) {
        dJointSetSliderParam(js.id, dParamLoStop, mj.lower);
        dJointSetSliderParam(js.id, dParamHiStop, mj.upper);
      }
      js.motor = dJointCreateLMotor(o.world, nullptr);
      dJointAttach(js.motor, child, parent);
      dJointSetLMotorNumAxes(js.motor, 1);
      dJointSetLMotorAxis(js.motor, 0, 1, axis.x(), axis.y(), axis.z());
    } else {
      js.id = dJointCreateHinge(o.world, nullptr);
      dJointAttach(js.id, child, parent);
      dJointSetHingeAnchor(js.id, a.x(), a.y(), a.z());
      dJointSetHingeAxis(js.id, axis.x(), axis.y(), axis.z());
      if (mj.limited && mj.lower > -std::numbers::pi && mj.upper < std::numbers::pi) {
        dJointSetHingeParam(js.id, dParamLoStop, mj.lower);
        dJointSetHingeParam(js.id, dParamHiStop, mj.upper);
      } else if (mj.limited) {
        dJointSetHingeParam(js.id, dParamLoStop, std::max(mj.lower, -std::numbers::pi));
        dJointSetHingeParam(js.id, dParamHiStop, std::min(mj.upper, std::numbers::pi));
      }
      // the motor is a separate joint: a hinge's own motor, when it pushes away
      // from a stop the joint rests on, applies its whole force explicitly
      // (ODE's addLimot), which flings light links (fingers) off at once
      js.motor = dJointCreateAMotor(o.world, nullptr);
      dJointAttach(js.motor, child, parent);
      dJointSetAMotorMode(js.motor, dAMotorUser);
      dJointSetAMotorNumAxes(js.motor, 1);
      dJointSetAMotorAxis(js.motor, 0, 1, axis.x(), axis.y(), axis.z());
    }
  }

  // contact filtering within the robot: joined bodies, and pairs already overlapping at spawn
  orb.slots = static_cast<int>(m.bodies.size()) + 1;
  orb.excluded.clear();
  const int kStatic = orb.slots - 1;
  orb.Exclude(kStatic, kStatic);
  for (const ModelJoint& mj : m.joints) {
    orb.Exclude(mj.child_body, mj.parent_body >= 0 ? mj.parent_body : kStatic);
  }
  struct Overlap {
    Ode::Robot* ode;
    int slot_static;
  } overlap{&orb, kStatic};
  dSpaceCollide(orb.space, &overlap, [](void* data, dGeomID a, dGeomID b) {
    auto* ctx = static_cast<Overlap*>(data);
    dContactGeom contact;
    if (dCollide(a, b, 1, &contact, sizeof(contact)) > 0) {
      const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
      const int ia = ba ? static_cast<int>(reinterpret_cast<std::intptr_t>(dBodyGetData(ba)))
                        : ctx->slot_static;
      const int ib = bb ? static_cast<int>(reinterpret_cast<std::intptr_t>(dBodyGetData(bb)))
                        : ctx->slot_static;
      ctx->ode->Exclude(ia, ib);
    }
  });
  orb.SortExclusions();

  // IR rays, outside every space
  orb.rays.assign(m.ir_sensors.size(), nullptr);
  for (std::size_t s = 0; s < m.ir_sensors.size(); ++s) {
    dGeomID ray = dCreateRay(nullptr, m.ir_sensors[s].range);
    dGeomRaySetClosestHit(ray, 1);
    dGeomSetCategoryBits(ray, kRay);
    dGeomSetCollideBits(ray, kOrganism | kGround | kObstacle);
    o.free_geoms.push_back(ray);
    orb.rays[s] = ray;
  }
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
  const dBodyID b = ode_->robots[robot].bodies[body];
  return PoseOf(dBodyGetPosition(b), dBodyGetQuaternion(b));
}

Eigen::Isometry3d State::LinkPose(int robot, int link) const {
  const RobotState& rs = robots_[robot];
  const ModelLink& l = rs.model->links[link];
  if (l.body < 0) return rs.Pose(l.offset);
  return BodyPose(robot, l.body) * l.offset;
}

Eigen::Vector3d State::ModulePosition(int robot, int module) const {
  return LinkPose(robot, robots_[robot].model->modules[module].main_link).translation();
}

Eigen::Vector3d State::CenterOfMass(int robot) const {
  const RobotState& rs = robots_.at(robot);
  const std::vector<dBodyID>& bodies = ode_->robots[robot].bodies;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const dReal* p = dBodyGetPosition(bodies[b]);
    sum += rs.model->bodies[b].mass * Eigen::Vector3d(p[0], p[1], p[2]);
    mass += rs.model->bodies[b].mass;
  }
  return mass > 0 ? Eigen::Vector3d(sum / mass) : rs.placement.position;
}

Eigen::Isometry3d State::CollisionGeomPose(int robot, int g) const {
  const RobotState& rs = robots_[robot];
  const ModelGeom& mg = rs.model->collisions[g];
  if (mg.body < 0) return rs.Pose(mg.offset);
  return BodyPose(robot, mg.body) * mg.offset;
}

Eigen::Isometry3d State::VisualGeomPose(int robot, int g) const {
  const RobotState& rs = robots_[robot];
  const ModelGeom& mg = rs.model->visuals[g];
  if (mg.body < 0) return rs.Pose(mg.offset);
  return BodyPose(robot, mg.body) * mg.offset;
}

void State::BeginControlTick() {
  for (RobotState& rs : robots_) rs.bus->AdvanceTick();
  bool rays = false;
  for (const Ode::Robot& r : ode_->robots) rays = rays || !r.rays.empty();
  if (rays) UpdateIrSensors();
}

}  // namespace robot3d
