#include "fzm/logger/endpoints.hpp"

#include <fastdds/dds/core/LoanableSequence.hpp>

#include <algorithm>
#include <iterator>
#include <set>

#include "fzm/dds/topics.hpp"
#include "fzm/logger/contracts.hpp"

namespace fzm::logger {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

TopicInfo topic_info(const dds::TopicSpec& spec) {
  TopicInfo t;
  t.name = std::string(spec.name);
  t.type_name = std::string(spec.type_name);
  t.idl_file = std::string(spec.idl_file);
  t.keyed = spec.keyed;
  t.qos = spec.qos.describe();
  t.reliable = spec.qos.reliable;
  t.transient_local = spec.qos.transient_local;
  t.depth = spec.qos.depth;
  t.deadline_ms = spec.qos.deadline.count();
  t.liveliness_lease_ms = spec.qos.liveliness_lease.count();
  return t;
}

dds::QosSpec qos_of(const TopicInfo& info) {
  dds::QosSpec q;
  q.reliable = info.reliable;
  q.transient_local = info.transient_local;
  q.depth = info.depth;
  q.deadline = std::chrono::milliseconds(info.deadline_ms);
  q.liveliness_lease = std::chrono::milliseconds(info.liveliness_lease_ms);
  return q;
}

dds::QosSpec recording_qos(const TopicInfo& info) {
  dds::QosSpec q = qos_of(info);
  q.reliable = true;
  q.depth = 0;
  q.deadline = std::chrono::milliseconds(0);
  q.liveliness_lease = std::chrono::milliseconds(0);
  return q;
}

const std::vector<CatalogueTopic>& catalogue_topics() {
  static const std::vector<CatalogueTopic> topics = [] {
    std::vector<CatalogueTopic> out;
    dds::topics::for_each_topic([&](const auto& topic) {
      using PubSub = typename std::decay_t<decltype(topic)>::PubSubType;
      out.push_back({topic_info(topic.spec), [] { return std::make_unique<PubSub>(); }});
    });
    return out;
  }();
  return topics;
}

const CatalogueTopic* find_catalogue_topic(std::string_view name) {
  for (const auto& t : catalogue_topics()) {
    if (t.info.name == name) return &t;
  }
  return nullptr;
}

std::vector<TypeInfo> types_for(const std::vector<TopicInfo>& topics) {
  std::vector<TypeInfo> out;
  std::set<std::string> seen;
  for (const auto& t : topics) {
    if (!seen.insert(t.type_name).second) continue;
    out.push_back({t.type_name, t.idl_file, self_contained_idl(contract_files(), t.idl_file)});
  }
  return out;
}

namespace {

std::unique_ptr<fdds::TopicDataType> make_type(const TopicInfo& info) {
  for (const auto& t : catalogue_topics()) {
    if (t.info.type_name == info.type_name) return t.make_type();
  }
  throw dds::DdsError("type " + info.type_name + " of " + info.name + " is not a project type");
}

}  // namespace

TopicHandle raw_topic(dds::Participant& participant, const TopicInfo& info) {
  dds::TopicSpec spec{info.name, info.type_name, info.idl_file, info.keyed, qos_of(info), {}, {}, {}};
  TopicHandle h;
  fdds::TypeSupport registered = participant.native().find_type(info.type_name);
  if (registered.empty()) {
    fdds::TypeSupport raw(new RawPubSubType(make_type(info)));
    h.topic = &participant.topic(spec, raw);
    h.type = participant.native().find_type(info.type_name).get();
    h.raw = true;
  } else {
    h.topic = &participant.topic(spec, registered);
    h.type = registered.get();
    h.raw = dynamic_cast<RawPubSubType*>(registered.get()) != nullptr;
  }
  return h;
}

RawReader::RawReader(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos,
                     Callback callback, dds::EndpointOptions options)
    : RawReader(participant, raw_topic(participant, info), qos, std::move(callback), {}, std::move(options)) {
}

RawReader::RawReader(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos,
                     Drain drain, dds::EndpointOptions options)
    : RawReader(participant, raw_topic(participant, info), qos, {}, std::move(drain), [&] {
        options.max_samples_per_read = kDrainTake;
        if (!options.heartbeat_response_delay) options.heartbeat_response_delay = kDrainAckDelay;
        return std::move(options);
      }()) {}

RawReader::RawReader(dds::Participant& participant, TopicHandle handle, const dds::QosSpec& qos,
                     Callback callback, Drain drain, dds::EndpointOptions options)
    : ReaderBase(participant, *handle.topic, qos, options),
      handle_(handle),
      callback_(std::move(callback)),
      drain_(std::move(drain)) {
  start(qos, options);
}

RawReader::~RawReader() {
  stop();
}

void RawReader::on_data(fdds::DataReader& reader) {
  if (drain_.notify) {
    drain_.notify();
    return;
  }
  fdds::SampleInfo info;
  if (handle_.raw) {
    RawSample sample;
    while (reader.take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) callback_(std::move(sample.bytes), meta_of(info));
      sample.bytes = {};
    }
    return;
  }
  // The process uses the generated type on this topic too: re-serialize.
  void* sample = handle_.type->createData();
  while (reader.take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (auto bytes = serialize(sample)) callback_(std::move(*bytes), meta_of(info));
  }
  handle_.type->deleteData(sample);
}

