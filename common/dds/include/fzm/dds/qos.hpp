#pragma once
// QoS of the project's topics in Fast DDS terms: the contract's QosSpec
// (fzm/contract/qos.hpp, what a topic promises) turned into writer, reader
// and topic QoS for the endpoints built from the catalogue.

#include <chrono>
#include <cstdint>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>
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

// The history a reliable, volatile keep-last writer keeps, at least: a
// catalogue stream (state, scan, commands, heartbeats) promises readers the
// newest sample (keep-last 1), and a reader's own depth keeps that promise,
// but a writer that kept only its newest sample could not repair a loss: a
// recorder or bridge that fell a few steps behind on a loaded machine (its
// shared-memory port flooded while its receive thread waited for the CPU)
// had holes no NACK could fill -- the Foxglove bridge missed steps 316 and
// 325-333 of a 362-step run under ctest -j2, and recordings were retaken
// (docs/logger.md, "What it does not cover"). Sent samples are kept, not
// re-sent to readers that acknowledged them, so a reader that keeps up
// costs nothing more; transient-local writers keep their depth (a late
// joiner gets the newest value, not a backlog).
inline constexpr std::int32_t kWriterBacklog = 32;

// Resource limits of a keep-all endpoint (depth 0) of a keyed type: up to
// kKeepAllMaxInstances keys (robot and arm ids; the largest fleet the
// project runs is 64 robots), Fast DDS's default of 400 samples held per key
// (kKeepAllSamplesPerInstance), and max_samples their product -- Fast DDS
// 2.9 refuses to create a keyed endpoint whose max_samples is below
// max_instances x max_samples_per_instance, or finite while either is
// unlimited. These are bounds, not preallocations (allocated_samples stays
// 100). A keep-all endpoint of a type without a key keeps Fast DDS's
// max_samples of 5000 (its whole history; instances do not apply), and a
// keep-last one has no limit on keys or samples (depth per key bounds it).
inline constexpr std::int32_t kKeepAllMaxInstances = 256;
inline constexpr std::int32_t kKeepAllSamplesPerInstance = 400;
inline constexpr std::int32_t kKeepAllMaxSamplesKeyed = kKeepAllMaxInstances * kKeepAllSamplesPerInstance;
inline constexpr std::int32_t kKeepAllMaxSamplesUnkeyed = 5000;

// Whether a topic's type has a key (only keep-all limits depend on it).
enum class Keyed : bool { kNo = false, kYes = true };
// The key-ness of the type registered for `topic` in its participant
// (kYes when the type is not found: the limits that are consistent for both).
Keyed keyed_of(const eprosima::fastdds::dds::TopicDescription& topic);

eprosima::fastdds::dds::DataWriterQos writer_qos(const QosSpec& spec, Keyed keyed = Keyed::kYes);
eprosima::fastdds::dds::DataReaderQos reader_qos(const QosSpec& spec, Keyed keyed = Keyed::kYes);
eprosima::fastdds::dds::TopicQos topic_qos(const QosSpec& spec);

}  // namespace fzm::dds
