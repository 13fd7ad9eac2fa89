#pragma once
// Live tools on the domain, as people know them from `ros2 topic`:
// `fzm echo TOPIC` (decoded with the same decoder as `fzm log echo`) and
// `fzm topics` (every topic seen by discovery: type, writers, readers, rate).

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "fzm/app/shutdown.hpp"
#include "fzm/dds/participant.hpp"

namespace fzm::logger {

struct EchoOptions {
  std::string topic;
  std::uint64_t count = 0;  // stop after this many (0: until interrupted)
  double timeout_s = 0;     // stop after this long (0: no limit)
};

// Prints samples as they arrive. Returns how many were printed; throws
// std::invalid_argument for a topic that is not in the catalogue.
std::uint64_t live_echo(dds::Participant& participant, app::ShutdownSignal& shutdown,
                        const EchoOptions& options, std::ostream& out);

struct DiscoveredTopic {
  std::string name;
  std::string type_name;
  std::size_t writers = 0;
  std::size_t readers = 0;
  bool in_catalogue = false;
  std::uint64_t samples = 0;  // received during the window (catalogue topics only)
  double rate_hz = 0;
};

// Listens to discovery for `window` (endpoints of this participant are not
// counted) and measures each catalogue topic's rate with a best-effort
// reader; topics in name order.
std::vector<DiscoveredTopic> discover_topics(dds::Participant& participant, app::ShutdownSignal& shutdown,
                                             std::chrono::milliseconds window);
void write_topics(const std::vector<DiscoveredTopic>& topics, std::ostream& out);

}  // namespace fzm::logger
