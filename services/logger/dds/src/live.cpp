#include "fzm/logger/live.hpp"

#include <atomic>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "fzm/logger/contracts.hpp"
#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/format.hpp"
#include "fzm/logger/readback.hpp"

namespace fzm::logger {

namespace fdds = eprosima::fastdds::dds;

std::uint64_t live_echo(dds::Participant& participant, app::ShutdownSignal& shutdown,
                        const EchoOptions& options, std::ostream& out) {
  const auto* topic = find_catalogue_topic(options.topic);
  if (topic == nullptr) throw std::invalid_argument("no topic '" + options.topic + "' in the catalogue");
  const auto& info = topic->info;
  std::mutex mutex;  // guards out and printed: the callback runs on a middleware thread
  std::uint64_t printed = 0;
  std::atomic<bool> done{false};
  auto qos = recording_qos(info);  // reliable; transient-local topics give their current value
  RawReader reader(
      participant, info, qos, [&](std::vector<std::uint8_t>&& bytes, const dds::SampleMeta& meta) {
        std::lock_guard lock(mutex);
        if (done) return;
        const auto decoded = decode_cdr(contract_registry(), info.type_name, bytes.data(), bytes.size());
        Guid guid = meta.writer_guid;
        out << "--- # " << iso_time(meta.source_timestamp_ns) << " seq " << meta.sequence_number << " writer "
            << guid_text(guid) << "\n";
        if (decoded) {
          write_yaml(out, *decoded.value);
        } else {
          out << "# undecodable: " << decoded.error << "\n";
        }
        out.flush();
        if (++printed >= options.count && options.count > 0) done = true;
      });
  const auto start = std::chrono::steady_clock::now();
  while (!done && !shutdown.requested()) {
    if (options.timeout_s > 0 &&
        std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(options.timeout_s)) {
      break;
    }
    shutdown.wait_for(std::chrono::milliseconds(50));
  }
  std::lock_guard lock(mutex);
  done = true;
  return printed;
}

namespace {

struct GuidLess {
  bool operator()(const eprosima::fastrtps::rtps::GUID_t& a,
                  const eprosima::fastrtps::rtps::GUID_t& b) const {
    return a < b;
  }
};

// Discovery callbacks run on a middleware thread: everything under mutex.
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(eprosima::fastrtps::rtps::GuidPrefix_t self) : self_(self) {}

  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    update(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(), true,
           info.status == S::DISCOVERED_WRITER || info.status == S::CHANGED_QOS_WRITER);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
    update(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(), false,
           info.status == S::DISCOVERED_READER || info.status == S::CHANGED_QOS_READER);
  }

  struct Entry {
    std::string type;
    std::set<eprosima::fastrtps::rtps::GUID_t, GuidLess> writers, readers;
  };
  std::map<std::string, Entry> snapshot() {
    std::lock_guard lock(mutex_);
    return topics_;
  }

 private:
  void update(const eprosima::fastrtps::rtps::GUID_t& guid, const std::string& topic, const std::string& type,
              bool writer, bool present) {
    if (guid.guidPrefix == self_) return;
    std::lock_guard lock(mutex_);
    auto& e = topics_[topic];
    e.type = type;
    auto& set = writer ? e.writers : e.readers;
    if (present) {
      set.insert(guid);
    } else {
      set.erase(guid);
    }
  }

  eprosima::fastrtps::rtps::GuidPrefix_t self_;
  std::mutex mutex_;
  std::map<std::string, Entry> topics_;
};

}  // namespace

std::vector<DiscoveredTopic> discover_topics(dds::Participant& participant, app::ShutdownSignal& shutdown,
                                             std::chrono::milliseconds window) {
  DiscoveryListener listener(participant.native().guid().guidPrefix);
  // Mask none: discovery callbacks come regardless, and a participant
  // listener taking data_on_readers would starve the readers' own listeners.
  participant.native().set_listener(&listener, fdds::StatusMask::none());
  std::vector<std::unique_ptr<std::atomic<std::uint64_t>>> counts;
  std::vector<std::unique_ptr<RawReader>> readers;
  for (const auto& t : catalogue_topics()) {
    counts.push_back(std::make_unique<std::atomic<std::uint64_t>>(0));
    auto* counter = counts.back().get();
    dds::QosSpec qos = recording_qos(t.info);
    qos.reliable = false;  // matches any writer; a rate does not need every sample
    qos.transient_local = false;
    qos.depth = 1;
    readers.push_back(std::make_unique<RawReader>(
        participant, t.info, qos,
        [counter](std::vector<std::uint8_t>&&, const dds::SampleMeta&) { ++*counter; }));
  }
  const auto start = std::chrono::steady_clock::now();
  shutdown.wait_for(window);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  readers.clear();
  const auto seen = listener.snapshot();
  participant.native().set_listener(nullptr);

  std::vector<DiscoveredTopic> out;
  for (const auto& [name, e] : seen) {
    if (e.writers.empty() && e.readers.empty()) continue;
    DiscoveredTopic d;
    d.name = name;
    d.type_name = e.type;
    d.writers = e.writers.size();
    d.readers = e.readers.size();
    const auto& cat = catalogue_topics();
    for (std::size_t i = 0; i < cat.size(); ++i) {
      if (cat[i].info.name == name) {
        d.in_catalogue = true;
        d.samples = counts[i]->load();
        d.rate_hz = secs > 0 ? static_cast<double>(d.samples) / secs : 0;
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

void write_topics(const std::vector<DiscoveredTopic>& topics, std::ostream& out) {
  std::size_t w = 5, tw = 4;
  for (const auto& t : topics) {
    w = std::max(w, t.name.size());
    tw = std::max(tw, t.type_name.size());
  }
  char line[1024];
  std::snprintf(line, sizeof line, "%-*s  %-*s  %7s  %7s  %10s\n", static_cast<int>(w), "topic",
                static_cast<int>(tw), "type", "writers", "readers", "rate (Hz)");
  out << line;
  for (const auto& t : topics) {
    char rate[32];
    if (t.in_catalogue) {
      std::snprintf(rate, sizeof rate, "%.1f", t.rate_hz);
    } else {
      std::snprintf(rate, sizeof rate, "-");
    }
    std::snprintf(line, sizeof line, "%-*s  %-*s  %7zu  %7zu  %10s\n", static_cast<int>(w), t.name.c_str(),
                  static_cast<int>(tw), t.type_name.c_str(), t.writers, t.readers, rate);
    out << line;
  }
}

}  // namespace fzm::logger
