#pragma once
// The message bus between docked modules: each module sends small
// fixed-size float messages to its neighbours; a message sent during control
// tick t arrives at tick t + latency (latency >= 1: never in the same tick).
// Messages can be dropped with a probability drawn from a seeded Rng, and a
// failed module sends nothing (and receives nothing).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "evorof/common/rng.h"
#include "robot3d/common/ids.h"

namespace robot3d {

/// Floats per message.
inline constexpr int kMessageFloats = 4;
using MessagePayload = std::array<float, kMessageFloats>;

struct Message {
  int from = -1;  ///< sending module
  int to = -1;    ///< receiving module
  std::int64_t sent_tick = 0;
  MessagePayload data{};
};

struct MessageBusOptions {
  int latency_ticks = 1;          ///< control ticks from send to delivery (>= 1)
  double drop_probability = 0.0;  ///< in [0, 1]
};

class MessageBus {
 public:
  /// `neighbours[m]`: modules docked to module m; `seed` drives the drops.
  MessageBus(std::vector<std::vector<int>> neighbours, const MessageBusOptions& options,
             std::uint64_t seed);

  /// Queues a message from `from` to its neighbour `to`; throws std::invalid_argument
  /// when `to` is not docked to `from`. Dropped at once if `from` is dead or the draw says so.
  void Send(ModuleId from, ModuleId to, const MessagePayload& data);
  /// Sends the same payload to every neighbour of `from`.
  void Broadcast(ModuleId from, const MessagePayload& data);

  /// Starts the next control tick: the messages due now become the inboxes.
  void AdvanceTick();
  /// Messages delivered to `module` at the current tick (in send order).
  std::span<const Message> Inbox(ModuleId module) const;

  /// The one liveness flag of a module: a dead module sends and receives nothing (what it
  /// had in flight is lost), and a State's actuators read the same flag (its joints go limp).
  void SetAlive(ModuleId module, bool alive);
  bool alive(ModuleId module) const { return alive_[Checked(module)] != 0; }
  const std::vector<int>& neighbours(ModuleId module) const { return neighbours_[Checked(module)]; }
  int modules() const { return static_cast<int>(neighbours_.size()); }
  std::int64_t tick() const { return tick_; }
  std::int64_t sent() const { return sent_; }
  std::int64_t dropped() const { return dropped_; }
  std::int64_t delivered() const { return delivered_; }
  const MessageBusOptions& options() const { return options_; }

 private:
  /// `module` as an index, checked as every id of a world is (robot3d/common/ids.h)
  std::size_t Checked(ModuleId module) const {
    CheckId(module, neighbours_.size(), "the message bus");
    return static_cast<std::size_t>(module.value());
  }
  std::vector<std::vector<int>> neighbours_;
  MessageBusOptions options_;
  evorof::Rng rng_;
  std::vector<std::uint8_t> alive_;  ///< per module; the actuators read it too
  std::vector<Message> in_flight_;
  std::vector<Message> delivered_now_;
  std::vector<std::size_t> inbox_begin_;  ///< per module + 1, offsets into delivered_now_
  std::vector<Message> due_;              ///< AdvanceTick's scratch: the messages due now
  std::vector<std::size_t> inbox_fill_;   ///< AdvanceTick's scratch: next free place per module
  std::int64_t tick_ = 0;
  std::int64_t sent_ = 0, dropped_ = 0, delivered_ = 0;
};

}  // namespace robot3d
