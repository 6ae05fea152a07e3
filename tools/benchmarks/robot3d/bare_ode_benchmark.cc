// robot3d's framework overhead: its stepping loop (State and Step, as `robot3d bench` runs it)
// against a bare ODE loop over the same bodies, joints, motors, collision geoms, contact
// filter, contact surfaces and solver settings, built from the same URDF. Prints steps per
// second of each (thread CPU time of the stepping loop, best of --repeat alternating runs),
// the ratio robot3d / bare ODE, and both displacements: the bare loop makes the same calls in
// the same order, so the two trajectories agree to the last bit and "same" says so.
//
//   build/bin/robot3d_bare_ode_benchmark [--duration S] [--dt S] [--repeat N]
//                                        [--iterations N] [--min-ratio R] URDF...
//
// --min-ratio R: exit 1 when robot3d runs below R times the bare loop on any file.
// What the bare loop leaves out is what robot3d adds per step: the divergence guard, ODE's
// message check, collision events, touch flags and the robot/module bookkeeping of contacts.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <ode/ode.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/ode/ode_engine.h"
#include "robot3d/physics/ode/ode_library.h"
#include "robot3d/sim/state.h"
#include "tools/benchmarks/robot3d/peer_loop.h"

namespace {

using robot3d::bench::Result;
using robot3d::bench::Settings;

// The world robot3d builds for one robot on the ground, made with plain ODE calls.
class BareWorld {
 public:
  BareWorld(const robot3d::Model& model, const robot3d::SimOptions& o) : model_(model), o_(o) {
    // robot3d's placement on the ground, applied as robot3d applies it
    const robot3d::RobotPlacement placed = robot3d::State(model, o).placement(robot3d::RobotId{0});
    const double heading = placed.heading_rad;
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    auto point = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
      if (heading == 0.0) return p + placed.position;
      return Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * p + placed.position;
    };
    auto direction = [&](const Eigen::Vector3d& d) -> Eigen::Vector3d {
      if (heading == 0.0) return d;
      return Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * d;
    };
    auto rotation = [&](const Eigen::Matrix3d& r) -> Eigen::Matrix3d {
      return heading == 0.0 ? r : Eigen::Matrix3d(turn * r);
    };
    robot3d::SeedOde(o.seed);
    world_ = dWorldCreate();
    dWorldSetGravity(world_, o.gravity.x(), o.gravity.y(), o.gravity.z());
    dWorldSetERP(world_, o.physics.ode.erp);
    dWorldSetCFM(world_, o.physics.ode.cfm);
    dWorldSetQuickStepNumIterations(world_, o.physics.ode.iterations);
    dWorldSetQuickStepW(world_, o.physics.ode.over_relaxation);
    contacts_ = dJointGroupCreate(0);
    space_ = model.collisions.size() > robot3d::kHashSpaceGeoms ? dHashSpaceCreate(nullptr)
                                                                : dSimpleSpaceCreate(nullptr);
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const robot3d::ModelBody& mb = model.bodies[b];
      dBodyID body = dBodyCreate(world_);
      const Eigen::Vector3d p = point(mb.spawn.translation());
      dBodySetPosition(body, p.x(), p.y(), p.z());
      dMatrix3 r;
      ToOde(rotation(mb.spawn.linear()), r);
      dBodySetRotation(body, r);
      dMass mass;
      const Eigen::Matrix3d& i = mb.inertia;
      dMassSetParameters(&mass, mb.mass, 0, 0, 0, i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2),
                         i(1, 2));
      dBodySetMass(body, &mass);
      dBodySetData(body, reinterpret_cast<void*>(static_cast<std::intptr_t>(b)));
      bodies_.push_back(body);
    }
    for (std::size_t g = 0; g < model.collisions.size(); ++g) {
      const robot3d::ModelGeom& mg = model.collisions[g];
      const Eigen::Vector3d& s = mg.shape.size;
      dGeomID geom = nullptr;
      if (mg.shape.type == robot3d::ShapeType::kBox) {
        geom = dCreateBox(space_, s.x(), s.y(), s.z());
      } else if (mg.shape.type == robot3d::ShapeType::kSphere) {
        geom = dCreateSphere(space_, s.x());
      } else if (mg.shape.type == robot3d::ShapeType::kCylinder) {
        geom = dCreateCylinder(space_, s.x(), s.z());
      } else {
        throw std::runtime_error("the bare loop has no meshes");
      }
      dGeomSetCategoryBits(geom, 1);
      dGeomSetCollideBits(geom, 1 | 2);
      dMatrix3 r;
      if (mg.body >= 0) {
        ToOde(mg.offset.linear(), r);
        dGeomSetBody(geom, bodies_[static_cast<std::size_t>(mg.body)]);
        dGeomSetOffsetPosition(geom, mg.offset.translation().x(), mg.offset.translation().y(),
                               mg.offset.translation().z());
        dGeomSetOffsetRotation(geom, r);
      } else {
        ToOde(rotation(mg.offset.linear()), r);
        const Eigen::Vector3d p = point(mg.offset.translation());
        dGeomSetPosition(geom, p.x(), p.y(), p.z());
        dGeomSetRotation(geom, r);
      }
    }
    for (const robot3d::ModelJoint& mj : model.joints) {
      const dBodyID child = bodies_[static_cast<std::size_t>(mj.child_body)];
      const dBodyID parent =
          mj.parent_body >= 0 ? bodies_[static_cast<std::size_t>(mj.parent_body)] : nullptr;
      const Eigen::Vector3d a = point(mj.anchor);
      const Eigen::Vector3d axis = direction(mj.axis);
      Joint j;
      if (mj.type == robot3d::JointType::kPrismatic) {
        j.hinge = false;
        j.id = dJointCreateSlider(world_, nullptr);
        dJointAttach(j.id, child, parent);
        dJointSetSliderAxis(j.id, axis.x(), axis.y(), axis.z());
        if (mj.limited) {
          dJointSetSliderParam(j.id, dParamLoStop, mj.lower);
          dJointSetSliderParam(j.id, dParamHiStop, mj.upper);
        }
        j.motor = dJointCreateLMotor(world_, nullptr);
        dJointAttach(j.motor, child, parent);
        dJointSetLMotorNumAxes(j.motor, 1);
        dJointSetLMotorAxis(j.motor, 0, 1, axis.x(), axis.y(), axis.z());
      } else {
        j.id = dJointCreateHinge(world_, nullptr);
        dJointAttach(j.id, child, parent);
        dJointSetHingeAnchor(j.id, a.x(), a.y(), a.z());
        dJointSetHingeAxis(j.id, axis.x(), axis.y(), axis.z());
        if (mj.limited) {
          dJointSetHingeParam(j.id, dParamLoStop, std::max(mj.lower, -std::numbers::pi));
          dJointSetHingeParam(j.id, dParamHiStop, std::min(mj.upper, std::numbers::pi));
        }
        j.motor = dJointCreateAMotor(world_, nullptr);
        dJointAttach(j.motor, child, parent);
        dJointSetAMotorMode(j.motor, dAMotorUser);
        dJointSetAMotorNumAxes(j.motor, 1);
        dJointSetAMotorAxis(j.motor, 0, 1, axis.x(), axis.y(), axis.z());
      }
      joints_.push_back(j);
    }
    // the contact filter: bodies joined by a joint, and pairs touching at spawn
    static_slot_ = static_cast<int>(bodies_.size());
    Exclude(static_slot_, static_slot_);
    for (const robot3d::ModelJoint& mj : model.joints)
      Exclude(mj.child_body, mj.parent_body >= 0 ? mj.parent_body : static_slot_);
    dSpaceCollide(space_, this, [](void* data, dGeomID a, dGeomID b) {
      auto* w = static_cast<BareWorld*>(data);
      dContactGeom contact;
      if (dCollide(a, b, 1, &contact, sizeof(contact)) > 0) w->Exclude(w->Slot(a), w->Slot(b));
    });
    std::sort(excluded_.begin(), excluded_.end());
    excluded_.erase(std::unique(excluded_.begin(), excluded_.end()), excluded_.end());
    ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);
    dGeomSetCategoryBits(ground_, 2);
    dGeomSetCollideBits(ground_, 1);
    contact_.assign(static_cast<std::size_t>(o.physics.contact.max_contacts), dContact{});
    for (dContact& c : contact_) {
      c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c.surface.soft_erp = o.physics.ode.contact_erp;
      c.surface.soft_cfm = o.physics.ode.contact_cfm;
    }
    targets_.assign(joints_.size(), 0.0);
  }
  ~BareWorld() {
    dJointGroupDestroy(contacts_);
    dGeomDestroy(ground_);
    dSpaceDestroy(space_);
    dWorldDestroy(world_);
  }
  BareWorld(const BareWorld&) = delete;
  BareWorld& operator=(const BareWorld&) = delete;

  void SetTarget(int joint, double target) {
    targets_[static_cast<std::size_t>(joint)] = target;
    active_ = true;
  }

  void Step(double dt) {
    for (std::size_t k = 0; k < joints_.size(); ++k) {
      const robot3d::ModelJoint& mj = model_.joints[k];
      const Joint& j = joints_[k];
      double velocity = 0.0, force;
      if (mj.actuated() && active_) {
        const double target =
            mj.limited ? std::clamp(targets_[k], mj.lower, mj.upper) : targets_[k];
        velocity = robot3d::ServoVelocity(mj.kp, target, dJointGetHingeAngle(j.id), mj.velocity);
        force = mj.effort;
      } else {
        force = mj.friction;
        if (mj.damping > 0)
          force += mj.damping * std::abs(j.hinge ? dJointGetHingeAngleRate(j.id)
                                                 : dJointGetSliderPositionRate(j.id));
      }
      if (j.hinge) {
        dJointSetAMotorParam(j.motor, dParamVel, velocity);
        dJointSetAMotorParam(j.motor, dParamFMax, force);
      } else {
        dJointSetLMotorParam(j.motor, dParamVel, velocity);
        dJointSetLMotorParam(j.motor, dParamFMax, force);
      }
    }
    if (o_.self_collision) dSpaceCollide(space_, this, &NearSelf);
    dSpaceCollide2(reinterpret_cast<dGeomID>(space_), ground_, this, &NearGround);
    dWorldQuickStep(world_, dt);
    dJointGroupEmpty(contacts_);
  }

  Eigen::Vector3d CenterOfMass() const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double mass = 0;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      const dReal* p = dBodyGetPosition(bodies_[b]);
      sum += model_.bodies[b].mass * Eigen::Vector3d(p[0], p[1], p[2]);
      mass += model_.bodies[b].mass;
    }
    return sum / mass;
  }

 private:
  struct Joint {
    dJointID id = nullptr, motor = nullptr;
    bool hinge = true;
  };
  static void ToOde(const Eigen::Matrix3d& m, dMatrix3 r) {
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) r[4 * i + k] = m(i, k);
      r[4 * i + 3] = 0;
    }
  }
  static std::uint64_t Key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }
  void Exclude(int a, int b) { excluded_.push_back(Key(a, b)); }
  int Slot(dGeomID g) const {
    const dBodyID b = dGeomGetBody(g);
    return b ? static_cast<int>(reinterpret_cast<std::intptr_t>(dBodyGetData(b))) : static_slot_;
  }
  void AddContacts(dGeomID a, dGeomID b, double friction) {
    const int n =
        dCollide(a, b, static_cast<int>(contact_.size()), &contact_[0].geom, sizeof(dContact));
    const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    for (int i = 0; i < n; ++i) {
      contact_[static_cast<std::size_t>(i)].surface.mu = friction;
      dJointAttach(dJointCreateContact(world_, contacts_, &contact_[static_cast<std::size_t>(i)]),
                   ba, bb);
    }
  }
  static void NearSelf(void* data, dGeomID a, dGeomID b) {
    auto* w = static_cast<BareWorld*>(data);
    if (dGeomGetBody(a) == dGeomGetBody(b)) return;
    if (std::binary_search(w->excluded_.begin(), w->excluded_.end(), Key(w->Slot(a), w->Slot(b))))
      return;
    w->AddContacts(a, b, w->o_.physics.contact.friction);
  }
  static void NearGround(void* data, dGeomID a, dGeomID b) {
    auto* w = static_cast<BareWorld*>(data);
    if (dGeomGetBody(a) == dGeomGetBody(b)) return;
    w->AddContacts(a, b, w->o_.arena.ground_friction);
  }

  const robot3d::Model& model_;
  robot3d::SimOptions o_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dGeomID ground_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<Joint> joints_;
  std::vector<std::uint64_t> excluded_;
  int static_slot_ = 0;
  std::vector<dContact> contact_;
  std::vector<double> targets_;
  bool active_ = false;
};

