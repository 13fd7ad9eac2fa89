#pragma once
// Plain-text tables for `fzm launch` (on SIGUSR1) and `fzm status`.

#include <string>
#include <vector>

#include "fzm/launcher/supervisor.hpp"

namespace fzm::launcher {

// Left-aligned columns separated by two spaces; one line per row.
std::string format_table(const std::vector<std::string>& header,
                         const std::vector<std::vector<std::string>>& rows);

// NAME PID STATE RESTARTS HEARTBEAT VERSION AGE LAST: the launcher's view.
std::string launch_status_table(const std::vector<ProcessStatus>& processes, TimePoint now);

// NAME PID STATE VERSION AGE DETAIL: what `fzm status` heard, sorted by name then pid.
std::string heartbeat_table(std::vector<HeartbeatSeen> heartbeats, TimePoint now);

// "0.4s", "12s", "3m05s".
std::string format_age(Clock::duration age);

}  // namespace fzm::launcher
