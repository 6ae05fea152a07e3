// The ODE engine: a QuickStep world built from the compiled Models, stepped with one AMotor
// (hinge) or LMotor (slider) per joint, collision spaces per robot with contact filtering,
// and one ray geom for every ray cast. The hot loop (Step) allocates nothing.

#include "robot3d/physics/ode/ode_engine.h"

#include <algorithm>
#include <cstdint>
#include <numbers>
#include <unordered_map>

#include <ode/ode.h>

#include "robot3d/common/error.h"
#include "robot3d/physics/ode/ode_library.h"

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

// the pose of an ODE body
Eigen::Isometry3d BodyPose(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return pose;
}

int BodySlot(dBodyID body, int static_slot) {
  return body ? static_cast<int>(reinterpret_cast<std::intptr_t>(dBodyGetData(body))) : static_slot;
}

class OdeEngine final : public PhysicsEngine {
 public:
  OdeEngine(const std::vector<RobotPlacement>& robots, const SimOptions& options);
  ~OdeEngine() override;
  OdeEngine(const OdeEngine&) = delete;
  OdeEngine& operator=(const OdeEngine&) = delete;

  const char* name() const override { return "ode"; }
  void Step(double dt, const WorldMotors& motors) override;
  const std::vector<ContactPair>& contacts() const override { return contacts_; }
  BodyMotion Body(int robot, int body) const override;
  Eigen::Vector3d PointVelocity(int robot, int body, const Eigen::Vector3d& point) const override;
  double JointPosition(int robot, int joint) const override;
  double JointVelocity(int robot, int joint) const override;
  double CastRay(int robot, int own_body, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& direction, double range) override;

 private:
  void StepWorld(double dt, const WorldMotors& motors);
  double CastRayOnWorld(int robot, int own_body, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& direction, double range);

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
    const ModelRollers* rollers = nullptr;  ///< a wheel's rollers (Model::collisions)
  };

  void BuildRobot(int robot, const RobotPlacement& placement);
  void Collide();
  static void NearCallback(void* data, dGeomID a, dGeomID b);
  /// two robots' spaces whose boxes overlap (from robot_spaces_): their geoms' pairs
  static void RobotPairCallback(void* data, dGeomID a, dGeomID b);
  void AddContacts(dGeomID a, dGeomID b, double friction);
  ContactSide SideOf(dGeomID g) const;

  SimOptions options_;
  std::vector<const Model*> models_;
  std::uint64_t random_state_ = 0;  ///< ODE's generator as this world left it
  std::vector<ContactPair> contacts_;

  dWorldID world_ = nullptr;
  dSpaceID obstacles_ = nullptr;
  /// above kHashSpaceRobots robots: a hash space holding every robot's space (not cleaned up
  /// with it: the robots' spaces are destroyed first)
  dSpaceID robot_spaces_ = nullptr;
  dJointGroupID contact_joints_ = nullptr;
  dGeomID ground_ = nullptr;
  dGeomID terrain_ = nullptr;  ///< the arena's terrain as a triangle mesh (in no space)
  std::vector<float> terrain_vertices_;
  std::vector<int> terrain_indices_;
  dGeomID ray_ = nullptr;  ///< in no space, set for each cast
  std::vector<Robot> robots_;
  std::vector<GeomOwner> geom_owner_;  ///< every robot's collision geoms, robot by robot
  std::vector<dContact> contact_buffer_;
  double step_dt_ = 0.005;  ///< the step being taken (s): contact softness depends on it
  std::vector<dTriMeshDataID> meshes_;
  std::unordered_map<const TriangleMesh*, dTriMeshDataID> mesh_data_;
  /// an ODE call of this world threw (ODE's error handler, ode_library.h): its objects may be
  /// half-changed, so ODE is not called on them again (not even to destroy them)
  bool broken_ = false;
};

// runs `call` on an engine's ODE world; an exception out of it (ODE's error handler) marks the
// world broken, and a broken world refuses every further call
template <class Call>
auto Guarded(bool& broken, Call&& call) {
  if (broken)
    throw Error("internal error: this world's ODE failed in an earlier call; build a new world");
  try {
    return call();
  } catch (...) {
    broken = true;
    throw;
  }
}

