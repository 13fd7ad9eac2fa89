#pragma once
/// @file
/// QoS of the project's topics, named once, as plain data (no DDS): what a
/// topic promises. A topic's entry in fzm/contract/topics.hpp picks one of
/// these; fzm/dds/qos.hpp turns a spec into Fast DDS QoS for writers and
/// readers built from the catalogue.

#include <chrono>
#include <string>

namespace fzm::contract {

struct QosSpec {
  bool reliable = true;
  bool transient_local = false;                   // late joiners get the last samples
  int depth = 1;                                  // KEEP_LAST depth per instance; 0 = KEEP_ALL
  std::chrono::milliseconds deadline{0};          // 0 = none
  std::chrono::milliseconds liveliness_lease{0};  // 0 = infinite (AUTOMATIC kind)

  // One-line description for docs and `fzm topics`.
  std::string describe() const;
};

namespace qos {
// Sensor streams and state, once per step: the newest sample is what counts.
inline constexpr QosSpec kStream{true, false, 1, std::chrono::milliseconds{2000}, {}};
// Per-step status that another lockstep participant reads: a stream, but
// latched, so a reader that matched the writer late still gets the newest
// sample the lockstep manifest names (docs/sim.md, "Lockstep protocol").
inline constexpr QosSpec kStatus{true, true, 1, std::chrono::milliseconds{2000}, {}};
// Commands answering a step: reliable, newest wins, a silent sender is noticed.
inline constexpr QosSpec kCommand{true, false, 1, std::chrono::milliseconds{2000}, {}};
// Goals, targets, plans, maps, world: late joiners get the current value.
inline constexpr QosSpec kLatched{true, true, 1, {}, {}};
// Events that must not be lost, kept for late joiners.
inline constexpr QosSpec kEvent{true, true, 256, {}, {}};
// Requests from the user: kept so a service that starts later still sees them.
inline constexpr QosSpec kRequest{true, true, 4, {}, {}};
// Heartbeats: liveliness lease so a dead process is seen within a second.
inline constexpr QosSpec kHeartbeat{true, false, 1, std::chrono::milliseconds{1500},
                                    std::chrono::milliseconds{1000}};
// The latency harness: reliable, newest only, like the control loop.
inline constexpr QosSpec kBench{true, false, 1, {}, {}};
}  // namespace qos

}  // namespace fzm::contract
