#include "heartbeat_watch.hpp"

#include <cstring>

#include <spdlog/spdlog.h>

namespace fzm::launcher {
namespace {

const char* state_name(msg::ServiceState s) {
  switch (s) {
    case msg::SERVICE_STARTING:
      return "starting";
    case msg::SERVICE_READY:
      return "ready";
    case msg::SERVICE_RUNNING:
      return "running";
    case msg::SERVICE_STOPPING:
      return "stopping";
    case msg::SERVICE_ERROR:
      return "error";
  }
  return "unknown";
}

dds::EndpointOptions with_lost_hook(std::function<void()> hook) {
  dds::EndpointOptions options;
  options.hooks.on_liveliness_lost = std::move(hook);
  return options;
}

}  // namespace

HeartbeatSample to_sample(const msg::Heartbeat& hb) {
  HeartbeatSample s;
  s.name = hb.name();
  s.pid = static_cast<pid_t>(hb.pid());
  s.version = hb.version();
  s.state = state_name(hb.state());
  s.detail = hb.detail();
  s.seq = hb.seq();
  return s;
}

HeartbeatWatch::HeartbeatWatch(dds::Participant& participant, Sink sink)
    : sink_(std::move(sink)),
      reader_(
          participant, dds::topics::kHeartbeat,
          [this](const msg::Heartbeat& hb, const dds::SampleMeta& meta) { on_sample(hb, meta); },
          with_lost_hook([this] { on_lost(); })) {
  ready_.store(true);
}

void HeartbeatWatch::on_sample(const msg::Heartbeat& hb, const dds::SampleMeta& meta) {
  {
    std::lock_guard lock(mutex_);
    writers_[meta.writer_guid] = static_cast<pid_t>(hb.pid());
  }
  sink_({to_sample(hb), false});
}

void HeartbeatWatch::on_lost() {
  if (!ready_.load()) return;
  // The hook does not say which writer; the reader's status does.
  eprosima::fastdds::dds::LivelinessChangedStatus status;
  if (reader_.native().get_liveliness_changed_status(status) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    return;
  }
  std::array<std::uint8_t, 16> guid{};
  const eprosima::fastrtps::rtps::octet* bytes = status.last_publication_handle.value;
  std::memcpy(guid.data(), bytes, guid.size());
  pid_t pid = 0;
  {
    std::lock_guard lock(mutex_);
    if (auto it = writers_.find(guid); it != writers_.end()) pid = it->second;
  }
  if (pid == 0) return;
  HeartbeatQueue::Event event;
  event.sample.pid = pid;
  event.lost = true;
  sink_(event);
}

}  // namespace fzm::launcher
