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

State::State(const Model& model, SimOptions options)
    : model_(&model), options_(std::move(options)), ir_rng_(0) {
  if (!(options_.iterations >= 1)) throw Error("QuickStep iterations must be >= 1");
  const bool finite =
      options_.gravity.allFinite() && std::isfinite(options_.over_relaxation) &&
      std::isfinite(options_.erp) && std::isfinite(options_.cfm) &&
      std::isfinite(options_.contact.friction) && std::isfinite(options_.contact.soft_erp) &&
      std::isfinite(options_.contact.soft_cfm) && std::isfinite(options_.contact.bounce) &&
      std::isfinite(options_.spawn_clearance) && (!options_.spawn || options_.spawn->allFinite());
  if (!finite) throw Error("simulation options must be finite (gravity, solver, contacts, spawn)");
  if (!(options_.contact.max_contacts >= 1 && options_.contact.max_contacts <= 64)) {
    throw Error("contact points per pair must be in [1, 64]");
  }
  Build();
}

State::~State() = default;

void State::Reset() { Build(); }

void State::Build() {
  EnsureOdeInitialised();
  SeedOde(options_.seed);
  const Model& m = *model_;
  ode_.reset();
  ode_ = std::make_unique<Ode>();
  Ode& o = *ode_;
  dWorldSetGravity(o.world, options_.gravity.x(), options_.gravity.y(), options_.gravity.z());
  dWorldSetERP(o.world, options_.erp);
  dWorldSetCFM(o.world, options_.cfm);
  dWorldSetQuickStepNumIterations(o.world, options_.iterations);
  dWorldSetQuickStepW(o.world, options_.over_relaxation);

  // where the organism goes: the root link at --spawn, or resting 1 mm above the ground
  if (options_.spawn) {
    spawn_offset_ = *options_.spawn;
  } else if (m.fixed_to_world) {
    spawn_offset_ = Eigen::Vector3d::Zero();
  } else {
    spawn_offset_ = Eigen::Vector3d(0, 0, options_.spawn_clearance - m.lowest_point);
  }

  // bodies at their COM frames
  o.bodies.assign(m.bodies.size(), nullptr);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const ModelBody& mb = m.bodies[b];
    dBodyID body = dBodyCreate(o.world);
    const Eigen::Vector3d p = mb.spawn.translation() + spawn_offset_;
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dMatrix3 r;
    ToOde(mb.spawn.linear(), r);
    dBodySetRotation(body, r);
    dMass mass;
    const Eigen::Matrix3d& i = mb.inertia;
    dMassSetParameters(&mass, mb.mass, 0, 0, 0, i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2),
                       i(1, 2));
    dBodySetMass(body, &mass);
    dBodySetData(body, reinterpret_cast<void*>(static_cast<std::intptr_t>(b)));
    o.bodies[b] = body;
  }

  // collision geoms, offset from their body (static ones placed in the world)
  o.geoms.assign(m.collisions.size(), nullptr);
  for (std::size_t g = 0; g < m.collisions.size(); ++g) {
    const ModelGeom& mg = m.collisions[g];
    const Eigen::Vector3d& s = mg.shape.size;
    dGeomID geom = nullptr;
    switch (mg.shape.type) {
      case ShapeType::kBox:
        geom = dCreateBox(o.organism, s.x(), s.y(), s.z());
        break;
      case ShapeType::kSphere:
        geom = dCreateSphere(o.organism, s.x());
        break;
      case ShapeType::kCylinder:
        geom = dCreateCylinder(o.organism, s.x(), s.z());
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
        geom = dCreateTriMesh(o.organism, data, nullptr, nullptr, nullptr);
        break;
      }
    }
    dGeomSetCategoryBits(geom, kOrganism);
    dGeomSetCollideBits(geom, kOrganism | kGround | kObstacle | kRay);
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(g)));
    dMatrix3 r;
    ToOde(mg.offset.linear(), r);
    if (mg.body >= 0) {
      dGeomSetBody(geom, o.bodies[mg.body]);
      dGeomSetOffsetPosition(geom, mg.offset.translation().x(), mg.offset.translation().y(),
                             mg.offset.translation().z());
      dGeomSetOffsetRotation(geom, r);
    } else {
      const Eigen::Vector3d p = mg.offset.translation() + spawn_offset_;
      dGeomSetPosition(geom, p.x(), p.y(), p.z());
      dGeomSetRotation(geom, r);
    }
    o.geoms[g] = geom;
  }

  // joints: body 1 is the child, so positions and velocities follow the URDF sign
  joints_.assign(m.joints.size(), JointCommand{});
  o.joints.assign(m.joints.size(), Ode::Joint{});
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const ModelJoint& mj = m.joints[j];
    Ode::Joint& js = o.joints[j];
    const dBodyID child = o.bodies[mj.child_body];
    const dBodyID parent = mj.parent_body >= 0 ? o.bodies[mj.parent_body] : nullptr;
    const Eigen::Vector3d a = mj.anchor + spawn_offset_;
    if (mj.type == JointType::kPrismatic) {
      js.id = dJointCreateSlider(o.world, nullptr);
      js.hinge = false;
      dJointAttach(js.id, child, parent);
      dJointSetSliderAxis(js.id, mj.axis.x(), mj.axis.y(), mj.axis.z());
      if (mj.limited) {
        dJointSetSliderParam(js.id, dParamLoStop, mj.lower);
        dJointSetSliderParam(js.id, dParamHiStop, mj.upper);
      }
      js.motor = dJointCreateLMotor(o.world, nullptr);
      dJointAttach(js.motor, child, parent);
      dJointSetLMotorNumAxes(js.motor, 1);
      dJointSetLMotorAxis(js.motor, 0, 1, mj.axis.x(), mj.axis.y(), mj.axis.z());
    } else {
      js.id = dJointCreateHinge(o.world, nullptr);
      dJointAttach(js.id, child, parent);
      dJointSetHingeAnchor(js.id, a.x(), a.y(), a.z());
      dJointSetHingeAxis(js.id, mj.axis.x(), mj.axis.y(), mj.axis.z());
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
      dJointSetAMotorAxis(js.motor, 0, 1, mj.axis.x(), mj.axis.y(), mj.axis.z());
    }
  }

  // contact filtering: joined bodies, and pairs already overlapping at spawn
  o.slots = static_cast<int>(m.bodies.size()) + 1;
  o.excluded.assign(static_cast<std::size_t>(o.slots * o.slots), 0);
  const int kStatic = o.slots - 1;
  o.Exclude(kStatic, kStatic);
  for (const ModelJoint& mj : m.joints) {
    o.Exclude(mj.child_body, mj.parent_body >= 0 ? mj.parent_body : kStatic);
  }
  struct Overlap {
    Ode* ode;
    int slot_static;
  } overlap{&o, kStatic};
  dSpaceCollide(o.organism, &overlap, [](void* data, dGeomID a, dGeomID b) {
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

  // ground and arena
  const Arena& arena = options_.arena;
  if (arena.ground) {
    o.ground = dCreatePlane(nullptr, 0, 0, 1, 0);
    dGeomSetCategoryBits(o.ground, kGround);
    dGeomSetCollideBits(o.ground, kOrganism | kRay);
  }
  for (const ArenaBox& box : arena.boxes) {
    dGeomID geom = dCreateBox(o.obstacles, box.size.x(), box.size.y(), box.size.z());
    dGeomSetPosition(geom, box.center.x(), box.center.y(), box.center.z());
    dMatrix3 r;
    ToOde(Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), r);
    dGeomSetRotation(geom, r);
    dGeomSetCategoryBits(geom, kObstacle);
    dGeomSetCollideBits(geom, kOrganism | kRay);
  }

  // IR rays, outside every space
  o.rays.assign(m.ir_sensors.size(), nullptr);
  for (std::size_t s = 0; s < m.ir_sensors.size(); ++s) {
    dGeomID ray = dCreateRay(nullptr, m.ir_sensors[s].range);
    dGeomRaySetClosestHit(ray, 1);
    dGeomSetCategoryBits(ray, kRay);
    dGeomSetCollideBits(ray, kOrganism | kGround | kObstacle);
    o.free_geoms.push_back(ray);
    o.rays[s] = ray;
  }
  ir_distance_.assign(m.ir_sensors.size(), 0.0);
  for (std::size_t s = 0; s < m.ir_sensors.size(); ++s) ir_distance_[s] = m.ir_sensors[s].range;
  ir_rng_ = evorof::Rng(evorof::DeriveSeed(options_.seed, "ir-noise"));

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
  touching_.assign(m.modules.size(), 0);
  std::vector<std::vector<int>> neighbours;
  for (const ModelModule& module : m.modules) neighbours.push_back(module.neighbours);
  bus_ = std::make_unique<MessageBus>(std::move(neighbours), options_.messages, options_.seed);
  time_ = 0.0;
  steps_ = 0;
  contact_count_ = 0;
  diverged_ = false;
  divergence_.clear();
}