OdeEngine::OdeEngine(const std::vector<RobotPlacement>& robots, const SimOptions& options)
    : options_(options) {
  OdeLock lock;
  SeedOde(options_.seed);
  world_ = dWorldCreate();
  obstacles_ = dHashSpaceCreate(nullptr);
  contact_joints_ = dJointGroupCreate(0);
  dWorldSetGravity(world_, options_.gravity.x(), options_.gravity.y(), options_.gravity.z());
  dWorldSetERP(world_, options_.physics.ode.erp);
  dWorldSetCFM(world_, options_.physics.ode.cfm);
  dWorldSetQuickStepNumIterations(world_, options_.physics.ode.iterations);
  dWorldSetQuickStepW(world_, options_.physics.ode.over_relaxation);
  robots_.resize(robots.size());
  for (std::size_t r = 0; r < robots.size(); ++r) {
    models_.push_back(robots[r].model);
    BuildRobot(static_cast<int>(r), robots[r]);
  }
  if (robots_.size() > kHashSpaceRobots) {
    robot_spaces_ = dHashSpaceCreate(nullptr);
    dSpaceSetCleanup(robot_spaces_, 0);
    for (Robot& r : robots_) dSpaceAdd(robot_spaces_, reinterpret_cast<dGeomID>(r.space));
  }

  // ground and arena
  const Arena& arena = options_.arena;
  if (arena.ground) {
    ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);
    dGeomSetCategoryBits(ground_, kGround);
    dGeomSetCollideBits(ground_, kOrganism | kRay);
  }
  if (arena.terrain.present()) {
    // the surface and its skirt, the same triangles as Terrain::HeightAt's; the data stays
    // with the engine (ODE keeps pointers to it)
    TerrainTriangles(arena.terrain, terrain_vertices_, terrain_indices_);
    dTriMeshDataID data = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildSingle(data, terrain_vertices_.data(), 3 * sizeof(float),
                                static_cast<int>(terrain_vertices_.size() / 3),
                                terrain_indices_.data(), static_cast<int>(terrain_indices_.size()),
                                3 * sizeof(int));
    meshes_.push_back(data);
    terrain_ = dCreateTriMesh(nullptr, data, nullptr, nullptr, nullptr);
    dGeomSetCategoryBits(terrain_, kGround);
    dGeomSetCollideBits(terrain_, kOrganism | kRay);
  }
  for (std::size_t k = 0; k < arena.boxes.size(); ++k) {
    const ArenaBox& box = arena.boxes[k];
    dGeomID geom = dCreateBox(obstacles_, box.size.x(), box.size.y(), box.size.z());
    // the geom's data: the box's index (what a collision event is with)
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(k)));
    dGeomSetPosition(geom, box.center.x(), box.center.y(), box.center.z());
    dMatrix3 r;
    ToOde(Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), r);
    dGeomSetRotation(geom, r);
    dGeomSetCategoryBits(geom, kObstacle);
    dGeomSetCollideBits(geom, kOrganism | kRay);
  }
  ray_ = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(ray_, 1);
  dGeomSetCategoryBits(ray_, kRay);
  dGeomSetCollideBits(ray_, kOrganism | kGround | kObstacle);

  // contact surface: the same for every contact but the friction
  contact_buffer_.assign(static_cast<std::size_t>(options_.physics.contact.max_contacts),
                         dContact{});
  for (dContact& c : contact_buffer_) {
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    if (options_.physics.contact.bounce > 0) c.surface.mode |= dContactBounce;
    c.surface.soft_erp = options_.physics.ode.contact_erp;
    c.surface.soft_cfm = options_.physics.ode.contact_cfm;
    c.surface.bounce = options_.physics.contact.bounce;
    c.surface.bounce_vel = options_.physics.contact.bounce_velocity;
  }
  contacts_.reserve(64);
  random_state_ = OdeRandomState();
}

OdeEngine::~OdeEngine() {
  if (broken_) return;  // its ODE objects are left as they are (their memory is lost)
  OdeLock lock;
  if (ray_) dGeomDestroy(ray_);
  if (ground_) dGeomDestroy(ground_);
  if (terrain_) dGeomDestroy(terrain_);
  for (Robot& r : robots_)
    if (r.space) dSpaceDestroy(r.space);
  if (robot_spaces_) dSpaceDestroy(robot_spaces_);
  dSpaceDestroy(obstacles_);
  for (dTriMeshDataID d : meshes_) dGeomTriMeshDataDestroy(d);
  dJointGroupDestroy(contact_joints_);
  dWorldDestroy(world_);
}