std::optional<std::vector<std::uint8_t>> RawReader::serialize(void* sample) const {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(handle_.type->getSerializedSizeProvider(sample)() +
                                                        8);
  if (!handle_.type->serialize(sample, &payload)) return std::nullopt;
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

std::size_t RawReader::drain(std::uint32_t topic, std::vector<Sample>& out) {
  const auto before = out.size();
  auto add = [&](std::vector<std::uint8_t>&& bytes, const fdds::SampleInfo& info) {
    const auto meta = meta_of(info);
    Sample& s = out.emplace_back();
    s.topic = topic;
    s.log_time_ns = meta.reception_timestamp_ns > 0 ? meta.reception_timestamp_ns : now_ns();
    s.source_time_ns = meta.source_timestamp_ns;
    s.writer_guid = meta.writer_guid;
    s.sequence_number = meta.sequence_number;
    s.data = std::move(bytes);
  };
  auto& reader = native();
  if (handle_.raw) {
    // Loans: the middleware's own deserialized samples, many per take.
    fdds::LoanableSequence<RawSample> data;
    fdds::SampleInfoSeq infos;
    while (reader.take(data, infos, kDrainTake) == ReturnCode_t::RETCODE_OK) {
      for (fdds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
        if (infos[i].valid_data) add(std::vector<std::uint8_t>(data[i].bytes), infos[i]);
      }
      reader.return_loan(data, infos);
    }
    finish_drained(out, before);
    return out.size() - before;
  }
  fdds::SampleInfo info;
  void* sample = handle_.type->createData();
  while (reader.take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (auto bytes = serialize(sample)) add(std::move(*bytes), info);
  }
  handle_.type->deleteData(sample);
  finish_drained(out, before);
  return out.size() - before;
}

void RawReader::finish_drained(std::vector<Sample>& out, std::size_t before) {
  const auto first = out.begin() + static_cast<std::ptrdiff_t>(before);
  if (handle_.type->m_isGetKeyDefined && out.size() - before > 1) {
    // A take of a keyed topic returns its samples instance by instance
    // (Fast DDS walks the keys), not in the order they arrived: a writer of
    // several robots' samples would be stored robot by robot, its sequence
    // numbers out of order. Back to arrival order, never reordering a
    // writer's own samples: each writer's in sequence order with its time
    // the latest arrival so far, then all by that time (stable).
    std::stable_sort(first, out.end(), [](const Sample& a, const Sample& b) {
      return a.writer_guid != b.writer_guid ? a.writer_guid < b.writer_guid
                                            : a.sequence_number < b.sequence_number;
    });
    for (auto it = std::next(first); it != out.end(); ++it) {
      const auto prev = std::prev(it);
      if (prev->writer_guid == it->writer_guid)
        it->log_time_ns = std::max(it->log_time_ns, prev->log_time_ns);
    }
    std::stable_sort(first, out.end(),
                     [](const Sample& a, const Sample& b) { return a.log_time_ns < b.log_time_ns; });
  }
  for (auto it = first; it != out.end(); ++it) {
    last_log_time_ns_ = std::max(last_log_time_ns_, it->log_time_ns);
    it->log_time_ns = last_log_time_ns_;
  }
}

RawWriter::RawWriter(dds::Participant& participant, const TopicInfo& info, const dds::QosSpec& qos,
                     dds::EndpointOptions options)
    : RawWriter(participant, raw_topic(participant, info), qos, std::move(options)) {}

RawWriter::RawWriter(dds::Participant& participant, TopicHandle handle, const dds::QosSpec& qos,
                     dds::EndpointOptions options)
    : WriterBase(participant, *handle.topic, qos, options), handle_(handle) {
  if (!handle_.raw) {
    throw dds::DdsError("cannot write raw samples on " + handle.topic->get_name() +
                        ": this process uses the generated type there");
  }
}

bool RawWriter::write(const std::vector<std::uint8_t>& bytes) {
  sample_.bytes = bytes;
  return write_erased(&sample_);
}

}  // namespace fzm::logger
