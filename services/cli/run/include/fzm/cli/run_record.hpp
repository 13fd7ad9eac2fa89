#pragma once
// `fzm run --record`: which writers the recording waits for before step 0.
// fzm-logger is started with `--await-writers TOPIC=N` for each entry and
// fzm-sim with `--await-logger`, so the simulation steps only once the
// logger's readers have matched every writer the run's processes create on
// a recorded topic (docs/logger.md, "What a recording made by fzm run holds").
//
// What each process writes is read from the topic catalogue's publishers
// column (fzm::dds::all_topic_specs()), not from a table of its own: an
// entry "fzm-<name>" or "fzm-<name> (qualifier)" says process <name> writes
// the topic (a qualifier such as "scenario goals" describes the writer).
// fzm-planner, whose writers depend on the levels it runs, describes them
// itself (fzm/planner/levels.hpp: the levels its arguments select and the
// topics each level writes, kept equal to the catalogue by a test), so this
// code reads no other program's options.

#include <map>
#include <string>
#include <vector>

#include "fzm/sim/scenario.hpp"

namespace fzm::cli {

// The topics a process of a scenario writes, by its logical name ("sim",
// "navigator", "arm", "planner" with its --level, "logger"), in catalogue
// order; empty for a name the catalogue does not know. Heartbeats ("every
// fzm process") are left out: they are awaited as heard samples instead
// (heartbeat_processes()).
std::vector<std::string> topics_written_by(const sim::ProcessRef& process);

// Topic -> writers expected in this run: fzm-sim, fzm-logger itself, and the
// scenario's processes, or instead of them the `controllers` command lines,
// of which only the lockstep commands are known (drive commands when the
// scenario waits for robots, joint commands when it waits for arms).
std::map<std::string, int> recorded_writers(const sim::Scenario& scenario,
                                            const std::vector<std::string>& controllers);

// The processes of the run whose heartbeats the logger awaits (fzm-logger
// --await-heartbeats): fzm-sim, the logger and each scenario process that
// writes a catalogue topic, which all are fzm services and send them; none
// of the `controllers` command lines, which may be any program.
int heartbeat_processes(const sim::Scenario& scenario, const std::vector<std::string>& controllers);

}  // namespace fzm::cli