void OdeEngine::BuildRobot(int robot, const RobotPlacement& rs) {
  const Model& m = *rs.model;
  Robot& orb = robots_[static_cast<std::size_t>(robot)];
  // a simple space tests every pair of geoms (O(n^2) per step); above kHashSpaceGeoms a hash
  // space finds the candidate pairs in about O(n). Robots up to that size keep the simple
  // space, whose pair order their recorded trajectories depend on.
  orb.space = m.collisions.size() > kHashSpaceGeoms ? dHashSpaceCreate(nullptr)
                                                    : dSimpleSpaceCreate(nullptr);

  // bodies at their COM frames
  orb.bodies.assign(m.bodies.size(), nullptr);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const ModelBody& mb = m.bodies[b];
    dBodyID body = dBodyCreate(world_);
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
        dTriMeshDataID& data = mesh_data_[mg.shape.mesh.get()];
        if (data == nullptr) {
          data = dGeomTriMeshDataCreate();
          const TriangleMesh& mesh = *mg.shape.mesh;
          dGeomTriMeshDataBuildSingle(data, mesh.vertices.data(), 3 * sizeof(float),
                                      static_cast<int>(mesh.vertices.size() / 3),
                                      mesh.indices.data(), static_cast<int>(mesh.indices.size()),
                                      3 * sizeof(int));
          meshes_.push_back(data);
        }
        geom = dCreateTriMesh(orb.space, data, nullptr, nullptr, nullptr);
        break;
      }
    }
    dGeomSetCategoryBits(geom, kOrganism);
    dGeomSetCollideBits(geom, kOrganism | kGround | kObstacle | kRay);
    // the geom's data: its owner (robot and module) in geom_owner_
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(geom_owner_.size())));
    geom_owner_.push_back(GeomOwner{robot, mg.module, mg.rollers ? &*mg.rollers : nullptr});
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
  orb.joints.assign(m.joints.size(), Joint{});
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const ModelJoint& mj = m.joints[j];
    Joint& js = orb.joints[j];
    const dBodyID child = orb.bodies[mj.child_body];
    const dBodyID parent = mj.parent_body >= 0 ? orb.bodies[mj.parent_body] : nullptr;
    const Eigen::Vector3d a = rs.Point(mj.anchor);
    const Eigen::Vector3d axis = rs.Direction(mj.axis);
    if (mj.type == JointType::kPrismatic) {
      js.id = dJointCreateSlider(world_, nullptr);
      js.hinge = false;
      dJointAttach(js.id, child, parent);
      dJointSetSliderAxis(js.id, axis.x(), axis.y(), axis.z());
      if (mj.limited) {
        dJointSetSliderParam(js.id, dParamLoStop, mj.lower);
        dJointSetSliderParam(js.id, dParamHiStop, mj.upper);
      }
      js.motor = dJointCreateLMotor(world_, nullptr);
      dJointAttach(js.motor, child, parent);
      dJointSetLMotorNumAxes(js.motor, 1);
      dJointSetLMotorAxis(js.motor, 0, 1, axis.x(), axis.y(), axis.z());
    } else {
      js.id = dJointCreateHinge(world_, nullptr);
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
      js.motor = dJointCreateAMotor(world_, nullptr);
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
    Robot* ode;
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
}

ContactSide OdeEngine::SideOf(dGeomID g) const {
  ContactSide side;
  const unsigned long category = dGeomGetCategoryBits(g);
  if (category == kOrganism) {
    const GeomOwner& owner = geom_owner_[reinterpret_cast<std::intptr_t>(dGeomGetData(g))];
    side.kind = ContactSide::Kind::kRobot;
    side.robot = owner.robot;
    side.module = owner.module;
  } else if (category == kObstacle) {
    side.kind = ContactSide::Kind::kObstacle;
    side.box = static_cast<int>(reinterpret_cast<std::intptr_t>(dGeomGetData(g)));
  }
  return side;
}

