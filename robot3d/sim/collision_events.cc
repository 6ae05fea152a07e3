#include "robot3d/sim/collision_events.h"

#include <algorithm>

namespace robot3d {

CollisionEvents::CollisionEvents(std::size_t robots, std::size_t boxes, double gap_s)
    : robots_(robots), boxes_(static_cast<int>(boxes)), gap_s_(gap_s) {
  for (RobotEvents& r : robots_) {
    r.now.reserve(16);
    r.recent.reserve(16);
  }
}

void CollisionEvents::TakeContacts(const std::vector<ContactPair>& contacts, double time) {
  using Kind = ContactSide::Kind;
  for (const ContactPair& c : contacts) {
    // what a collision event is with: an arena box or another robot (never the ground)
    if (c.a.kind == Kind::kRobot && c.b.kind == Kind::kRobot) {
      if (c.a.robot != c.b.robot) {
        robots_[static_cast<std::size_t>(c.a.robot)].now.push_back(boxes_ + c.b.robot);
        robots_[static_cast<std::size_t>(c.b.robot)].now.push_back(boxes_ + c.a.robot);
      }
    } else if (c.a.kind == Kind::kObstacle || c.b.kind == Kind::kObstacle) {
      const ContactSide& robot = c.a.kind == Kind::kRobot ? c.a : c.b;
      const ContactSide& box = c.a.kind == Kind::kRobot ? c.b : c.a;
      if (robot.kind == Kind::kRobot)
        robots_[static_cast<std::size_t>(robot.robot)].now.push_back(box.box);
    }
  }
  for (RobotEvents& rs : robots_) {
    std::vector<int>& now = rs.now;
    std::vector<std::pair<int, double>>& recent = rs.recent;
    rs.colliding = !now.empty();
    for (int other : now) {
      auto seen =
          std::find_if(recent.begin(), recent.end(),
                       [other](const std::pair<int, double>& c) { return c.first == other; });
      if (seen == recent.end()) {
        ++rs.count;  // nothing of it within the gap: a new event
        recent.emplace_back(other, time);
      } else {
        seen->second = time;
      }
    }
    now.clear();
    // forget what was last touched longer ago than the gap
    recent.erase(
        std::remove_if(recent.begin(), recent.end(),
                       [&](const std::pair<int, double>& c) { return time - c.second > gap_s_; }),
        recent.end());
  }
}

}  // namespace robot3d
