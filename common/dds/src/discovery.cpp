#include "fzm/dds/discovery.hpp"

#include <algorithm>
#include <charconv>

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <spdlog/spdlog.h>

namespace fzm::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

Guid guid_of(const rtps::GUID_t& g) {
  Guid out{};
  std::copy_n(g.guidPrefix.value, 12, out.begin());
  std::copy_n(g.entityId.value, 4, out.begin() + 12);
  return out;
}

GuidPrefix prefix_of(const rtps::GuidPrefix_t& p) {
  GuidPrefix out{};
  std::copy_n(p.value, 12, out.begin());
  return out;
}

std::optional<std::chrono::nanoseconds> duration_of(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return std::chrono::seconds(d.seconds) + std::chrono::nanoseconds(d.nanosec);
}

// The policies a reader's and a writer's announced QoS share.
template <class Qos>
AnnouncedQos announced(const Qos& q) {
  AnnouncedQos a;
  a.reliable = q.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  a.durability = static_cast<int>(q.m_durability.kind);
  a.deadline = duration_of(q.m_deadline.period);
  a.liveliness = static_cast<int>(q.m_liveliness.kind);
  a.liveliness_lease = duration_of(q.m_liveliness.lease_duration);
  a.exclusive_ownership = q.m_ownership.kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
  for (const auto r : q.representation.m_value) a.representations.push_back(static_cast<Representation>(r));
  return a;
}

template <class ProxyData>
Endpoint endpoint_of(const ProxyData& data, EndpointKind kind) {
  return Endpoint{guid_of(data.guid()), kind, data.topicName().to_string(), data.typeName().to_string(),
                  announced(data.m_qos)};
}

}  // namespace

void DiscoveryListener::on_participant_discovery(fdds::DomainParticipant* /*participant*/,
                                                 rtps::ParticipantDiscoveryInfo&& info) {
  if (warn_on_drop_ && info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    spdlog::warn(
        "dds: lost participant '{}': its lease ran out. Secured, Fast DDS does not authenticate it again "
        "while it "
        "runs: if it is alive, the two stay unmatched until one of them restarts (docs/deploy.md, \"Leases "
        "under "
        "DDS Security\")",
        info.info.m_participantName.to_string());
  }
  if (graph_ == nullptr) return;
  const auto prefix = prefix_of(info.info.m_guid.guidPrefix);
  switch (info.status) {
    case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT: {
      ParticipantInfo p{prefix, info.info.m_participantName.to_string(), std::nullopt};
      if (p.name.empty()) p.name = to_string(prefix);
      for (auto it = info.info.m_properties.begin(); it != info.info.m_properties.end(); ++it) {
        if (it->first() != kPidProperty) continue;
        const std::string value = it->second();
        int pid = 0;
        if (std::from_chars(value.data(), value.data() + value.size(), pid).ec == std::errc{}) p.pid = pid;
      }
      graph_->participant_seen(p);
      break;
    }
    default:  // removed or dropped (its lease ran out)
      graph_->participant_gone(prefix);
  }
}

void DiscoveryListener::on_subscriber_discovery(fdds::DomainParticipant* /*participant*/,
                                                rtps::ReaderDiscoveryInfo&& info) {
  if (graph_ == nullptr) return;
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    graph_->endpoint_gone(guid_of(info.info.guid()));
  } else {
    graph_->endpoint_seen(endpoint_of(info.info, EndpointKind::kReader));
  }
}

void DiscoveryListener::on_publisher_discovery(fdds::DomainParticipant* /*participant*/,
                                               rtps::WriterDiscoveryInfo&& info) {
  if (graph_ == nullptr) return;
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    graph_->endpoint_gone(guid_of(info.info.guid()));
  } else {
    graph_->endpoint_seen(endpoint_of(info.info, EndpointKind::kWriter));
  }
}

const char* qos_policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case fdds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID:
      return "TYPE_CONSISTENCY_ENFORCEMENT";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID:
      return "DISABLE_POSITIVE_ACKS";
    default:
      return "another policy";
  }
}

}  // namespace fzm::dds
