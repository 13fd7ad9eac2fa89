#pragma once
// Records the selected catalogue topics from a participant into a
// StoreWriter: one reliable keep-all raw reader per topic, drained in bulk
// by one recorder thread that queues each sample's bytes and metadata
// (no decoding). The middleware's receive thread only wakes that thread.

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {

struct RecorderOptions {
  StoreOptions store;
  std::vector<std::string> include;  // patterns; empty: every topic
  std::vector<std::string> exclude;
  // How long the readers gather heartbeats before they answer them
  // (RawReader::kDrainAckDelay).
  std::chrono::milliseconds ack_delay = RawReader::kDrainAckDelay;
};

class Recorder {
 public:
  // Throws std::invalid_argument when the patterns select no topic, and
  // StoreError when the file cannot be created.
  Recorder(dds::Participant& participant, const RecorderOptions& options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Takes what the readers hold, deletes them, then commits and closes the
  // file. Idempotent; rethrows a store failure.
  void stop();
  StoreWriter::Stats stats() const { return store_->stats(); }
  std::string store_error() const { return store_->error(); }
  const std::vector<TopicInfo>& topics() const { return store_->topics(); }
  // Writers matched, summed over the topics.
  std::size_t matched() const;
  // Writers matched now by each topic's reader, in topics() order.
  std::vector<std::size_t> matched_per_topic() const;
  // Participants a heartbeat sample has come from (fzm/system/heartbeat,
  // when recorded). The heartbeat reader is created after every other
  // reader, so each of them had matched that participant's writers on the
  // writer's side before it sent the heartbeat heard.
  std::size_t heartbeats_heard() const;

 private:
  void notify();
  void drain_loop();
  // Takes every reader's waiting samples into the store; the drain thread's.
  void drain_once(std::vector<Sample>& batch);

  std::unique_ptr<StoreWriter> store_;
  std::vector<std::unique_ptr<RawReader>> readers_;
  // Per topic: samples Fast DDS reported lost, and samples it dropped for
  // the key limit (acknowledged to their writers, never delivered); the
  // recording's `lost` is their sum.
  struct Losses {
    std::atomic<std::uint64_t> lost{0};
    std::atomic<std::uint64_t> dropped{0};
  };
  std::unique_ptr<Losses[]> losses_;
  std::atomic<bool> pending_{false};  // data arrived since the last drain began
  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
  bool stopping_ = false;                         // guarded by wake_mutex_
  std::int64_t last_log_time_ns_ = 0;             // drain thread only
  std::optional<std::uint32_t> heartbeat_topic_;  // index of fzm/system/heartbeat, if recorded
  mutable std::mutex heard_mutex_;
  std::set<dds::GuidPrefix> heartbeats_heard_;  // guarded by heard_mutex_
  std::thread drain_thread_;
};

// The stop summary: one line per topic with samples and losses, and totals.
std::string summary_table(const std::vector<TopicInfo>& topics, const StoreWriter::Stats& stats);

}  // namespace fzm::logger
