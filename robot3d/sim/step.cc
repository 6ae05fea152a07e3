// One physics step: actuators, collision detection with contact filtering,
// QuickStep, divergence guard. This is the hot loop of every experiment, so
// it allocates nothing and touches only flat arrays.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "robot3d/common/ode_library.h"
#include "robot3d/sim/ode_world.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

constexpr unsigned long kGroundCategory = 2, kObstacleCategory = 4;

int BodySlot(dBodyID body, int static_slot) {
  return body ? static_cast<int>(reinterpret_cast<std::intptr_t>(dBodyGetData(body))) : static_slot;
}

}  // namespace

void State::ApplyActuators() {
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    const RobotState& rs = robots_[r];
    const std::vector<ModelJoint>& joints = rs.model->joints;
    const MessageBus& liveness = *rs.bus;  // a dead module's joints go limp
    const std::vector<Ode::Joint>& ode_joints = ode_->robots[r].joints;
    const int robot = static_cast<int>(r);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const ModelJoint& mj = joints[j];
      const JointCommand& js = rs.joints[j];
      const Ode::Joint& oj = ode_joints[j];
      double velocity = 0.0;
      double force;
      if (js.mode != JointMode::kPassive && (mj.module < 0 || liveness.alive(mj.module))) {
        if (js.mode == JointMode::kPosition) {
          // a servo never aims past its joint's range: fighting the stop only
          // costs solver accuracy
          const double target = mj.limited ? std::clamp(js.target, mj.lower, mj.upper) : js.target;
          velocity =
              ServoVelocity(mj.kp, target, JointPosition(robot, static_cast<int>(j)), mj.velocity);
        } else {
          velocity = mj.velocity > 0 ? std::clamp(js.target, -mj.velocity, mj.velocity) : js.target;
        }
        force = mj.effort;
      } else {
        // passive: Coulomb friction plus viscous damping as a brake towards zero
        // velocity; a brake never adds energy, so any damping stays stable
        force = mj.friction;
        if (mj.damping > 0)
          force += mj.damping * std::abs(JointVelocity(robot, static_cast<int>(j)));
      }
      if (oj.hinge) {
        dJointSetAMotorParam(oj.motor, dParamVel, velocity);
        dJointSetAMotorParam(oj.motor, dParamFMax, force);
      } else {
        dJointSetLMotorParam(oj.motor, dParamVel, velocity);
        dJointSetLMotorParam(oj.motor, dParamFMax, force);
      }
    }
  }
}

void State::Ode::AddContacts(State& s, dGeomID a, dGeomID b, double friction) {
  Ode& o = *s.ode_;
  const int n = dCollide(a, b, static_cast<int>(o.contact_buffer.size()), &o.contact_buffer[0].geom,
                         sizeof(dContact));
  if (n == 0) return;
  const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  for (int i = 0; i < n; ++i) {
    dContact& c = o.contact_buffer[i];
    c.surface.mu = friction;
    dJointID joint = dJointCreateContact(o.world, o.contacts, &c);
    dJointAttach(joint, ba, bb);
  }
  s.contact_count_ += n;
  // touch: the organism geoms on either side
  const auto owner_of = [&o](dGeomID g) -> const GeomOwner& {
    return o.geom_owner[reinterpret_cast<std::intptr_t>(dGeomGetData(g))];
  };
  for (dGeomID g : {a, b}) {
    if (dGeomGetCategoryBits(g) == 1) {
      const GeomOwner& owner = owner_of(g);
      if (owner.module >= 0) s.robots_[owner.robot].touching[owner.module] = 1;
    }
  }
  // what a collision event is with: an arena box or another robot (never the ground)
  const unsigned long ca = dGeomGetCategoryBits(a), cb = dGeomGetCategoryBits(b);
  const int boxes = static_cast<int>(s.options_.arena.boxes.size());
  if (ca == 1 && cb == 1) {
    const int ra = owner_of(a).robot, rb = owner_of(b).robot;
    if (ra != rb) {
      s.robots_[ra].contacts_now.push_back(boxes + rb);
      s.robots_[rb].contacts_now.push_back(boxes + ra);
    }
  } else if ((ca | cb) & kObstacleCategory) {
    const dGeomID organism = ca == 1 ? a : b, box = ca == 1 ? b : a;
    s.robots_[owner_of(organism).robot].contacts_now.push_back(
        static_cast<int>(reinterpret_cast<std::intptr_t>(dGeomGetData(box))));
  }
}

void State::Ode::NearCallback(void* data, dGeomID a, dGeomID b) {
  State& s = *static_cast<State*>(data);
  const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (ba == bb) return;
  const unsigned long ca = dGeomGetCategoryBits(a), cb = dGeomGetCategoryBits(b);
  double friction = s.options_.contact.friction;
  if ((ca | cb) & kGroundCategory) {
    friction = s.options_.arena.ground_friction;
  } else if ((ca | cb) & kObstacleCategory) {
    friction = s.options_.arena.obstacle_friction;
  } else {
    // two organism geoms: the same robot's are filtered, different robots' always collide
    const Ode& o = *s.ode_;
    const int ra = o.geom_owner[reinterpret_cast<std::intptr_t>(dGeomGetData(a))].robot;
    const int rb = o.geom_owner[reinterpret_cast<std::intptr_t>(dGeomGetData(b))].robot;
    if (ra == rb) {
      const Robot& r = o.robots[ra];
      const int slot = r.slots - 1;
      if (r.Excluded(BodySlot(ba, slot), BodySlot(bb, slot))) return;
    }
  }
  AddContacts(s, a, b, friction);
}