void OdeEngine::AddContacts(dGeomID a, dGeomID b, double friction) {
  const int n = dCollide(a, b, static_cast<int>(contact_buffer_.size()), &contact_buffer_[0].geom,
                         sizeof(dContact));
  if (n == 0) return;
  const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  const ContactOptions& contact = options_.physics.contact;
  if (contact.time_constant_s > 0) {
    // a spring-damper of the contact's time constant and damping ratio on the pair's
    // effective mass, as ODE's error reduction and constraint force mixing for this step
    const auto inverse_mass = [](dBodyID body) {
      if (body == nullptr) return 0.0;
      dMass m;
      dBodyGetMass(body, &m);
      return m.mass > 0 ? 1.0 / m.mass : 0.0;
    };
    // each contact point a spring-damper on the pair's effective mass
    const double inverse = inverse_mass(ba) + inverse_mass(bb);
    const double mass = inverse > 0 ? 1.0 / inverse : 1.0;
    const double tau = contact.time_constant_s, zeta = contact.damping_ratio;
    const double k = mass / (tau * tau * zeta * zeta), c = 2.0 * mass / tau;
    const double hk = step_dt_ * k;
    for (int i = 0; i < n; ++i) {
      contact_buffer_[i].surface.soft_erp = hk / (hk + c);
      contact_buffer_[i].surface.soft_cfm = 1.0 / (hk + c);
    }
  }
  // a wheel with rollers grips along one direction and slips across it
  const ModelRollers* rollers = nullptr;
  dBodyID wheel = nullptr;
  for (dGeomID g : {a, b}) {
    if (rollers || !(dGeomGetCategoryBits(g) & kOrganism)) continue;
    rollers = geom_owner_[static_cast<std::size_t>(
                              reinterpret_cast<std::intptr_t>(dGeomGetData(g)))]
                  .rollers;
    wheel = dGeomGetBody(g);
  }
  for (int i = 0; i < n; ++i) {
    dContact& c = contact_buffer_[i];
    c.surface.mu = friction;
    c.surface.mode &= ~(dContactMu2 | dContactFDir1);
    if (rollers && wheel) {
      const Eigen::Vector3d grip =
          RollerGrip(*rollers, BodyPose(wheel),
                     Eigen::Vector3d(c.geom.pos[0], c.geom.pos[1], c.geom.pos[2]),
                     Eigen::Vector3d(c.geom.normal[0], c.geom.normal[1], c.geom.normal[2]));
      if (grip.squaredNorm() > 0) {
        c.surface.mode |= dContactMu2 | dContactFDir1;
        c.surface.mu2 = friction * rollers->friction_ratio;
        for (int k = 0; k < 3; ++k) c.fdir1[k] = grip[k];
      }
    }
    dJointID joint = dJointCreateContact(world_, contact_joints_, &c);
    dJointAttach(joint, ba, bb);
  }
  contacts_.push_back(ContactPair{SideOf(a), SideOf(b), n});
}

void OdeEngine::NearCallback(void* data, dGeomID a, dGeomID b) {
  OdeEngine& s = *static_cast<OdeEngine*>(data);
  const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (ba == bb) return;
  const unsigned long ca = dGeomGetCategoryBits(a), cb = dGeomGetCategoryBits(b);
  double friction = s.options_.physics.contact.friction;
  if ((ca | cb) & kGround) {
    friction = s.options_.arena.ground_friction;
  } else if ((ca | cb) & kObstacle) {
    friction = s.options_.arena.obstacle_friction;
  } else {
    // two organism geoms: the same robot's are filtered, different robots' always collide
    const int ra = s.geom_owner_[reinterpret_cast<std::intptr_t>(dGeomGetData(a))].robot;
    const int rb = s.geom_owner_[reinterpret_cast<std::intptr_t>(dGeomGetData(b))].robot;
    if (ra == rb) {
      const Robot& r = s.robots_[ra];
      const int slot = r.slots - 1;
      if (r.Excluded(BodySlot(ba, slot), BodySlot(bb, slot))) return;
    }
  }
  s.AddContacts(a, b, friction);
}

void OdeEngine::RobotPairCallback(void* data, dGeomID a, dGeomID b) {
  dSpaceCollide2(a, b, data, &NearCallback);
}

void OdeEngine::Collide() {
  contacts_.clear();
  const std::size_t n = robots_.size();
  // within each robot, between robots, then against the ground and the obstacles (for one
  // robot the order of a single organism)
  if (options_.self_collision) {
    for (const Robot& r : robots_) dSpaceCollide(r.space, this, &NearCallback);
  }
  if (robot_spaces_) {
    dSpaceCollide(robot_spaces_, this, &RobotPairCallback);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = i + 1; k < n; ++k) {
        dSpaceCollide2(reinterpret_cast<dGeomID>(robots_[i].space),
                       reinterpret_cast<dGeomID>(robots_[k].space), this, &NearCallback);
      }
    }
  }
  if (ground_) {
    for (const Robot& r : robots_)
      dSpaceCollide2(reinterpret_cast<dGeomID>(r.space), ground_, this, &NearCallback);
  }
  if (terrain_) {
    for (const Robot& r : robots_)
      dSpaceCollide2(reinterpret_cast<dGeomID>(r.space), terrain_, this, &NearCallback);
  }
  if (!options_.arena.boxes.empty()) {
    for (const Robot& r : robots_) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(r.space), reinterpret_cast<dGeomID>(obstacles_),
                     this, &NearCallback);
    }
  }
}

void OdeEngine::Step(double dt, const WorldMotors& motors) {
  Guarded(broken_, [&] { StepWorld(dt, motors); });
}

