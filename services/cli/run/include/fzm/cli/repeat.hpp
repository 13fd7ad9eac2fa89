#pragma once
// `fzm run SCENARIO --repeat N`: the same scenario N times in a row, each a
// fresh set of processes, and what the runs had in common. Lockstep makes a
// run a fact (docs/sim.md): every run of a scenario must give the same
// state hash, so N runs that give more than one are a bug somewhere in the
// hierarchy, and this is the tool that shows it (issue 14).
//
// This file is the bookkeeping without DDS: one line per run, the tally of
// distinct hashes, the verdict (the exit status) and both output forms. The
// runs themselves are run_scenario()'s (run.hpp); docs/cli.md describes
// the command.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fzm/cli/expected.hpp"

namespace fzm::cli {

// fzm run's exit statuses beyond fzm-sim's 0-7 (docs/sim.md), 1 and 2:
inline constexpr int kExitHashesDiffer = 9;         // --repeat: the runs gave more than one state hash
inline constexpr int kExitExpectedMismatch = 10;    // --check-expected: a run differs from the file
inline constexpr int kExitExpectedUnreadable = 11;  // --check-expected: the file is missing or malformed

// One run of a repetition. `summary` is false when the run produced none
// (a process could not start, the timeout passed): `status` says why.
struct RunLine {
  int index = 0;   // 1-based
  int status = 0;  // what the single run's `fzm run` would have returned
  bool summary = false;
  std::string end_reason;
  std::uint64_t steps = 0;
  std::string state_hash;
  double wall_time_s = 0.0;      // the whole run as fzm run saw it: start-up, steps, shutdown
  double sim_wall_time_s = 0.0;  // fzm-sim's own: step 0 to the end (the summary's wall_time_s)
  std::string logs;
};

// A state hash and the runs that gave it, in order of first appearance.
struct HashCount {
  std::string state_hash;
  int runs = 0;
  std::vector<std::uint64_t> steps;  // the distinct step counts seen with it, ascending
};

// The distinct hashes of the runs that have a summary and were not
// interrupted (an interrupted run's hash says how far it got, not how the
// scenario goes).
std::vector<HashCount> tally(const std::vector<RunLine>& runs);

// What the repetition concluded, and fzm run's exit status.
struct Verdict {
  int status = 0;
  std::string message;  // one line, empty on success
};

// The rule (docs/cli.md, "Exit status"), first that applies:
//  - a run without a summary: its status (the repetition stopped there);
//  - more than one distinct hash: kExitHashesDiffer;
//  - with `expected`, a run that differs from it: kExitExpectedMismatch
//    (a match is success whatever the end reason recorded, so a scenario
//    meant to reach its step limit can be checked too);
//  - else the runs' status: the first non-zero one, or 0.
// `requested` is N: fewer runs than that means the repetition was cut short.
Verdict verdict(const std::vector<RunLine>& runs, int requested, const std::optional<Expected>& expected);

// Whether --write-expected may record the runs: all `requested` ran, each
// gave a summary, and they gave one hash (whatever their end).
bool runs_agree(const std::vector<RunLine>& runs, int requested);

// "run  2/5  goals_met     1236 steps  hash 0123456789abcdef  1.02 s"
std::string format_run_line(const RunLine& run, int requested);
// "1 distinct hash: 0123456789abcdef (5 of 5 runs, 1236 steps)" or one line
// per hash after "3 distinct hashes in 5 runs:".
std::string format_tally(const std::vector<HashCount>& hashes, int runs);

// The whole repetition as one JSON object (docs/cli.md, "--json").
std::string repeat_json(const std::string& scenario, int requested, const std::vector<RunLine>& runs,
                        const Verdict& verdict, const std::optional<std::string>& expected_file);

}  // namespace fzm::cli
