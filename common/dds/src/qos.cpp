#include "fzm/dds/qos.hpp"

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
// writer and never reaches a reader (fzm-bench-fleet, 16 robots). Keys are
// robot and arm ids, as many as the fleet has: no limit on instances (0),
// and so none on samples in all (Fast DDS 2.9 requires max_samples
// infinite when max_instances is); max_samples_per_instance stays 400.
// Keep-last endpoints only (every catalogue topic): their history is
// bounded by the depth per key anyway. A keep-all one (depth 0: the
// logger's readers, the throughput publishers of the benches) keeps Fast
// DDS's limits, which bound its memory -- lifted, the logger's record test
// saw a keep-all writer's samples acknowledged too late (40 s).
template <class Q>
void lift_instance_limit(Q& q, const QosSpec& spec) {
  if (spec.depth == 0) return;
  q.resource_limits().max_instances = 0;
  q.resource_limits().max_samples = 0;
}

}  // namespace

fdds::DataWriterQos writer_qos(const QosSpec& spec) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(q, spec);
  lift_instance_limit(q, spec);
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

fdds::DataReaderQos reader_qos(const QosSpec& spec) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(q, spec);
  lift_instance_limit(q, spec);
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
