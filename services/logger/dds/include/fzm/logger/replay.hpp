#pragma once
// `fzm replay FILE`: republishes a recording with its original timing (or
// scaled by a rate factor), a topic filter, and each topic's stored QoS,
// through raw writers, so a recorded run can drive a service again.

#include <string>
#include <vector>

#include "fzm/app/shutdown.hpp"
#include "fzm/dds/participant.hpp"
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

}  // namespace fzm::logger
