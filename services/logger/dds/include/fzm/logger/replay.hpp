#pragma once
// `fzm replay FILE`: republishes a recording with its original timing (or
// scaled by a rate factor), a topic filter, and each topic's stored QoS,
// through raw writers, so a recorded run can drive a service again.

#include <iosfwd>
#include <string>
#include <vector>

#include "fzm/app/shutdown.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/logger/lockstep_replay.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {

struct ReplayOptions {
  double rate = 1.0;  // 2.0: twice as fast; 0: as fast as possible
  std::vector<std::string> include;
  std::vector<std::string> exclude;
  double start_delay_s = 1.0;  // for discovery, before the first sample
  // Before the first sample (and before start_delay_s), wait until every
  // replayed topic has at least this many matched readers: the service the
  // replay drives is listening, so no volatile step is sent into the void.
  std::size_t wait_for_readers = 0;
  double match_timeout_s = 20.0;  // ... for at most this long, else an error
  double ack_timeout_s = 5.0;     // at the end, for reliable readers to catch up
};

struct ReplayStats {
  std::uint64_t published = 0;
  std::uint64_t refused = 0;                // the middleware refused the write
  std::vector<std::string> skipped_topics;  // types this build does not know
};

// Throws std::invalid_argument when the filter selects no recorded topic,
// std::runtime_error when the readers asked for did not match in time.
ReplayStats replay(dds::Participant& participant, app::ShutdownSignal& shutdown, LogFile& log,
                   const ReplayOptions& options);

// `fzm replay FILE --lockstep`: plays fzm-sim's side of a recorded lockstep
// run into fresh participants, step by step, and compares what they write
// with what the recorded participants wrote (docs/logger.md, "Lockstep
// replay"; the logic without DDS: lockstep_replay.hpp).
struct LockstepReplayOptions {
  double match_timeout_s = 30.0;    // for the participants to appear (a planner loads its map)
  double step_timeout_s = 10.0;     // for one step's answers, then the replay stops (exit 1)
  double resend_interval_s = 0.25;  // re-send the step's states while waiting, as fzm-sim does
  double final_grace_s = 1.0;       // the final (not awaited) step: wait this long for recorded answers
  std::uint64_t max_steps = 0;      // replay at most this many steps (0: all)
  bool stop_on_mismatch = false;    // stop after the step of the first mismatch
};

struct LockstepReplayResult {
  std::uint64_t steps = 0;            // steps whose fzm-sim data were replayed
  std::uint64_t recorded_steps = 0;   // steps in the recording
  bool answered = false;              // some step was answered
  std::uint64_t awaited_through = 0;  // the last step answered
  bool timed_out = false;
  std::uint64_t timeout_step = 0;
  std::string timeout;  // what the step that timed out waited for
  bool interrupted = false;
  std::uint64_t resends = 0;
  double wall_s = 0.0;
  std::vector<std::string> participants;
};

// Throws LockstepReplayError (std::invalid_argument) when the recording
// cannot be replayed in lockstep, std::runtime_error when the participants
// did not appear within match_timeout_s. `check` holds the comparison.
LockstepReplayResult replay_lockstep(dds::Participant& participant, app::ShutdownSignal& shutdown,
                                     const LockstepRecording& recording, ReplayCheck& check,
                                     const LockstepReplayOptions& options);

// The report printed at the end (steps, counts, digests, first mismatches).
void write_lockstep_report(std::ostream& out, const LockstepRecording& recording, const ReplayCheck& check,
                           const LockstepReplayResult& result);

}  // namespace fzm::logger