void State::SetJointTarget(int joint, double position) {
  joints_.at(joint).mode = JointMode::kPosition;
  joints_[joint].target = position;
  if (!std::isfinite(position)) RejectTarget(joint);
}

void State::SetJointVelocity(int joint, double velocity) {
  joints_.at(joint).mode = JointMode::kVelocity;
  joints_[joint].target = velocity;
  if (!std::isfinite(velocity)) RejectTarget(joint);
}

void State::RejectTarget(int joint) {
  // a controller that computes NaN ends the run like a blow-up would, before
  // the value reaches ODE
  joints_[joint].mode = JointMode::kPassive;
  joints_[joint].target = 0.0;
  if (!diverged_) {
    diverged_ = true;
    divergence_ = "non-finite target for joint '" + model_->joints[joint].name + "'";
  }
}

void State::SetJointPassive(int joint) {
  joints_.at(joint).mode = JointMode::kPassive;
  joints_[joint].target = 0.0;
}

Eigen::Isometry3d State::BodyPose(int body) const {
  const dBodyID b = ode_->bodies[body];
  return PoseOf(dBodyGetPosition(b), dBodyGetQuaternion(b));
}

Eigen::Isometry3d State::LinkPose(int link) const {
  const ModelLink& l = model_->links[link];
  if (l.body < 0) return Eigen::Translation3d(spawn_offset_) * l.offset;
  return BodyPose(l.body) * l.offset;
}

