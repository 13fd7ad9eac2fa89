#pragma once
// Publishes the process's heartbeat (name, pid, state, version) at a fixed
// rate on fzm/system/heartbeat, from its own thread.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "fzm/dds/participant.hpp"

namespace fzm::app {

class HeartbeatPublisher {
 public:
  HeartbeatPublisher(dds::Participant& participant, std::string name,
                     std::chrono::milliseconds period = std::chrono::milliseconds(500));
  ~HeartbeatPublisher();
  HeartbeatPublisher(const HeartbeatPublisher&) = delete;
  HeartbeatPublisher& operator=(const HeartbeatPublisher&) = delete;

  // Publishes at once when the state changes.
  void set_state(msg::ServiceState state, std::string detail = {});

 private:
  void publish_locked();

  dds::Writer<msg::Heartbeat> writer_;
  msg::Heartbeat sample_;
  std::chrono::milliseconds period_;
  std::mutex mutex_;  // guards sample_ and stop_
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

// The version string every service reports.
const char* version();

}  // namespace fzm::app
