// One physics step: actuators (servos, wheels, brakes as velocity motors), the engine's step,
// touch and collision events from its contacts, divergence guard. This is the hot loop of
// every experiment, so it allocates nothing and touches only flat arrays.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "robot3d/sim/state.h"

namespace robot3d {
void State::ApplyActuators() {
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    const RobotState& rs = robots_[r];
    const std::vector<ModelJoint>& joints = rs.model->joints;
    const MessageBus& liveness = *rs.bus;  // a dead module's joints go limp
    std::vector<JointMotor>& motors = motors_[r];
    const int robot = static_cast<int>(r);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const ModelJoint& mj = joints[j];
      const JointCommand& js = rs.joints[j];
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
      motors[j] = JointMotor{velocity, force};
    }
  }
}

void State::TakeContacts() {
  contact_count_ = 0;
  for (RobotState& rs : robots_) std::fill(rs.touching.begin(), rs.touching.end(), 0);
  const int boxes = static_cast<int>(options_.arena.boxes.size());
  using Kind = ContactSide::Kind;
  for (const ContactPair& c : engine_->contacts()) {
    contact_count_ += c.points;
    // touch: the organism geoms on either side
    for (const ContactSide* side : {&c.a, &c.b}) {
      if (side->kind == Kind::kRobot && side->module >= 0)
        robots_[side->robot].touching[side->module] = 1;
    }
    // what a collision event is with: an arena box or another robot (never the ground)
    if (c.a.kind == Kind::kRobot && c.b.kind == Kind::kRobot) {
      if (c.a.robot != c.b.robot) {
        robots_[c.a.robot].contacts_now.push_back(boxes + c.b.robot);
        robots_[c.b.robot].contacts_now.push_back(boxes + c.a.robot);
      }
    } else if (c.a.kind == Kind::kObstacle || c.b.kind == Kind::kObstacle) {
      const ContactSide& robot = c.a.kind == Kind::kRobot ? c.a : c.b;
      const ContactSide& box = c.a.kind == Kind::kRobot ? c.b : c.a;
      if (robot.kind == Kind::kRobot) robots_[robot.robot].contacts_now.push_back(box.box);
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
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const BodyMotion motion = engine_->Body(static_cast<int>(r), static_cast<int>(b));
      const Eigen::Vector3d& p = motion.position;
      const Eigen::Vector3d& v = motion.linear_velocity;
      const Eigen::Vector3d& w = motion.angular_velocity;
      // NaN fails every comparison, so "not below the limit" catches it too
      const bool ok = std::abs(p.x()) < far && std::abs(p.y()) < far && std::abs(p.z()) < far &&
                      std::abs(v.x()) < fast && std::abs(v.y()) < fast && std::abs(v.z()) < fast &&
                      std::abs(w.x()) < fast && std::abs(w.y()) < fast && std::abs(w.z()) < fast;
      if (!ok) {
        diverged_ = true;
        const std::string link = RobotPrefix(static_cast<int>(r)) + "body of link '" +
                                 model.links[model.bodies[b].links.front()].name + "'";
        const bool finite =
            std::isfinite(p.x() + p.y() + p.z() + v.x() + v.y() + v.z() + w.x() + w.y() + w.z());
        if (!finite) {
          divergence_ = link + " has a non-finite state";
          return;
        }
        // what broke the limit: the largest coordinate or speed, with its limit
        const double position = std::max({std::abs(p.x()), std::abs(p.y()), std::abs(p.z())});
        const double speed = std::max({std::abs(v.x()), std::abs(v.y()), std::abs(v.z())});
        const double spin = std::max({std::abs(w.x()), std::abs(w.y()), std::abs(w.z())});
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
  engine_->Step(dt, motors_);
  TakeContacts();
  CountCollisions(time_ + dt);
  // what the engine reported (a solver failure, a full buffer) stops the run as diverged
  if (std::string problems = engine_->TakeProblems(); !problems.empty()) {
    diverged_ = true;
    divergence_ = std::move(problems);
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
