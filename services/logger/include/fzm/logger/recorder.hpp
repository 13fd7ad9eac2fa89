#pragma once
// Records the selected catalogue topics from a participant into a
// StoreWriter: one reliable keep-all raw reader per topic; each sample's
// bytes and metadata are queued as they arrive (no decoding).

#include <memory>
#include <string>
#include <vector>

#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {

struct RecorderOptions {
  StoreOptions store;
  std::vector<std::string> include;  // patterns; empty: every topic
  std::vector<std::string> exclude;
};

class Recorder {
 public:
  // Throws std::invalid_argument when the patterns select no topic, and
  // StoreError when the file cannot be created.
  Recorder(dds::Participant& participant, const RecorderOptions& options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Deletes the readers, then commits and closes the file. Idempotent;
  // rethrows a store failure.
  void stop();
  StoreWriter::Stats stats() const { return store_->stats(); }
  std::string store_error() const { return store_->error(); }
  const std::vector<TopicInfo>& topics() const { return store_->topics(); }
  // Writers matched, summed over the topics.
  std::size_t matched() const;

 private:
  std::unique_ptr<StoreWriter> store_;
  std::vector<std::unique_ptr<RawReader>> readers_;
};

// The stop summary: one line per topic with samples and losses, and totals.
std::string summary_table(const std::vector<TopicInfo>& topics, const StoreWriter::Stats& stats);

}  // namespace fzm::logger
