#pragma once
// Collision events of the robots of a world (docs/robot3d.md, "Collisions"): a contact with an
// arena obstacle (wall, box, maze cell) or with another robot starts an event unless the robot
// touched that same obstacle or robot within the collision gap, so a continuing contact (also
// one that chatters, as a robot pushing against a wall does) is one event. The ground and the
// robot's own parts never count. A part of the world (robot3d/sim/state.h).

#include <cstdint>
#include <utility>
#include <vector>

#include "robot3d/physics/physics_engine.h"

namespace robot3d {

class CollisionEvents {
 public:
  CollisionEvents() = default;
  /// For `robots` robots among `boxes` arena boxes; events closer than `gap_s` are one.
  CollisionEvents(std::size_t robots, std::size_t boxes, double gap_s);

  /// Counts the events of the contacts of a step that ended at `time` (s).
  void TakeContacts(const std::vector<ContactPair>& contacts, double time);

  std::int64_t count(int robot) const { return robots_[static_cast<std::size_t>(robot)].count; }
  bool colliding(int robot) const { return robots_[static_cast<std::size_t>(robot)].colliding; }

 private:
  struct RobotEvents {
    // what the robot touches in a step: arena boxes 0..B-1, robots B..B+R-1
    std::vector<int> now;
    // what it touched within the gap, with the time of the last touch (s)
    std::vector<std::pair<int, double>> recent;
    std::int64_t count = 0;
    bool colliding = false;
  };
  std::vector<RobotEvents> robots_;
  int boxes_ = 0;
  double gap_s_ = 0.0;
};

}  // namespace robot3d
