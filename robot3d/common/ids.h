#pragma once
// Typed indices of a world: a robot, and a joint, module, link, body, geom or IR sensor of that
// robot's Model. Each is its own type, so arguments cannot be swapped or mixed up: an id is
// made from an int explicitly (RobotId{1}), and reads as the int it wraps where a vector is
// indexed. Every accessor of a world checks the ids it is given in the same way
// (CheckId below): an id out of range is a robot3d::Error naming it, never undefined
// behaviour.

#include <cstddef>
#include <iterator>
#include <string>

#include "robot3d/common/error.h"

namespace robot3d {

/// An index tagged with what it indexes (Tag), in the manner of a type-safe index: constructed
/// from an int only explicitly, converted to int implicitly. Default: -1 (no element).
template <class Tag>
class Id {
 public:
  constexpr Id() = default;
  constexpr explicit Id(int value) : value_(value) {}
  constexpr operator int() const { return value_; }  // NOLINT: indexes vectors as an int
  constexpr int value() const { return value_; }
  constexpr Id& operator++() {
    ++value_;
    return *this;
  }
  /// The singular name of what it indexes in messages ("joint").
  static const char* noun() { return Tag::kNoun; }
  /// The plural ("joints").
  static const char* nouns() { return Tag::kNouns; }

 private:
  int value_ = -1;
};

struct RobotTag {
  static constexpr const char* kNoun = "robot";
  static constexpr const char* kNouns = "robots";
};
struct JointTag {
  static constexpr const char* kNoun = "joint";
  static constexpr const char* kNouns = "joints";
};
struct ModuleTag {
  static constexpr const char* kNoun = "module";
  static constexpr const char* kNouns = "modules";
};
struct LinkTag {
  static constexpr const char* kNoun = "link";
  static constexpr const char* kNouns = "links";
};
struct BodyTag {
  static constexpr const char* kNoun = "body";
  static constexpr const char* kNouns = "bodies";
};
struct GeomTag {
  static constexpr const char* kNoun = "geom";
  static constexpr const char* kNouns = "geoms";
};
struct SensorTag {
  static constexpr const char* kNoun = "IR sensor";
  static constexpr const char* kNouns = "IR sensors";
};

using RobotId = Id<RobotTag>;    ///< a robot of a world (0..State::robots()-1)
using JointId = Id<JointTag>;    ///< Model::joints of a robot
using ModuleId = Id<ModuleTag>;  ///< Model::modules
using LinkId = Id<LinkTag>;      ///< Model::links
using BodyId = Id<BodyTag>;      ///< Model::bodies
using GeomId = Id<GeomTag>;      ///< Model::collisions or Model::visuals
using SensorId = Id<SensorTag>;  ///< Model::ir_sensors

/// The ids 0..count-1, for range-for: `for (JointId j : Ids<JointId>(model.joints.size()))`.
template <class IdT>
class Ids {
 public:
  class iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = IdT;
    using difference_type = std::ptrdiff_t;
    using pointer = const IdT*;
    using reference = IdT;
    constexpr explicit iterator(int i) : i_(i) {}
    constexpr IdT operator*() const { return IdT(i_); }
    constexpr iterator& operator++() {
      ++i_;
      return *this;
    }
    constexpr bool operator==(const iterator& o) const { return i_ == o.i_; }
    constexpr bool operator!=(const iterator& o) const { return i_ != o.i_; }

   private:
    int i_;
  };
  constexpr explicit Ids(std::size_t count) : count_(static_cast<int>(count)) {}
  constexpr iterator begin() const { return iterator(0); }
  constexpr iterator end() const { return iterator(count_); }

 private:
  int count_;
};

/// "robot 1: " in a world of several robots, "" in a world of one: how a message about a
/// robot starts.
inline std::string RobotPrefix(RobotId robot, std::size_t robots) {
  if (robots <= 1) return {};
  std::string s = "robot ";
  s.append(std::to_string(robot.value())).append(": ");
  return s;
}

/// Throws robot3d::Error "joint 7 is out of range: robot 0 has 5 joints" unless 0 <= id <
/// count; `owner` names what the ids index into ("robot 0", "the world").
template <class IdT>
void CheckId(IdT id, std::size_t count, const std::string& owner) {
  if (id.value() >= 0 && static_cast<std::size_t>(id.value()) < count) return;
  std::string message = IdT::noun();
  message.append(" ")
      .append(std::to_string(id.value()))
      .append(" is out of range: ")
      .append(owner)
      .append(" has ")
      .append(std::to_string(count))
      .append(" ")
      .append(count == 1 ? IdT::noun() : IdT::nouns());
  throw Error(message);
}

/// "robot 3": the owner of a robot's ids in CheckId's messages.
inline std::string RobotName(RobotId robot) {
  std::string s = "robot ";
  s.append(std::to_string(robot.value()));
  return s;
}

}  // namespace robot3d
