#pragma once
// `fzm launch FILE.yaml` and `fzm status`: the launcher's subcommands of the
// fzm command line (see common/app/cli/include/fzm/app/cli_context.hpp).

#include <CLI/CLI.hpp>

#include "fzm/app/cli_context.hpp"

namespace fzm::launcher {

void add_launch_commands(CLI::App& root, fzm::app::CliContext& context);

}  // namespace fzm::launcher

#include <optional>
#include <ostream>
#include <string>

namespace fzm::launcher {

struct LaunchOptions {
  std::string file;
  std::optional<int> domain;  // default for processes and files naming none; else $FZM_DOMAIN, else 0
  bool check = false;         // parse, print the plan, start nothing
  std::string host;           // --host: run this host's processes (empty: $FZM_HOST; select_host)
  bool heartbeats = true;     // watch heartbeats and publish the launcher's own
};
// `fzm launch`: returns an ExitCode. Blocks the launcher's signals in the
// calling thread first, so call it before any other thread exists.
int launch(const LaunchOptions& options, std::ostream& out, std::ostream& err);

struct StatusOptions {
  std::optional<int> domain;
  std::string profile;      // Fast DDS XML profile; empty: the built-in loopback transport
  double duration_s = 2.0;  // how long to listen
  bool endpoints = false;   // also the discovered endpoints and their matches
  bool problems_only = false;
};
// `fzm status`: 0 when at least one heartbeat was heard, 1 when none, 2 on
// bad options, 4 when DDS failed. With `endpoints`: 1 when no participant
// was discovered, 3 when an endpoint cannot connect to a peer on its topic.
int status(const StatusOptions& options, std::ostream& out, std::ostream& err);

}  // namespace fzm::launcher
