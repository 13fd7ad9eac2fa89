#pragma once
// DDS edge of the logger: the catalogue as stored topic/type records, and
// readers/writers that move serialized CDR through RawPubSubType.

#include <functional>
#include <memory>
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

// A reader handing each sample's serialized bytes to a callback (on a
// middleware thread).
class RawReader : public dds::ReaderBase {
 public:
  using Callback = std::function<void(std::vector<std::uint8_t>&& bytes, const dds::SampleMeta& meta)>;
  // Everything taken in one go (one listener call), for the recorder.
  using BatchCallback =
      std::function<void(std::vector<std::pair<std::vector<std::uint8_t>, dds::SampleMeta>>& batch)>;
  RawReader(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos, Callback callback,
            dds::EndpointOptions options = {});
  RawReader(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos,
            BatchCallback batch_callback, dds::EndpointOptions options = {});
  ~RawReader() override;

 protected:
  void on_data(eprosima::fastdds::dds::DataReader& reader) override;

 private:
  RawReader(dds::Participant& participant, TopicHandle handle, const dds::QosSpec& qos, Callback callback,
            BatchCallback batch_callback, dds::EndpointOptions options);
  TopicHandle handle_;
  Callback callback_;
  BatchCallback batch_callback_;
  std::vector<std::pair<std::vector<std::uint8_t>, dds::SampleMeta>> batch_;  // listener thread only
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
