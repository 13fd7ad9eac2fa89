#include "fzm/dds/shm_ports.hpp"

#include <algorithm>
#include <string>
#include <system_error>

namespace fzm::dds {

std::uint32_t metatraffic_unicast_port(const PortParameters& p, std::uint32_t domain_id,
                                       std::uint32_t participant_id) {
  return p.port_base + p.domain_id_gain * domain_id + p.metatraffic_unicast_offset +
         p.participant_id_gain * participant_id;
}

std::uint32_t user_unicast_port(const PortParameters& p, std::uint32_t domain_id,
                                std::uint32_t participant_id) {
  return p.port_base + p.domain_id_gain * domain_id + p.user_unicast_offset +
         p.participant_id_gain * participant_id;
}

std::uint32_t max_participant_id(const PortParameters& p) {
  const std::uint32_t top = std::max(p.metatraffic_unicast_offset, p.user_unicast_offset);
  if (p.participant_id_gain == 0 || p.domain_id_gain <= top) return 0;
  return (p.domain_id_gain - 1 - top) / p.participant_id_gain;
}

std::optional<std::uint32_t> unused_shm_participant_id(std::uint32_t domain_id, const PortParameters& ports,
                                                       const std::filesystem::path& shm_dir,
                                                       const std::string& segment_prefix) {
  std::error_code ec;
  if (!std::filesystem::is_directory(shm_dir, ec)) return std::nullopt;
  // A live listener's lock as much as a dead one's: Fast DDS would move past
  // a live one by itself, but not past a dead one. The segment alone says
  // nothing: peers keep a cleanly closed port's segment while they live.
  const auto used = [&](std::uint32_t port) {
    return std::filesystem::exists(shm_dir / (segment_prefix + "_port" + std::to_string(port) + "_el"), ec);
  };
  for (std::uint32_t id = 0; id <= max_participant_id(ports); ++id) {
    if (!used(metatraffic_unicast_port(ports, domain_id, id)) &&
        !used(user_unicast_port(ports, domain_id, id)))
      return id;
  }
  return std::nullopt;
}

}  // namespace fzm::dds
