#pragma once
// QoS of the project's topics in Fast DDS terms: the contract's QosSpec
// (fzm/contract/qos.hpp, what a topic promises) turned into writer, reader
// and topic QoS for the endpoints built from the catalogue.

#include <chrono>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include "fzm/contract/qos.hpp"

namespace fzm::dds {

// The specs are plain data in the contract (fzm/contract/qos.hpp); named here
// too so DDS code keeps writing dds::QosSpec and dds::qos::kStream.
using contract::QosSpec;
namespace qos = contract::qos;

// How often a reliable writer with a sample some reader has not yet
// acknowledged announces what it has (an RTPS HEARTBEAT), so that the reader
// asks again for what it lost. Fast DDS's default is 3 s, with which one lost
// packet stalled a lockstep run across hosts for seconds; 2 ms keeps a run
// with 5 % loss at two thirds of its lossless rate (docs/deploy.md, "Loss").
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{2};

eprosima::fastdds::dds::DataWriterQos writer_qos(const QosSpec& spec);
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosSpec& spec);
eprosima::fastdds::dds::TopicQos topic_qos(const QosSpec& spec);

}  // namespace fzm::dds
