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
        const std::string link = RobotPrefix(RobotId(static_cast<int>(r)), robots_.size()) +
                                 "body of link '" +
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

void State::Step(double dt) {
  if (!actuators_.rejection().empty() && !diverged_) {
    diverged_ = true;  // a controller's non-finite target ends the run as a blow-up would
    divergence_ = actuators_.rejection();
  }
  if (diverged_) return;
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("time step must be > 0");
  actuators_.Motors(*engine_, buses_, motors_);
  engine_->Step(dt, motors_);
  const std::vector<ContactPair>& contacts = engine_->contacts();
  contact_count_ = 0;
  for (const ContactPair& c : contacts) contact_count_ += c.points;
  sensors_.TakeContacts(contacts);
  collisions_.TakeContacts(contacts, time_ + dt);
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

}  // namespace robot3d
