#pragma once
// Fills an EndpointGraph from Fast DDS's discovery callbacks. The factory
// installs it when ParticipantOptions::discovery is set, so that nothing
// discovered before the first callback is missed, and on every secured
// participant, to say when a peer's lease ran out (see warn_on_drop):
//
//   fzm::dds::EndpointGraph graph;
//   fzm::dds::Participant p({.name = "fzm status", .discovery = &graph});
//   ... wait ...
//   fzm::dds::print_endpoints(std::cout, graph.snapshot());

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "fzm/dds/endpoint_graph.hpp"

namespace fzm::dds {

class DiscoveryListener : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // graph: filled when not null. warn_on_drop: log a warning when a peer is
  // dropped because its lease ran out. Under DDS Security that matters:
  // Fast DDS (2.9, and upstream's SecurityManager still) never authenticates
  // again a peer that is still running, so the two stay unmatched until one
  // restarts (docs/deploy.md, "Leases under DDS Security").
  DiscoveryListener(EndpointGraph* graph, bool warn_on_drop) : graph_(graph), warn_on_drop_(warn_on_drop) {}
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  EndpointGraph* graph_;
  bool warn_on_drop_;
};

// The name of a QoS policy id, as DDS status callbacks report it
// ("DEADLINE"), for the project's own incompatible-QoS warnings.
const char* qos_policy_name(eprosima::fastdds::dds::QosPolicyId_t id);

// The property every participant of the project announces its process id
// under, so tools can tell which process a participant is.
inline constexpr const char* kPidProperty = "fzm.pid";

}  // namespace fzm::dds
