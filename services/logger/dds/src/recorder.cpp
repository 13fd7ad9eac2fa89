#include "fzm/logger/recorder.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "fzm/dds/qos.hpp"
#include "fzm/logger/select.hpp"

namespace fzm::logger {

Recorder::Recorder(dds::Participant& participant, const RecorderOptions& options) {
  std::vector<TopicInfo> selected;
  for (const auto& t : catalogue_topics()) {
    if (topic_selected(t.info.name, options.include, options.exclude)) selected.push_back(t.info);
  }
  if (selected.empty()) throw std::invalid_argument("--include/--exclude select no topic of the catalogue");
  store_ = std::make_unique<StoreWriter>(options.store, selected, types_for(selected));
  // The heartbeat reader is created last, so its announcement follows every
  // other reader's in this participant's discovery stream, which a remote
  // participant processes in order: a heartbeat heard from a process then
  // shows that process had already matched its writers to every other
  // reader here (heartbeats_heard(); docs/logger.md).
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < selected.size(); ++i) {
    if (selected[i].name == dds::topics::kHeartbeat.spec.name) {
      heartbeat_topic_ = i;
    } else {
      order.push_back(i);
    }
  }
  if (heartbeat_topic_) order.push_back(*heartbeat_topic_);
  readers_.resize(selected.size());
  losses_ = std::make_unique<Losses[]>(selected.size());
  for (const std::uint32_t i : order) {
    dds::EndpointOptions endpoint;
    endpoint.heartbeat_response_delay = options.ack_delay;
    endpoint.hooks.on_sample_lost = [this, i](std::uint64_t total) {
      losses_[i].lost.store(total);
      store_->note_lost(i, total + losses_[i].dropped.load());
    };
    endpoint.hooks.on_instance_limit_drop = [this, i](std::uint64_t total) {
      const bool first = losses_[i].dropped.exchange(total) == 0;
      store_->note_lost(i, losses_[i].lost.load() + total);
      if (first)
        spdlog::warn(
            "logger: {}: samples of more keys than the reader's limit of {} dropped (counted as lost)",
            store_->topics()[i].name, dds::kKeepAllMaxInstances);
    };
    readers_[i] = std::make_unique<RawReader>(participant, selected[i], recording_qos(selected[i]),
                                              RawReader::Drain{[this] { notify(); }}, std::move(endpoint));
  }
  drain_thread_ = std::thread([this] { drain_loop(); });
  const std::string file = store_->stats().files.back();
  if (options.store.next_if_exists && file != options.store.path && file != part_path(options.store.path, 0))
    spdlog::warn("{} exists (a recording kept from before): recording into {}", options.store.path, file);
  spdlog::info("recording {} topics into {}", selected.size(), file);
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const std::exception& e) {
    spdlog::error("closing the recording: {}", e.what());
  }
}

void Recorder::notify() {
  // Only the first arrival after a drain began takes the lock.
  if (pending_.exchange(true, std::memory_order_acq_rel)) return;
  std::lock_guard lock(wake_mutex_);
  wake_cv_.notify_one();
}

void Recorder::drain_once(std::vector<Sample>& batch) {
  pending_.store(false, std::memory_order_release);
  std::size_t readers_with_data = 0;
  for (std::uint32_t i = 0; i < readers_.size(); ++i) readers_with_data += readers_[i]->drain(i, batch) > 0;
  if (batch.empty()) return;
  // Each reader's run is in log-time order; merge the runs (stable: a
  // writer's samples keep their order), then keep log time from going back
  // across drains, so the file's insertion order is its log-time order.
  if (heartbeat_topic_) {
    std::lock_guard lock(heard_mutex_);
    for (const auto& s : batch) {
      if (s.topic != *heartbeat_topic_) continue;
      dds::GuidPrefix p{};
      std::copy_n(s.writer_guid.begin(), p.size(), p.begin());
      heartbeats_heard_.insert(p);
    }
  }
  auto by_time = [](const Sample& a, const Sample& b) { return a.log_time_ns < b.log_time_ns; };
  if (readers_with_data > 1 && !std::is_sorted(batch.begin(), batch.end(), by_time)) {
    std::stable_sort(batch.begin(), batch.end(), by_time);
  }
  for (auto& s : batch) {
    last_log_time_ns_ = std::max(last_log_time_ns_, s.log_time_ns);
    s.log_time_ns = last_log_time_ns_;
  }
  store_->push(std::move(batch));
  batch.clear();
}

void Recorder::drain_loop() {
  std::vector<Sample> batch;
  for (;;) {
    {
      std::unique_lock lock(wake_mutex_);
      // The timeout only bounds a missed wake-up; arrivals notify.
      wake_cv_.wait_for(lock, std::chrono::milliseconds(50),
                        [&] { return stopping_ || pending_.load(std::memory_order_acquire); });
      if (stopping_) return;
    }
    try {
      drain_once(batch);
    } catch (const std::exception& e) {
      // Nothing may escape the thread; what was taken is lost, and said so.
      spdlog::error("recorder: lost {} samples taken from the readers: {}", batch.size(), e.what());
      batch.clear();
    }
  }
}

void Recorder::stop() {
  if (drain_thread_.joinable()) {
    {
      std::lock_guard lock(wake_mutex_);
      stopping_ = true;
    }
    wake_cv_.notify_one();
    drain_thread_.join();
    std::vector<Sample> batch;
    drain_once(batch);  // what arrived up to now
  }
  readers_.clear();
  store_->close();
}

std::size_t Recorder::matched() const {
  std::size_t n = 0;
  for (const auto& r : readers_) n += r->matched();
  return n;
}

std::size_t Recorder::heartbeats_heard() const {
  std::lock_guard lock(heard_mutex_);
  return heartbeats_heard_.size();
}

std::vector<std::size_t> Recorder::matched_per_topic() const {
  std::vector<std::size_t> out;
  out.reserve(readers_.size());
  for (const auto& r : readers_) out.push_back(r->matched());
  return out;
}

std::string summary_table(const std::vector<TopicInfo>& topics, const StoreWriter::Stats& stats) {
  std::ostringstream out;
  std::size_t width = 5;
  for (const auto& t : topics) width = std::max(width, t.name.size());
  std::uint64_t lost = 0;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s %12s %8s\n", static_cast<int>(width), "topic", "samples", "lost");
  out << line;
  for (std::size_t i = 0; i < topics.size() && i < stats.topics.size(); ++i) {
    std::snprintf(line, sizeof line, "%-*s %12llu %8llu\n", static_cast<int>(width), topics[i].name.c_str(),
                  static_cast<unsigned long long>(stats.topics[i].samples),
                  static_cast<unsigned long long>(stats.topics[i].lost));
    out << line;
    lost += stats.topics[i].lost;
  }
  std::snprintf(line, sizeof line, "%-*s %12llu %8llu  (%llu batches, %zu file%s)\n", static_cast<int>(width),
                "total", static_cast<unsigned long long>(stats.committed),
                static_cast<unsigned long long>(lost), static_cast<unsigned long long>(stats.batches),
                stats.files.size(), stats.files.size() == 1 ? "" : "s");
  out << line;
  return out.str();
}

}  // namespace fzm::logger