Eigen::Vector3d State::ModulePosition(int module) const {
  return LinkPose(model_->modules[module].main_link).translation();
}

Eigen::Vector3d State::CenterOfMass() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t b = 0; b < ode_->bodies.size(); ++b) {
    const dReal* p = dBodyGetPosition(ode_->bodies[b]);
    sum += model_->bodies[b].mass * Eigen::Vector3d(p[0], p[1], p[2]);
    mass += model_->bodies[b].mass;
  }
  return mass > 0 ? Eigen::Vector3d(sum / mass) : spawn_offset_;
}

Eigen::Isometry3d State::CollisionGeomPose(int g) const {
  const ModelGeom& mg = model_->collisions[g];
  if (mg.body < 0) return Eigen::Translation3d(spawn_offset_) * mg.offset;
  return BodyPose(mg.body) * mg.offset;
}

Eigen::Isometry3d State::VisualGeomPose(int g) const {
  const ModelGeom& mg = model_->visuals[g];
  if (mg.body < 0) return Eigen::Translation3d(spawn_offset_) * mg.offset;
  return BodyPose(mg.body) * mg.offset;
}

void State::BeginControlTick() {
  bus_->AdvanceTick();
  if (!ode_->rays.empty()) UpdateIrSensors();
}

}  // namespace robot3d
