#pragma once
// DDS edge of the logger: the catalogue as stored topic/type records, and
// readers/writers that move serialized CDR through RawPubSubType.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fzm/dds/participant.hpp"
#include "fzm/logger/raw_type.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {

// One topic of the catalogue with what it takes to build its type support.
struct CatalogueTopic {
  TopicInfo info;
  std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>()> make_type;  // the generated one
};

// Every topic of fzm::dds::topics::for_each_topic, in catalogue order.
const std::vector<CatalogueTopic>& catalogue_topics();
// The catalogue entry for a topic name, or nullptr.
const CatalogueTopic* find_catalogue_topic(std::string_view name);
// One record per distinct type of `topics`, with its self-contained IDL.
std::vector<TypeInfo> types_for(const std::vector<TopicInfo>& topics);

TopicInfo topic_info(const dds::TopicSpec& spec);
dds::QosSpec qos_of(const TopicInfo& info);

// The participant's topic for `info` with raw type support, or, when the
// process already registered the generated type under that name (fzm-logger
// publishes its own heartbeat), that one; `raw` tells which.
struct TopicHandle {
  eprosima::fastdds::dds::Topic* topic = nullptr;
  eprosima::fastdds::dds::TopicDataType* type = nullptr;
  bool raw = true;
};
TopicHandle raw_topic(dds::Participant& participant, const TopicInfo& info);

// A reader of serialized bytes, in one of two modes:
// - callback: each sample is handed to `callback` on a middleware thread;
// - drain (the recorder): the middleware thread only calls `notify`, and the
//   owner takes everything waiting with drain() from its own thread, in
//   bulk. Taking per sample on the receive thread costs Fast DDS a history
//   access (with a gettid syscall) per sample; in bulk that is paid once per
//   take, and the receive thread is left to receive.
class RawReader : public dds::ReaderBase {
 public:
  using Callback = std::function<void(std::vector<std::uint8_t>&& bytes, const dds::SampleMeta& meta)>;
  struct Drain {
    std::function<void()> notify;  // must be cheap and not throw
  };
  RawReader(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos, Callback callback,
            dds::EndpointOptions options = {});
  RawReader(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos, Drain drain,
            dds::EndpointOptions options = {});
  ~RawReader() override;

  // Drain mode: appends every sample waiting to `out` (topic index `topic`);
  // returns how many. Log time = the sample's reception stamp, kept from
  // going backwards (a retransmitted sample is received after later ones
  // but delivered in order), so it is monotone per reader. Samples are in
  // arrival order, each writer's in sequence order (also with many keys).
  std::size_t drain(std::uint32_t topic, std::vector<Sample>& out);

  // Samples one take may return in drain mode.
  static constexpr std::int32_t kDrainTake = 4096;
  // How long a drained reader gathers writers' heartbeats before it
  // acknowledges them. The project's readers answer at once (a loss is
  // repaired quickest); for a recorder of writers that outrun it that cost
  // two thirds of its throughput (fzm-bench-logger, docs/logger.md
  // "Benchmark"): 20 ms gave 3-5x the rate of 0, 50 ms no more than 20.
  static constexpr std::chrono::milliseconds kDrainAckDelay{20};

 protected:
  void on_data(eprosima::fastdds::dds::DataReader& reader) override;

 private:
  RawReader(dds::Participant& participant, TopicHandle handle, const dds::QosSpec& qos, Callback callback,
            Drain drain, dds::EndpointOptions options);
  // Drain mode: orders the samples appended from `before` on by arrival
  // (a keyed topic's take returns them by key) and keeps their log time
  // from going backwards.
  void finish_drained(std::vector<Sample>& out, std::size_t before);
  // A sample of the generated type as serialized CDR (nullopt if it fails).
  std::optional<std::vector<std::uint8_t>> serialize(void* sample) const;
  TopicHandle handle_;
  Callback callback_;
  Drain drain_;
  std::int64_t last_log_time_ns_ = 0;  // drain thread only
};

// The QoS the logger's readers ask for: reliable, keep-all, the topic's
// durability, and nothing a writer could fail to offer (no deadline, no
// liveliness lease).
dds::QosSpec recording_qos(const TopicInfo& info);

class RawWriter : public dds::WriterBase {
 public:
  RawWriter(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos,
            dds::EndpointOptions options = {});
  // False when the middleware refused the sample.
  bool write(const std::vector<std::uint8_t>& bytes);

 private:
  RawWriter(dds::Participant& participant, TopicHandle handle, const dds::QosSpec& qos,
            dds::EndpointOptions options);
  TopicHandle handle_;
  RawSample sample_;
};

}  // namespace fzm::logger
