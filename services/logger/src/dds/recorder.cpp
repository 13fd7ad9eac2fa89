#include "fzm/logger/recorder.hpp"

#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "fzm/logger/select.hpp"

namespace fzm::logger {

Recorder::Recorder(dds::Participant& participant, const RecorderOptions& options) {
  std::vector<TopicInfo> selected;
  for (const auto& t : catalogue_topics()) {
    if (topic_selected(t.info.name, options.include, options.exclude)) selected.push_back(t.info);
  }
  if (selected.empty()) throw std::invalid_argument("--include/--exclude select no topic of the catalogue");
  store_ = std::make_unique<StoreWriter>(options.store, selected, types_for(selected));
  for (std::uint32_t i = 0; i < selected.size(); ++i) {
    dds::EndpointOptions endpoint;
    endpoint.hooks.on_sample_lost = [this, i](std::uint64_t total) { store_->note_lost(i, total); };
    auto on_batch = [this, i](std::vector<std::pair<std::vector<std::uint8_t>, dds::SampleMeta>>& batch) {
      // Delivery time, not the RTPS reception stamp: a retransmitted sample
      // can be received after later ones, but is delivered in order.
      const auto now = now_ns();
      std::vector<Sample> samples(batch.size());
      for (std::size_t k = 0; k < batch.size(); ++k) {
        auto& s = samples[k];
        s.topic = i;
        s.log_time_ns = now;
        s.source_time_ns = batch[k].second.source_timestamp_ns;
        s.writer_guid = batch[k].second.writer_guid;
        s.sequence_number = batch[k].second.sequence_number;
        s.data = std::move(batch[k].first);
      }
      store_->push(std::move(samples));
    };
    readers_.push_back(std::make_unique<RawReader>(participant, selected[i], recording_qos(selected[i]),
                                                   RawReader::BatchCallback(std::move(on_batch)),
                                                   std::move(endpoint)));
  }
  spdlog::info("recording {} topics into {}", selected.size(), options.store.path);
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const std::exception& e) {
    spdlog::error("closing the recording: {}", e.what());
  }
}

void Recorder::stop() {
  readers_.clear();  // no callback runs after this
  store_->close();
}

std::size_t Recorder::matched() const {
  std::size_t n = 0;
  for (const auto& r : readers_) n += r->matched();
  return n;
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
