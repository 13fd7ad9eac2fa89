#include "fzm/app/heartbeat.hpp"

#include <unistd.h>

#include <spdlog/spdlog.h>

namespace fzm::app {

const char* version() {
  return FZM_VERSION;
}

HeartbeatPublisher::HeartbeatPublisher(dds::Participant& participant, std::string name,
                                       std::chrono::milliseconds period)
    : writer_(participant, dds::topics::kHeartbeat), period_(period) {
  sample_.name(name);  // a string<64>: copied into a fixed_string, moving would not help
  sample_.pid(static_cast<std::int32_t>(::getpid()));
  sample_.version(version());
  sample_.state(msg::SERVICE_STARTING);
  thread_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      publish_locked();
      cv_.wait_for(lock, period_, [this] { return stop_; });
    }
  });
}

HeartbeatPublisher::~HeartbeatPublisher() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void HeartbeatPublisher::set_state(msg::ServiceState state, std::string detail) {
  std::lock_guard lock(mutex_);
  sample_.state(state);
  sample_.detail(std::move(detail));
  publish_locked();
}

void HeartbeatPublisher::publish_locked() {
  sample_.seq(sample_.seq() + 1);
  sample_.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count());
  if (!writer_.write(sample_)) spdlog::warn("heartbeat write failed");
}

}  // namespace fzm::app