void State::Ode::RobotPairCallback(void* data, dGeomID a, dGeomID b) {
  dSpaceCollide2(a, b, data, &NearCallback);
}

void State::Collide() {
  Ode& o = *ode_;
  contact_count_ = 0;
  for (RobotState& rs : robots_) std::fill(rs.touching.begin(), rs.touching.end(), 0);
  const std::size_t n = o.robots.size();
  // within each robot, between robots, then against the ground and the obstacles (for one
  // robot the order of a single organism)
  if (options_.self_collision) {
    for (const Ode::Robot& r : o.robots) dSpaceCollide(r.space, this, &Ode::NearCallback);
  }
  if (o.robot_spaces) {
    dSpaceCollide(o.robot_spaces, this, &Ode::RobotPairCallback);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = i + 1; k < n; ++k) {
        dSpaceCollide2(reinterpret_cast<dGeomID>(o.robots[i].space),
                       reinterpret_cast<dGeomID>(o.robots[k].space), this, &Ode::NearCallback);
      }
    }
  }
  if (o.ground) {
    for (const Ode::Robot& r : o.robots)
      dSpaceCollide2(reinterpret_cast<dGeomID>(r.space), o.ground, this, &Ode::NearCallback);
  }
  if (!options_.arena.boxes.empty()) {
    for (const Ode::Robot& r : o.robots) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(r.space), reinterpret_cast<dGeomID>(o.obstacles),
                     this, &Ode::NearCallback);
    }
  }
}

void State::CountCollisions(double time) {
  const double gap = options_.collision_gap_s;
  for (RobotState& rs : robots_) {
    std::vector<int>& now = rs.contacts_now;
    std::vector<std::pair<int, double>>& recent = rs.contacts_recent;
    rs.colliding = !now.empty();
    for (int other : now) {
      auto seen =
          std::find_if(recent.begin(), recent.end(),
                       [other](const std::pair<int, double>& c) { return c.first == other; });
      if (seen == recent.end()) {
        ++rs.collisions;  // nothing of it within the gap: a new event
        recent.emplace_back(other, time);
      } else {
        seen->second = time;
      }
    }
    now.clear();
    // forget what was last touched longer ago than the gap
    recent.erase(
        std::remove_if(recent.begin(), recent.end(),
                       [&](const std::pair<int, double>& c) { return time - c.second > gap; }),
        recent.end());
  }
}

void State::CheckDivergence() {
  const double far = options_.max_distance, fast = options_.max_speed;
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    const Model& model = *robots_[r].model;
    const std::vector<dBodyID>& bodies = ode_->robots[r].bodies;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const dReal* p = dBodyGetPosition(bodies[b]);
      const dReal* v = dBodyGetLinearVel(bodies[b]);
      const dReal* w = dBodyGetAngularVel(bodies[b]);
      // NaN fails every comparison, so "not below the limit" catches it too
      const bool ok = std::abs(p[0]) < far && std::abs(p[1]) < far && std::abs(p[2]) < far &&
                      std::abs(v[0]) < fast && std::abs(v[1]) < fast && std::abs(v[2]) < fast &&
                      std::abs(w[0]) < fast && std::abs(w[1]) < fast && std::abs(w[2]) < fast;
      if (!ok) {
        diverged_ = true;
        const std::string link = RobotPrefix(static_cast<int>(r)) + "body of link '" +
                                 model.links[model.bodies[b].links.front()].name + "'";
        const bool finite =
            std::isfinite(p[0] + p[1] + p[2] + v[0] + v[1] + v[2] + w[0] + w[1] + w[2]);
        if (!finite) {
          divergence_ = link + " has a non-finite state";
          return;
        }
        // what broke the limit: the largest coordinate or speed, with its limit
        const double position = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
        const double speed = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
        const double spin = std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2])});
        char what[160];
        if (position >= far)
          std::snprintf(what, sizeof what, "a coordinate of %g m (limit %g m)", position, far);
        else if (speed >= fast)
          std::snprintf(what, sizeof what, "a speed of %g m/s (limit %g)", speed, fast);
        else
          std::snprintf(what, sizeof what, "an angular speed of %g rad/s (limit %g)", spin, fast);
        divergence_ = link + " left the limits: " + what;
        return;
      }
    }
  }
}

void State::StepOnce(double dt) {
  if (diverged_) return;
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("time step must be > 0");
  ApplyActuators();
  Collide();
  CountCollisions(time_ + dt);
  dWorldQuickStep(ode_->world, dt);
  dJointGroupEmpty(ode_->contacts);
  // a message ODE reported (its handler records it) stops the run as diverged
  if (std::string messages = TakeOdeMessages(); !messages.empty()) {
    diverged_ = true;
    divergence_ = "ODE reported: " + messages;
    return;
  }
  time_ += dt;
  ++steps_;
  CheckDivergence();
}

void Step(const Model& model, State& state, double dt) {
  if (&model != &state.model())
    throw std::invalid_argument("Step(): the state belongs to another model");
  state.StepOnce(dt);
}

void Step(State& state, double dt) { state.StepOnce(dt); }

}  // namespace robot3d
