#pragma once
// Choosing a participant id whose shared-memory ports no dead process left
// behind.
//
// Fast DDS 2.9's shared-memory transport names a participant's unicast ports
// after its participant id, and a participant created with the automatic id
// takes the first free one. After a SIGKILL or a crash, the dead process's
// port is free again but its segment is still in /dev/shm ("zombie": the
// listener's `_el` lock file is there, unlocked). A new participant on that
// id removes the zombie segment and creates a fresh one, but 2.9 does not
// mark the old segment as broken (eProsima/Fast-DDS PR #4728 fixed that in
// later releases), so every live peer that had the old port open keeps
// pushing into the removed segment: the restarted process hears nothing over
// shared memory, forever. Its peers' health check catches this only when the
// dead listener happened to be waiting at the time of the kill, so the loss is
// intermittent (issue 15: a restarted fzm-planner that never heard its
// request again, in CI only).
//
// The factory therefore never reuses such a port: it picks the lowest id whose
// two unicast ports (metatraffic and user data) have no listener lock file.
// A listener that closed cleanly removed its lock file, and a new listener
// reopens the very segment its peers still write into, so ids are reused
// after clean exits; only a dead listener's ports are skipped, until
// `fastdds shm clean` (safe only with no Fast DDS process running;
// deploy/test.sh runs it first).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace fzm::dds {

// The well-known port arithmetic of the RTPS specification (§9.6.1.1), with
// Fast DDS's defaults; a profile may change them.
struct PortParameters {
  std::uint32_t port_base = 7400;
  std::uint32_t domain_id_gain = 250;
  std::uint32_t participant_id_gain = 2;
  std::uint32_t metatraffic_unicast_offset = 10;  // d1
  std::uint32_t user_unicast_offset = 11;         // d3
};

// The unicast port numbers (metatraffic, user data) of `participant_id`.
std::uint32_t metatraffic_unicast_port(const PortParameters& p, std::uint32_t domain_id,
                                       std::uint32_t participant_id);
std::uint32_t user_unicast_port(const PortParameters& p, std::uint32_t domain_id,
                                std::uint32_t participant_id);

// The highest participant id whose ports stay inside the domain's block of
// `domain_id_gain` ports (119 with the defaults).
std::uint32_t max_participant_id(const PortParameters& p);

// The lowest participant id in [0, max_participant_id] none of whose unicast
// ports has a listener's lock file "<segment_prefix>_port<N>_el" in
// `shm_dir`, live or left by a dead process; nullopt when every id is taken
// or `shm_dir` does not exist (then Fast DDS's own choice stands).
std::optional<std::uint32_t> unused_shm_participant_id(std::uint32_t domain_id,
                                                       const PortParameters& ports = {},
                                                       const std::filesystem::path& shm_dir = "/dev/shm",
                                                       const std::string& segment_prefix = "fastrtps");

}  // namespace fzm::dds
