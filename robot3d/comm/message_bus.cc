#include "robot3d/comm/message_bus.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace robot3d {

MessageBus::MessageBus(std::vector<std::vector<int>> neighbours, const MessageBusOptions& options,
                       std::uint64_t seed)
    : neighbours_(std::move(neighbours)),
      options_(options),
      rng_(evorof::DeriveSeed(seed, "message-drop")),
      alive_(neighbours_.size(), 1),
      inbox_begin_(neighbours_.size() + 1, 0) {
  if (options_.latency_ticks < 1) throw std::invalid_argument("message latency must be >= 1 tick");
  if (!(options_.drop_probability >= 0 && options_.drop_probability <= 1)) {
    throw std::invalid_argument("message drop probability must be in [0, 1]");
  }
}

void MessageBus::Send(ModuleId from, ModuleId to, const MessagePayload& data) {
  const std::vector<int>& n = neighbours_[Checked(from)];
  Checked(to);
  if (!std::binary_search(n.begin(), n.end(), to.value())) {
    throw std::invalid_argument("module " + std::to_string(from) + " is not docked to module " +
                                std::to_string(to));
  }
  if (!alive_[Checked(from)]) return;
  ++sent_;
  // the draw happens for every message so that drops do not shift other streams
  if (options_.drop_probability > 0 && rng_.Bernoulli(options_.drop_probability)) {
    ++dropped_;
    return;
  }
  in_flight_.push_back(Message{from.value(), to.value(), tick_, data});
}

void MessageBus::Broadcast(ModuleId from, const MessagePayload& data) {
  for (int to : neighbours_[Checked(from)]) Send(from, ModuleId(to), data);
}

void MessageBus::AdvanceTick() {
  ++tick_;
  due_.clear();
  std::size_t keep = 0;
  for (std::size_t i = 0; i < in_flight_.size(); ++i) {
    const Message& m = in_flight_[i];
    if (m.sent_tick + options_.latency_ticks <= tick_) {
      if (alive_[m.to]) due_.push_back(m);
    } else {
      in_flight_[keep++] = m;
    }
  }
  in_flight_.resize(keep);
  // grouped by receiver with a counting sort (stable: sender order and send order are kept;
  // the buffers keep their capacity, so a tick allocates nothing)
  delivered_ += static_cast<std::int64_t>(due_.size());
  std::fill(inbox_begin_.begin(), inbox_begin_.end(), 0);
  for (const Message& m : due_) ++inbox_begin_[static_cast<std::size_t>(m.to) + 1];
  for (std::size_t k = 1; k < inbox_begin_.size(); ++k) inbox_begin_[k] += inbox_begin_[k - 1];
  inbox_fill_.assign(inbox_begin_.begin(), inbox_begin_.end() - 1);
  delivered_now_.resize(due_.size());
  for (const Message& m : due_) delivered_now_[inbox_fill_[static_cast<std::size_t>(m.to)]++] = m;
}

std::span<const Message> MessageBus::Inbox(ModuleId module) const {
  const std::size_t begin = inbox_begin_[Checked(module)];
  const std::size_t end = inbox_begin_[Checked(module) + 1];
  return std::span<const Message>(delivered_now_.data() + begin, end - begin);
}

void MessageBus::SetAlive(ModuleId module, bool alive) {
  alive_[Checked(module)] = alive ? 1 : 0;
  if (!alive) {
    // what a dead module had sent but not yet delivered is lost with it
    std::erase_if(in_flight_, [module](const Message& m) { return m.from == module.value(); });
  }
}

}  // namespace robot3d
