#include "fzm/logger/replay.hpp"

#include <map>
#include <memory>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/select.hpp"

namespace fzm::logger {

ReplayStats replay(dds::Participant& participant, app::ShutdownSignal& shutdown, LogFile& log,
                   const ReplayOptions& options) {
  if (options.rate < 0) throw std::invalid_argument("--rate must be >= 0");
  ReplayStats stats;
  std::map<std::int64_t, std::unique_ptr<RawWriter>> writers;
  for (const auto& t : log.topics()) {
    if (t.samples == 0 || !topic_selected(t.info.name, options.include, options.exclude)) continue;
    const auto* cat = find_catalogue_topic(t.info.name);
    if (cat == nullptr || cat->info.type_name != t.info.type_name || cat->info.keyed != t.info.keyed) {
      spdlog::warn("skipping {}: type {} is not this build's type for that topic", t.info.name,
                   t.info.type_name);
      stats.skipped_topics.push_back(t.info.name);
      continue;
    }
    // The stored QoS, but keep-all on the writer so a fast replay does not
    // overwrite what a reader has not yet acknowledged.
    auto qos = qos_of(t.info);
    qos.depth = 0;
    writers.emplace(t.id, std::make_unique<RawWriter>(participant, t.info, qos));
  }
  if (writers.empty()) throw std::invalid_argument(log.path() + ": no recorded topic selected for replay");
  if (options.wait_for_readers > 0) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                               std::chrono::duration<double>(options.match_timeout_s));
    for (const auto& [id, w] : writers) {
      while (w->matched() < options.wait_for_readers && std::chrono::steady_clock::now() < deadline) {
        if (shutdown.wait_for(std::chrono::milliseconds(20))) return stats;
      }
      if (w->matched() < options.wait_for_readers) {
        const StoredTopic* t = nullptr;
        for (const auto& topic : log.topics()) t = topic.id == id ? &topic : t;
        throw std::runtime_error(fmt::format("{}: {} of {} readers matched within {} s (--wait-for-readers)",
                                             t ? t->info.name : std::string("a topic"), w->matched(),
                                             options.wait_for_readers, options.match_timeout_s));
      }
    }
  }
  shutdown.wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.start_delay_s)));

  std::vector<std::int64_t> ids;
  for (const auto& [id, w] : writers) ids.push_back(id);
  std::optional<std::int64_t> t0;
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<std::uint8_t> bytes;
  log.for_each_sample(ids, [&](const StoredSample& s) {
    if (shutdown.requested()) return false;
    if (!t0) t0 = s.log_time_ns;
    if (options.rate > 0) {
      const auto offset = std::chrono::nanoseconds(
          static_cast<std::int64_t>(static_cast<double>(s.log_time_ns - *t0) / options.rate));
      const auto until = wall0 + offset;
      while (std::chrono::steady_clock::now() < until) {
        if (shutdown.wait_for(until - std::chrono::steady_clock::now())) return false;
      }
    }
    bytes.assign(s.data, s.data + s.size);
    // A keep-all writer with a full history times out after its blocking
    // time; give reliable readers a few chances to acknowledge.
    bool ok = false;
    for (int attempt = 0; attempt < 50 && !ok && !shutdown.requested(); ++attempt) {
      ok = writers.at(s.topic_id)->write(bytes);
    }
    if (ok) {
      ++stats.published;
    } else {
      ++stats.refused;
    }
    return true;
  });
  const auto ack = eprosima::fastrtps::Duration_t(options.ack_timeout_s);
  for (auto& [id, w] : writers) w->native().wait_for_acknowledgments(ack);
  return stats;
}

}  // namespace fzm::logger
