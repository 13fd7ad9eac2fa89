#include "fzm/dds/qos.hpp"

#include <algorithm>

#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace fzm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

eprosima::fastrtps::Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto count = ms.count();
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(count / 1000),
                                        static_cast<std::uint32_t>((count % 1000) * 1'000'000));
}

template <class Q>
void apply_common(Q& q, const QosSpec& spec) {
  q.reliability().kind = spec.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      spec.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  if (spec.depth == 0) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  } else {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = spec.depth;
  }
  if (spec.deadline.count() > 0) q.deadline().period = to_duration(spec.deadline);
  if (spec.liveliness_lease.count() > 0) {
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = to_duration(spec.liveliness_lease);
    q.liveliness().announcement_period = to_duration(spec.liveliness_lease / 4);
  }
}

// Fast DDS's default ResourceLimits allow 10 instances (keys) per endpoint:
// an 11th robot's state, scan, goal, command or status is refused by the
// writer (write fails) or by the reader (REJECTED_BY_INSTANCES_LIMIT, which
// Fast DDS 2.9 marks irrelevant: acknowledged as if delivered, and dropped)
// and never stored (fzm-bench-fleet, 16 robots; a recording logger, whose
// readers are keep-all). Keys are robot and arm ids.
//  - keep-last (every catalogue topic): no limit on instances (0), and so
//    none on samples in all (Fast DDS 2.9 requires max_samples infinite when
//    max_instances is); the depth per key bounds the history.
//  - keep-all (the logger's readers, replay and the benches' publishers):
//    finite limits, kKeepAllMaxInstances keys of kKeepAllSamplesPerInstance
//    samples, max_samples their product (the consistency Fast DDS 2.9
//    checks for keyed types). Unlimited would leave a keep-all reader's
//    memory unbounded, and any caller that then sets a finite max_samples
//    (fzm-logger-pub's --history did) makes Fast DDS refuse the keyed
//    endpoint: "max_samples should be infinite when max_instances or
//    max_samples_per_instance are infinite" (docs/logger.md, "Keys").
//    Unkeyed: max_samples stays Fast DDS's 5000 (a deeper cache would only
//    let a reader fall further behind, and Fast DDS erases taken samples
//    from the front of a vector).
template <class Q>
void set_resource_limits(Q& q, const QosSpec& spec, Keyed keyed) {
  auto& limits = q.resource_limits();
  if (spec.depth != 0) {
    limits.max_instances = 0;
    limits.max_samples = 0;
  } else if (keyed == Keyed::kYes) {
    limits.max_instances = kKeepAllMaxInstances;
    limits.max_samples_per_instance = kKeepAllSamplesPerInstance;
    limits.max_samples = kKeepAllMaxSamplesKeyed;
  } else {
    limits.max_samples = kKeepAllMaxSamplesUnkeyed;
  }
}

}  // namespace

Keyed keyed_of(const fdds::TopicDescription& topic) {
  const auto* participant = topic.get_participant();
  if (participant == nullptr) return Keyed::kYes;
  const fdds::TypeSupport type = participant->find_type(topic.get_type_name());
  if (type.empty()) return Keyed::kYes;
  return type->m_isGetKeyDefined ? Keyed::kYes : Keyed::kNo;
}

fdds::DataWriterQos writer_qos(const QosSpec& spec, Keyed keyed) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(q, spec);
  set_resource_limits(q, spec, keyed);
  if (spec.reliable && !spec.transient_local && spec.depth > 0)
    q.history().depth = std::max(spec.depth, kWriterBacklog);
  // Data sharing stays off: with it on, plain types bypass the configured
  // transports, so an XML profile would no longer say how data travels.
  q.data_sharing().off();
  // Writers reuse their history buffers instead of allocating per sample.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // A lost sample of a reliable topic is repaired after the writer's next
  // heartbeat (the reader answers it with a NACK): Fast DDS's default period
  // of 3 s made every loss on a lossy link cost seconds. A writer sends
  // periodic heartbeats only while a reader has not acknowledged a sample,
  // so on a link without loss this costs nothing (docs/deploy.md, "Loss").
  if (spec.reliable) {
    q.reliable_writer_qos().times.heartbeatPeriod = to_duration(kHeartbeatPeriod);
    q.reliable_writer_qos().times.nackResponseDelay = to_duration(std::chrono::milliseconds(0));
  }
  return q;
}

fdds::DataReaderQos reader_qos(const QosSpec& spec, Keyed keyed) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(q, spec);
  set_resource_limits(q, spec, keyed);
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // Asks again for a lost sample as soon as a heartbeat shows the gap
  // (Fast DDS waits 5 ms by default), the other half of writer_qos()'s repair.
  if (spec.reliable) {
    q.reliable_reader_qos().times.heartbeatResponseDelay = to_duration(std::chrono::milliseconds(0));
  }
  return q;
}

fdds::TopicQos topic_qos(const QosSpec& spec) {
  fdds::TopicQos q = fdds::TOPIC_QOS_DEFAULT;
  apply_common(q, spec);
  return q;
}

}  // namespace fzm::dds
