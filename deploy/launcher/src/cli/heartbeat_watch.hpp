#pragma once
// The DDS edge of the launcher: heartbeats (fzm/system/heartbeat) turned into
// DDS-free HeartbeatQueue events, with liveliness loss mapped back to the pid
// of the writer that lost it.

#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <mutex>

#include "fzm/dds/participant.hpp"
#include "fzm/launcher/runtime.hpp"

namespace fzm::launcher {

class HeartbeatWatch {
 public:
  // `sink` runs on a middleware thread; it must be thread-safe and not throw.
  using Sink = std::function<void(const HeartbeatQueue::Event&)>;
  HeartbeatWatch(dds::Participant& participant, Sink sink);
  HeartbeatWatch(const HeartbeatWatch&) = delete;
  HeartbeatWatch& operator=(const HeartbeatWatch&) = delete;

 private:
  void on_sample(const msg::Heartbeat& hb, const dds::SampleMeta& meta);
  void on_lost();

  Sink sink_;
  std::mutex mutex_;  // guards writers_
  std::map<std::array<std::uint8_t, 16>, pid_t> writers_;
  std::atomic<bool> ready_{false};  // reader_ constructed: the lost hook may use it
  dds::Reader<msg::Heartbeat> reader_;
};

HeartbeatSample to_sample(const msg::Heartbeat& hb);

}  // namespace fzm::launcher
