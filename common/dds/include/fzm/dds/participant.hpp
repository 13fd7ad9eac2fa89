#pragma once
// The project's one DDS participant factory, and typed writers and readers
// that apply the catalogue's QoS.
//
//   fzm::dds::Participant participant({.name = "fzm-nav"});
//   fzm::dds::Writer<fzm::msg::DriveCommand> cmd(participant, fzm::dds::topics::kDriveCommand);
//   fzm::dds::Reader<fzm::msg::RangeScan> scans(participant, fzm::dds::topics::kRangeScan,
//       [](const fzm::msg::RangeScan& s, const fzm::dds::SampleMeta&) { ... });
//
// Default transport: shared memory plus UDPv4 bound to 127.0.0.1, builtin
// transports off, set in code, so nothing leaves the host whatever the
// environment says. A deployment can name a Fast DDS XML profile instead.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "fzm/dds/domain.hpp"
#include "fzm/dds/endpoint_graph.hpp"
#include "fzm/dds/events.hpp"
#include "fzm/dds/topics.hpp"

namespace fzm::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  std::optional<int> domain_id;  // default: $FZM_DOMAIN, else 0
  std::string name = "fzm";
  // Empty: the built-in loopback transport. Otherwise a Fast DDS XML file and
  // (optionally) the participant profile in it to use instead (default: its
  // is_default_profile one, else its first); ${VAR} and ${VAR:-default} in
  // the file are taken from the environment (fzm/dds/profile.hpp).
  std::string profile_file;
  std::string profile_name;
  // Set: every participant and endpoint discovered on the domain is kept
  // there (fzm/dds/discovery.hpp), from before the first announcement.
  EndpointGraph* discovery = nullptr;
};

// Owns a DomainParticipant with one publisher and one subscriber. Not
// copyable or movable: writers and readers hold references to it.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }
  // True when the participant uses the built-in loopback transport (no
  // profile file): 127.0.0.1 and shared memory only, so every peer it can
  // hear runs on this host. A profile file may reach other hosts, over links
  // that lose packets.
  bool loopback_only() const noexcept { return loopback_only_; }
  eprosima::fastdds::dds::DomainParticipant& native() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }

  // Deletes a writer of publisher(), its history emptied first: deleting a
  // Fast DDS 2.9 writer with samples a reader has not acknowledged can hang
  // for ever (participant.cpp says how). Writer<T> deletes its own this way;
  // a tool that makes a raw DataWriter deletes it here.
  void delete_writer(eprosima::fastdds::dds::DataWriter* writer);

  // The topic for `spec`, created on first use; registers the type support.
  eprosima::fastdds::dds::Topic& topic(const TopicSpec& spec, eprosima::fastdds::dds::TypeSupport type);

  template <class T>
  eprosima::fastdds::dds::Topic& topic(const Topic<T>& t) {
    return topic(t.spec, eprosima::fastdds::dds::TypeSupport(new typename Topic<T>::PubSubType()));
  }

 private:
  int domain_id_ = 0;
  std::string name_;
  bool loopback_only_ = true;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> discovery_;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
};

// Options for one writer or reader; defaults come from the topic's QoS.
struct EndpointOptions {
  std::optional<std::chrono::milliseconds> deadline;  // override (readers may only loosen)
  std::optional<int> depth;                           // override history depth; 0 = KEEP_ALL
  std::optional<bool> transient_local;                // override durability (readers: only to volatile)
  // Readers: how many samples one take() may return at most (Fast DDS's
  // default is 32); a reader drained in bulk wants many.
  std::optional<std::int32_t> max_samples_per_read;
  // Reliable readers: how long to wait before answering a writer's
  // heartbeat (the project's default is 0, qos.cpp: a loss is repaired at
  // once). A reader drained in bulk from writers that outrun it wants its
  // acknowledgements gathered: answering every heartbeat at once cost the
  // logger two thirds of its throughput (docs/logger.md, "Benchmark").
  std::optional<std::chrono::milliseconds> heartbeat_response_delay;
  EventHooks hooks;
};

// Erased writer: owns one DataWriter and counts its events.
class WriterBase {
 public:
  WriterBase(Participant& participant, eprosima::fastdds::dds::Topic& topic, const QosSpec& qos,
             const EndpointOptions& options);
  virtual ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  std::size_t matched() const { return events_.matched.load(); }
  bool wait_for_matched(std::size_t count, std::chrono::milliseconds timeout) const;
  const WriterEvents& events() const { return events_; }
  eprosima::fastdds::dds::DataWriter& native() { return *writer_; }

 protected:
  bool write_erased(void* sample);

 private:
  class Listener;
  Participant& participant_;
  WriterEvents events_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

template <class T>
class Writer : public WriterBase {
 public:
  Writer(Participant& participant, const Topic<T>& topic, const EndpointOptions& options = {})
      : WriterBase(participant, participant.topic(topic), topic.spec.qos, options) {}

  // False when the middleware refused the sample (logged by the caller).
  bool write(const T& sample) { return write_erased(const_cast<T*>(&sample)); }
};

// What a reader knows about a sample besides its data.
struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;
  std::int64_t reception_timestamp_ns = 0;
  std::array<std::uint8_t, 16> writer_guid{};
  std::uint64_t sequence_number = 0;
};

// Erased reader: owns one DataReader, counts its events and hands valid
// samples to a typed callback on the middleware's listener thread.
class ReaderBase {
 public:
  ReaderBase(Participant& participant, eprosima::fastdds::dds::Topic& topic, const QosSpec& qos,
             const EndpointOptions& options);
  virtual ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  std::size_t matched() const { return events_.matched.load(); }
  bool wait_for_matched(std::size_t count, std::chrono::milliseconds timeout) const;
  const ReaderEvents& events() const { return events_; }
  eprosima::fastdds::dds::DataReader& native() { return *reader_; }

 protected:
  // Called by the listener for each valid sample, after the reader exists.
  virtual void on_data(eprosima::fastdds::dds::DataReader& reader) = 0;
  void start(const QosSpec& qos, const EndpointOptions& options);
  static SampleMeta meta_of(const eprosima::fastdds::dds::SampleInfo& info);
  void stop();

 private:
  class Listener;
  Participant& participant_;
  eprosima::fastdds::dds::Topic& topic_;
  ReaderEvents events_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

template <class T>
class Reader : public ReaderBase {
 public:
  using Callback = std::function<void(const T&, const SampleMeta&)>;

  // With a callback, samples are delivered as they arrive (on a middleware
  // thread: the callback must guard what it shares). Without one, call take().
  Reader(Participant& participant, const Topic<T>& topic, Callback callback = {},
         const EndpointOptions& options = {})
      : ReaderBase(participant, participant.topic(topic), topic.spec.qos, options),
        callback_(std::move(callback)) {
    start(topic.spec.qos, options);
  }
  ~Reader() override { stop(); }

  // Takes every sample waiting (only meaningful without a callback).
  std::vector<T> take() {
    std::vector<T> out;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (native().take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out.push_back(sample);
    }
    return out;
  }

 protected:
  void on_data(eprosima::fastdds::dds::DataReader& reader) override {
    if (!callback_) return;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader.take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) callback_(sample, meta_of(info));
    }
  }

 private:
  Callback callback_;
};

}  // namespace fzm::dds
