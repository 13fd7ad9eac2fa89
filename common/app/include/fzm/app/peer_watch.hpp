#pragma once
/// @file
/// A silence timer for one peer (fzm-navigator and fzm-arm watch fzm-sim):
/// the caller says when it heard the peer and polls; the watch says once
/// when the silence passes the report bound (the peer is lost: report
/// STOPPED with the reason), once when it passes the give-up bound (a
/// service run with --exit-on-clock-end exits) and once when the peer is
/// heard again (resume). Plain values, no DDS and no clock of its own: the
/// caller passes the time in (tests/faults/stop_peer_watch_test.cpp).
///
/// Why a timer and not DDS liveliness QoS: the simulator's topics offer no
/// liveliness lease (the catalogue's stream QoS) and a lease there would be
/// asserted by the simulator's participant, not by its stepping; the timer
/// is fed by everything the simulator sends — its clock, states and scans,
/// and under a lockstep clock its heartbeats (their own 2 Hz thread: a
/// lockstep simulator that is alive but slow, e.g. a step waiting for a
/// planner, is never lost).

#include <algorithm>
#include <chrono>
#include <optional>

namespace fzm::app {

class PeerWatch {
 public:
  using Clock = std::chrono::steady_clock;

  enum class Change {
    kNone,
    kLost,    // silent for report_after: report it
    kGiveUp,  // silent for give_up_after (>= report_after): exit if asked to
    kBack,    // heard again after kLost
  };

  PeerWatch(Clock::duration report_after, Clock::duration give_up_after)
      : report_after_(report_after), give_up_after_(std::max(give_up_after, report_after)) {}

  /// Something from the peer arrived at `now`. Returns kBack when it had
  /// been reported lost (and forgets the give-up).
  Change heard(Clock::time_point now) {
    last_ = now;
    if (!lost_) return Change::kNone;
    lost_ = false;
    gave_up_ = false;
    return Change::kBack;
  }

  /// The silence's verdict at `now`; each change is returned once. Nothing
  /// before the peer was first heard (a service may start before it).
  Change poll(Clock::time_point now) {
    if (!last_) return Change::kNone;
    const auto silent = now - *last_;
    if (!lost_ && silent >= report_after_) {
      lost_ = true;
      return Change::kLost;
    }
    if (lost_ && !gave_up_ && silent >= give_up_after_) {
      gave_up_ = true;
      return Change::kGiveUp;
    }
    return Change::kNone;
  }

  bool lost() const { return lost_; }
  bool ever_heard() const { return last_.has_value(); }
  /// Seconds since the peer was last heard (0 before it ever was).
  double silent_s(Clock::time_point now) const {
    return last_ ? std::chrono::duration<double>(now - *last_).count() : 0.0;
  }
  double report_after_s() const { return std::chrono::duration<double>(report_after_).count(); }
  double give_up_after_s() const { return std::chrono::duration<double>(give_up_after_).count(); }

 private:
  Clock::duration report_after_;
  Clock::duration give_up_after_;
  std::optional<Clock::time_point> last_;
  bool lost_ = false;
  bool gave_up_ = false;
};

/// Exit status of fzm-navigator and fzm-arm run with --exit-on-clock-end
/// when the simulator stayed silent for the give-up bound (docs/navigator.md).
inline constexpr int kExitPeerLost = 3;

}  // namespace fzm::app
