#pragma once
// `fzm run --record`: which writers the recording waits for before step 0.
// fzm-logger is started with `--await-writers TOPIC=N` for each entry and
// fzm-sim with `--await-logger`, so the simulation steps only once the
// logger's readers have matched every writer the run's processes create on
// a recorded topic (docs/logger.md, "What a recording made by fzm run holds").

#include <map>
#include <string>
#include <vector>

#include "fzm/sim/scenario.hpp"

namespace fzm::sim {

// The topics a process of a scenario writes, by its logical name ("sim",
// "navigator", "arm", "planner" with its --level, "logger"), as the
// catalogue's publishers column says; empty for a name it does not know.
// Heartbeats are left out here: they are awaited as heard samples instead
// (heartbeat_processes()).
std::vector<std::string> topics_written_by(const ProcessRef& process);

// Topic -> writers expected in this run: fzm-sim, fzm-logger itself, and the
// scenario's processes, or instead of them the `controllers` command lines,
// of which only the lockstep commands are known (drive commands when the
// scenario waits for robots, joint commands when it waits for arms).
std::map<std::string, int> recorded_writers(const Scenario& scenario,
                                            const std::vector<std::string>& controllers);

// The processes of the run whose heartbeats the logger awaits (fzm-logger
// --await-heartbeats): fzm-sim, the logger and each scenario process with a
// name topics_written_by() knows, which all send them; none of the
// `controllers` command lines, which may be any program.
int heartbeat_processes(const Scenario& scenario, const std::vector<std::string>& controllers);

}  // namespace fzm::sim