Result RunBare(const robot3d::Model& model, const Settings& s) {
  robot3d::SimOptions options;
  options.physics.ode.iterations = s.iterations;
  BareWorld world(model, options);
  std::vector<int> actuated;
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    if (model.joints[j].actuated()) actuated.push_back(static_cast<int>(j));
  }
  const long steps = robot3d::bench::StepCount(s);
  const double x0 = world.CenterOfMass().x();
  const double start = robot3d::bench::ThreadSeconds();
  double t = 0.0;
  for (long k = 0; k < steps; ++k) {
    for (std::size_t a = 0; a < actuated.size(); ++a) {
      world.SetTarget(actuated[a], robot3d::TravellingSine(static_cast<int>(a), t, s.amplitude,
                                                           s.frequency, s.phase_lag));
    }
    world.Step(s.dt);
    t += s.dt;
  }
  const double seconds = robot3d::bench::ThreadSeconds() - start;
  return {static_cast<double>(steps) / seconds, world.CenterOfMass().x() - x0};
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  const std::vector<std::string> files = robot3d::bench::ParseArguments(
      argc, argv, s, {"morphologies/caterpillar.urdf", "tests/robot3d/data/chain7.urdf"});
  std::printf("# %g s at dt %g s, best of %d alternating runs, QuickStep %d iterations\n",
              s.duration, s.dt, s.repeat, s.iterations);
  std::printf("%-36s %14s %14s %7s %12s %12s %5s\n", "model", "robot3d st/s", "bare ODE st/s",
              "ratio", "r3d dx m", "bare dx m", "same");
  int status = 0;
  for (const std::string& file : files) {
    try {
      const robot3d::Model model = robot3d::LoadModel(file);
      const auto [best_r3d, best_bare] =
          robot3d::bench::BestOfAlternating(model, s, [&] { return RunBare(model, s); });
      const double ratio = best_r3d.steps_per_second / best_bare.steps_per_second;
      std::printf("%-36s %14.0f %14.0f %7.3f %12.6f %12.6f %5s\n", file.c_str(),
                  best_r3d.steps_per_second, best_bare.steps_per_second, ratio,
                  best_r3d.displacement_x, best_bare.displacement_x,
                  best_r3d.displacement_x == best_bare.displacement_x ? "yes" : "no");
      if (ratio < s.min_ratio) {
        std::fprintf(stderr, "%s: robot3d at %.3fx the bare ODE loop, below the required %.3fx\n",
                     file.c_str(), ratio, s.min_ratio);
        if (status == 0) status = 1;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), e.what());
      status = 2;
    }
  }
  return status;
}
