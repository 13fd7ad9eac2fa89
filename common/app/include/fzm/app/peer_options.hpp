#pragma once
/// @file
/// The options with which a service watches fzm-sim (peer_watch.hpp):
/// --exit-on-clock-end, --peer-timeout, --peer-exit-after, the same in
/// fzm-navigator and fzm-arm (docs/navigator.md, docs/arm.md "Peer loss").

#include <algorithm>
#include <string>

#include <CLI/CLI.hpp>

namespace fzm::app {

struct PeerOptions {
  bool exit_on_clock_end = false;
  double timeout_s = 1.5;     ///< silence before the loss is reported
  double exit_after_s = 5.0;  ///< with exit_on_clock_end: silence before exiting (status 3)
  /// The exit bound as the watch applies it: never before the report.
  double exit_after_or_timeout_s() const { return std::max(exit_after_s, timeout_s); }
};

/// Adds the three options. `inputs` names what the service hears from
/// fzm-sim ("clock, state, scan, heartbeat"), `reported` what it reports
/// on a loss ("every robot is reported NAV_STOPPED").
inline void add_peer_options(CLI::App& app, PeerOptions& o, const std::string& inputs,
                             const std::string& reported) {
  app.add_flag("--exit-on-clock-end", o.exit_on_clock_end,
               "exit when fzm/sim/clock reports running = false (the end of a simulated run), or with "
               "status 3 when fzm-sim stays silent for --peer-exit-after");
  app.add_option("--peer-timeout", o.timeout_s,
                 "wall-clock seconds without anything from fzm-sim (" + inputs + ") before " + reported +
                     ", with the reason on fzm/system/safety_event")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--peer-exit-after", o.exit_after_s,
                 "with --exit-on-clock-end: exit (status 3) after this many seconds of fzm-sim's silence")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

}  // namespace fzm::app