void OdeEngine::StepWorld(double dt, const WorldMotors& motors) {
  OdeLock lock;
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    const std::vector<Joint>& joints = robots_[r].joints;
    const std::vector<JointMotor>& motor = motors[r];
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Joint& oj = joints[j];
      if (oj.hinge) {
        dJointSetAMotorParam(oj.motor, dParamVel, motor[j].velocity);
        dJointSetAMotorParam(oj.motor, dParamFMax, motor[j].max_force);
      } else {
        dJointSetLMotorParam(oj.motor, dParamVel, motor[j].velocity);
        dJointSetLMotorParam(oj.motor, dParamFMax, motor[j].max_force);
      }
    }
  }
  step_dt_ = dt;
  Collide();
  SeedOde(random_state_);
  dWorldQuickStep(world_, dt);
  random_state_ = OdeRandomState();
  dJointGroupEmpty(contact_joints_);
  // a message ODE reported (its handler records it) stops the run as diverged
  if (std::string messages = TakeOdeMessages(); !messages.empty())
    problems_ = "ODE reported: " + messages;
}

BodyMotion OdeEngine::Body(int robot, int body) const {
  const dBodyID b = robots_[robot].bodies[body];
  const dReal* p = dBodyGetPosition(b);
  const dReal* q = dBodyGetQuaternion(b);
  const dReal* v = dBodyGetLinearVel(b);
  const dReal* w = dBodyGetAngularVel(b);
  BodyMotion m;
  m.position = Eigen::Vector3d(p[0], p[1], p[2]);
  m.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  m.linear_velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  m.angular_velocity = Eigen::Vector3d(w[0], w[1], w[2]);
  return m;
}

Eigen::Vector3d OdeEngine::PointVelocity(int robot, int body, const Eigen::Vector3d& p) const {
  dVector3 v;
  dBodyGetPointVel(robots_[robot].bodies[body], p.x(), p.y(), p.z(), v);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

double OdeEngine::JointPosition(int robot, int joint) const {
  const Joint& js = robots_[robot].joints[joint];
  return js.hinge ? dJointGetHingeAngle(js.id) : dJointGetSliderPosition(js.id);
}

double OdeEngine::JointVelocity(int robot, int joint) const {
  const Joint& js = robots_[robot].joints[joint];
  return js.hinge ? dJointGetHingeAngleRate(js.id) : dJointGetSliderPositionRate(js.id);
}

struct RayHit {
  dBodyID own;
  double best;
};

// the nearest hit of a ray on a geom, or on the geoms of a space (the robots' spaces when
// they sit in one hash space: the nearest hit does not depend on the order of the pairs)
void RayCallback(void* data, dGeomID a, dGeomID b) {
  if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
    dSpaceCollide2(a, b, data, &RayCallback);
    return;
  }
  auto* h = static_cast<RayHit*>(data);
  const dGeomID other = dGeomGetClass(a) == dRayClass ? b : a;
  if (h->own != nullptr && dGeomGetBody(other) == h->own) return;
  dContactGeom contact;
  if (dCollide(a, b, 1, &contact, sizeof(contact)) > 0) h->best = std::min(h->best, contact.depth);
}

double OdeEngine::CastRay(int robot, int own_body, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& d, double range) {
  return Guarded(broken_, [&] { return CastRayOnWorld(robot, own_body, p, d, range); });
}

double OdeEngine::CastRayOnWorld(int robot, int own_body, const Eigen::Vector3d& p,
                                 const Eigen::Vector3d& d, double range) {
  OdeLock lock;
  dGeomRaySet(ray_, p.x(), p.y(), p.z(), d.x(), d.y(), d.z());
  dGeomRaySetLength(ray_, range);
  // the nearest hit on the ground, the obstacles and every robot but its own body
  RayHit hit{own_body >= 0 ? robots_[robot].bodies[own_body] : nullptr, range + 1.0};
  if (ground_) RayCallback(&hit, ray_, ground_);
  if (terrain_) RayCallback(&hit, ray_, terrain_);
  dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(obstacles_), &hit, &RayCallback);
  if (robot_spaces_) {
    dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(robot_spaces_), &hit, &RayCallback);
  } else {
    for (const Robot& target : robots_)
      dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(target.space), &hit, &RayCallback);
  }
  return hit.best;
}

}  // namespace

std::unique_ptr<PhysicsEngine> MakeOdeEngine(const std::vector<RobotPlacement>& robots,
                                             const SimOptions& options) {
  return std::make_unique<OdeEngine>(robots, options);
}

}  // namespace robot3d
